#include "envs/episode/rc50_params.h"

namespace barn {

const std::vector<ParamField<Rc50Params>>& Rc50ParamFields() {
  static const std::vector<ParamField<Rc50Params>> fields = {
      {"rc50_feedback_limits", "0/1", 0, 1,
       "rc50's feedback bounded by the planner's velocity and acceleration limits (0: the "
       "robot's limits alone)",
       &Rc50Params::feedback_limits},
  };
  return fields;
}

void Rc50Params::Validate() const { CheckParamFields(Rc50ParamFields(), *this, "rc50 setting"); }

}  // namespace barn
