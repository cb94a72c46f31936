#pragma once
// The properties the fuzz targets check, shared with the regression test that replays their
// findings (tests/core/io/test_fuzz_regressions.cpp). Each returns "" when the property holds, else
// what went wrong. Header-only so that the normal build needs nothing from fuzz/ but this file.
#include <cstdlib>
#include <string>

#include "core/io/scenario_edit.hpp"
#include "core/io/scenario_io.hpp"

namespace mpcfuzz {

// Every refusal's error is one line (docs/architecture.md, error convention). A switch, so that a
// future open finding can be parked while the bounded fuzz run keeps going; the first finding (a
// key holding a raw newline, quoted verbatim, fixtures parse-multiline-key*.json) is fixed in
// core/io/json_messages.cpp (oneLine).
inline bool checkOneLineErrors = true;

// parseScenarioJson: a refusal comes with a one-line error; an accepted scenario is valid and its
// own JSON loads back to the same JSON.
inline std::string checkParse(const std::string& text) {
  const mpc::ScenarioLoadResult r = mpc::parseScenarioJson(text);
  if (!r.ok) {
    if (r.error.empty()) return "refused without an error";
    if (checkOneLineErrors && r.error.find('\n') != std::string::npos) return "error is not one line: " + r.error;
    return {};
  }
  const std::string invalid = mpc::validateScenario(r.scenario);
  if (!invalid.empty()) return "accepted but validateScenario refuses it: " + invalid;
  const std::string written = mpc::scenarioToJson(r.scenario);
  const mpc::ScenarioLoadResult back = mpc::parseScenarioJson(written);
  if (!back.ok) return "its own output does not load back: " + back.error;
  if (mpc::scenarioToJson(back.scenario) != written) return "round trip is not stable";
  return {};
}

// setScenarioNumber. Input: a first line "<path> <value>", then optionally a scenario JSON to edit
// (the paper's scenario when the rest does not load). A refused edit has an error and leaves the
// scenario unchanged; an accepted edit gives a scenario validateScenario takes.
struct SetInput {
  std::string path;
  double value = 0.0;
  mpc::Scenario scenario;
};

inline SetInput splitSetInput(const std::string& input) {
  SetInput in;
  const std::size_t eol = input.find('\n');
  const std::string first = input.substr(0, eol);
  const std::string rest = eol == std::string::npos ? std::string() : input.substr(eol + 1);
  const std::size_t space = first.rfind(' ');
  in.path = first.substr(0, space);
  if (space != std::string::npos) in.value = std::strtod(first.c_str() + space + 1, nullptr);
  in.scenario = mpc::paperScenario();
  if (!rest.empty()) {
    const mpc::ScenarioLoadResult r = mpc::parseScenarioJson(rest);
    if (r.ok) in.scenario = r.scenario;
  }
  return in;
}

inline std::string checkSetNumber(const std::string& input) {
  SetInput in = splitSetInput(input);
  const std::string before = mpc::scenarioToJson(in.scenario);
  std::string error;
  if (!mpc::setScenarioNumber(&in.scenario, in.path, in.value, &error)) {
    if (error.empty()) return "refused without an error: " + in.path;
    if (mpc::scenarioToJson(in.scenario) != before) return "refused but the scenario changed: " + in.path;
    return {};
  }
  const std::string invalid = mpc::validateScenario(in.scenario);
  if (!invalid.empty()) return "accepted an edit validateScenario refuses: " + in.path + ": " + invalid;
  return {};
}

}  // namespace mpcfuzz
