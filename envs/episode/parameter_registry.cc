#include "envs/episode/parameter_registry.h"

#include <functional>
#include <stdexcept>

namespace barn {
namespace {

struct Entry {
  ParameterInfo info;
  std::function<double(const NavigationConfig&)> get;
  // Checks the value against the field's range, then stores it.
  std::function<void(NavigationConfig&, double)> set;
};

// The fields of one parameter struct, reached through `part` of the configuration.
template <class Params>
void AddFields(std::vector<Entry>& entries, const std::vector<ParamField<Params>>& fields,
               Params NavigationConfig::*part, ParameterTarget target) {
  for (const ParamField<Params>& field : fields) {
    entries.push_back(
        {{field.name, field.unit, field.min, field.max, field.help, target, field.integer()},
         [field, part](const NavigationConfig& config) { return field.Get(config.*part); },
         [field, part](NavigationConfig& config, double value) {
           field.CheckValue(value, "parameter");
           field.Set(config.*part, value);
         }});
  }
}

const std::vector<Entry>& Entries() {
  static const std::vector<Entry> entries = [] {
    std::vector<Entry> e;
    AddFields(e, TebParamFields(), &NavigationConfig::teb, ParameterTarget::kTeb);
    AddFields(e, CostmapParamFields(), &NavigationConfig::costmap, ParameterTarget::kCostmap);
    AddFields(e, GlobalPlannerParamFields(), &NavigationConfig::global_planner,
              ParameterTarget::kGlobalPlanner);
    AddFields(e, MoveBaseParamFields(), &NavigationConfig::move_base, ParameterTarget::kMoveBase);
    AddFields(e, FidelityParamFields(), &NavigationConfig::fidelity, ParameterTarget::kEpisode);
    return e;
  }();
  return entries;
}

const Entry& FindEntry(const std::string& name) {
  for (const Entry& e : Entries()) {
    if (e.info.name == name) return e;
  }
  throw std::invalid_argument("unknown parameter '" + name + "' (see barn-eval --list-params)");
}

}  // namespace

const char* ParameterTargetName(ParameterTarget target) {
  switch (target) {
    case ParameterTarget::kTeb:
      return "teb";
    case ParameterTarget::kCostmap:
      return "costmap";
    case ParameterTarget::kGlobalPlanner:
      return "global_planner";
    case ParameterTarget::kMoveBase:
      return "move_base";
    case ParameterTarget::kEpisode:
      return "episode";
  }
  return "?";
}

const std::vector<ParameterInfo>& NavigationParameters() {
  static const std::vector<ParameterInfo> infos = [] {
    std::vector<ParameterInfo> out;
    for (const Entry& e : Entries()) out.push_back(e.info);
    return out;
  }();
  return infos;
}

const ParameterInfo* FindNavigationParameter(const std::string& name) {
  for (const ParameterInfo& info : NavigationParameters()) {
    if (info.name == name) return &info;
  }
  return nullptr;
}

double GetNavigationParameter(const NavigationConfig& config, const std::string& name) {
  return FindEntry(name).get(config);
}

ParameterTarget SetNavigationParameter(NavigationConfig& config, const std::string& name,
                                       double value) {
  const Entry& entry = FindEntry(name);
  entry.set(config, value);
  return entry.info.target;
}

}  // namespace barn
