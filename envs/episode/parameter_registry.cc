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

std::vector<Entry> BuildEntries(LocalPlannerKind planner) {
  std::vector<Entry> e;
  if (planner == LocalPlannerKind::kTeb)
    AddFields(e, TebParamFields(), &NavigationConfig::teb, ParameterTarget::kTeb);
  else
    AddFields(e, DwaParamFields(), &NavigationConfig::dwa, ParameterTarget::kDwa);
  AddFields(e, CostmapParamFields(), &NavigationConfig::costmap, ParameterTarget::kCostmap);
  AddFields(e, GlobalPlannerParamFields(), &NavigationConfig::global_planner,
            ParameterTarget::kGlobalPlanner);
  AddFields(e, MoveBaseParamFields(), &NavigationConfig::move_base, ParameterTarget::kMoveBase);
  AddFields(e, FidelityParamFields(), &NavigationConfig::fidelity, ParameterTarget::kEpisode);
  AddFields(e, Rc50ParamFields(), &NavigationConfig::rc50, ParameterTarget::kEpisode);
  return e;
}

const std::vector<Entry>& Entries(LocalPlannerKind planner) {
  static const std::vector<Entry> teb = BuildEntries(LocalPlannerKind::kTeb),
                                  dwa = BuildEntries(LocalPlannerKind::kDwa);
  return planner == LocalPlannerKind::kDwa ? dwa : teb;
}

const Entry& FindEntry(const std::string& name, LocalPlannerKind planner) {
  for (const Entry& e : Entries(planner)) {
    if (e.info.name == name) return e;
  }
  throw std::invalid_argument("unknown parameter '" + name + "' for planner " +
                              LocalPlannerName(planner) + " (see barn-eval --list-params)");
}

}  // namespace

const char* ParameterTargetName(ParameterTarget target) {
  switch (target) {
    case ParameterTarget::kTeb:
      return "teb";
    case ParameterTarget::kDwa:
      return "dwa";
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

const std::vector<ParameterInfo>& NavigationParameters(LocalPlannerKind planner) {
  auto infos_of = [](LocalPlannerKind kind) {
    std::vector<ParameterInfo> out;
    for (const Entry& e : Entries(kind)) out.push_back(e.info);
    return out;
  };
  static const std::vector<ParameterInfo> teb = infos_of(LocalPlannerKind::kTeb),
                                          dwa = infos_of(LocalPlannerKind::kDwa);
  return planner == LocalPlannerKind::kDwa ? dwa : teb;
}

const ParameterInfo* FindNavigationParameter(const std::string& name, LocalPlannerKind planner) {
  for (const ParameterInfo& info : NavigationParameters(planner)) {
    if (info.name == name) return &info;
  }
  return nullptr;
}

double GetNavigationParameter(const NavigationConfig& config, const std::string& name) {
  return FindEntry(name, config.planner).get(config);
}

ParameterTarget SetNavigationParameter(NavigationConfig& config, const std::string& name,
                                       double value) {
  const Entry& entry = FindEntry(name, config.planner);
  entry.set(config, value);
  return entry.info.target;
}

}  // namespace barn
