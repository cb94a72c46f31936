#include "core/io/scenario_edit.hpp"

#include "core/io/settings.hpp"

namespace mpc {

bool setScenarioNumber(Scenario* scenario, const std::string& path, double value, std::string* error) {
  SettingRef ref;
  if (!resolveSetting(*scenario, path, &ref, error)) return false;
  if (ref.setting->kind != SettingKind::Number) {
    std::string names;
    for (const std::string& c : ref.setting->choices) names += (names.empty() ? "\"" : ", \"") + c + "\"";
    if (error) *error = path + ": not a number (one of " + names + "; use a scenario file per choice)";
    return false;
  }
  return setSetting(scenario, path, value, error);
}

}  // namespace mpc
