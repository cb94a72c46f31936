#pragma once
// One description of every setting of a scenario: its path in the scenario file (as `mpc-sim
// --sweep` names it), label, unit, legal range (the loader's rule), display range, scale, panel
// group and whether a change applies to a running simulation or restarts it. The loader,
// validateScenario, setScenarioNumber (--sweep), Simulation::applyScenario and the side panel all
// read this one table, so adding a setting is one entry in settings.cpp (plus, if it is new to the
// file, one line of the loader's layout in scenario_io.cpp, which a test checks against the table).
//
// Settings of list items are templates: "obstacles[i].radius" and "reference.waypoints[i][0]"
// stand for every obstacle and waypoint; settingPath() and resolveSetting() convert between a
// template and a concrete path such as "obstacles[1].radius". A vector's components are separate
// settings with their own label ("position_mpc.Q[0]" ... "position_mpc.Q[5]").
#include <cstddef>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "core/io/scenario.hpp"

namespace mpc {

// Advanced is kept for old code only: every setting now belongs to the group of the part of the
// file it configures, and Setting::advanced marks the rarely changed ones.
// Estimator: the sensors and the state estimator (docs/estimation.md), with the collision risk
// the estimate's covariance sets the margins from.
enum class SettingGroup { Vehicle, Reference, PositionMpc, AttitudeMpc, Obstacles, Run, Environment, Advanced, Estimator };
const char* toString(SettingGroup group);  // "vehicle", "reference", "position_mpc", ..., "estimator"
const char* groupLabel(SettingGroup group);  // "Vehicle", "Position MPC", ...

enum class SettingScale { Linear, Log };
// Live: a running simulation takes the change at its next control period. Restart: the change
// alters the size or timing of the problems, so the run starts again at t = 0.
enum class SettingApply { Live, Restart };
enum class SettingKind { Number, Choice };
// The list whose items a template setting describes ("[i]" in its path).
enum class SettingList { None, Obstacles, Waypoints, Gusts };

// The legal values of a number, as the loader checks them. Non-finite values are illegal, except
// +infinity when `infinityAllowed` (the file writes it as null).
struct LegalRange {
  double min = -std::numeric_limits<double>::infinity();
  bool minInclusive = true;
  double max = std::numeric_limits<double>::infinity();
  bool maxInclusive = true;
  bool infinityAllowed = false;

  bool contains(double value) const;
  // Empty when `value` is legal, else e.g. "must be in [0, 1) (got 1.2)" or "must be > 0 (got -1)".
  std::string problem(double value) const;
  // The closest legal values to the ends (the end itself when closed, the next double inside when
  // open); +-infinity when that side is unbounded.
  double lowestLegal() const;
  double highestLegal() const;
};

struct Setting {
  std::string path;   // "position_mpc.k1", "obstacles[i].radius" (a template for list items)
  std::string label;  // plain UTF-8 for the panel and undo step names, e.g. "k₁", "Q₁ εx"
  std::string unit;   // of the stored value ("" when dimensionless), e.g. "m", "rad"
  std::string help;   // one sentence for a tooltip
  SettingGroup group = SettingGroup::Advanced;
  SettingKind kind = SettingKind::Number;
  SettingList list = SettingList::None;
  LegalRange legal;
  // A slider's span, inside the legal range; a field shows any legal value. In stored units.
  double displayMin = 0.0, displayMax = 1.0;
  SettingScale scale = SettingScale::Linear;
  // A slider drag of 100 px (the travel a hand controls): a Log setting's value is multiplied by
  // this factor (> 1), a Linear one's moved by this many stored units; a modifier divides the
  // travel by 10. The table's default: a factor 4 for Log (25 px: x1.41), an eighth of the display
  // range for Linear.
  double sliderGain = 0.0;
  int decimals = 2;  // shown after the display factor
  // What the panel shows is value * displayFactor in displayUnit (yaw: radians shown in degrees).
  double displayFactor = 1.0;
  std::string displayUnit;
  SettingApply apply = SettingApply::Live;
  std::vector<std::string> choices;  // Choice settings: the file's names; the value is the index
  std::string noun;                  // Choice settings: the loader's word for it ("avoidance mode")
  // Rarely changed: the planner's side panel shows it under its group's collapsed "Advanced".
  bool advanced = false;

  // Typed access to the scenario's field; `item` is the list index (ignored when list == None).
  // A Choice's value is the index of its name in `choices`.
  std::function<double(const Scenario&, std::size_t item)> get;
  std::function<void(Scenario&, std::size_t item, double value)> set;
  // Whether item `item` of this scenario has the setting (a box's size, a finite cylinder's top);
  // empty: always. concreteSettings() lists only those that apply.
  std::function<bool(const Scenario&, std::size_t item)> applies;

  // The scenario file: the member is `path`'s last step, in the object its earlier steps name; the
  // reader and writer visit every setting of an object in this table's order (settingsOf in
  // scenario_format.hpp), which is the file's.
  // Whether the item's kind has the member at all (a box's size); empty: every item has it.
  std::function<bool(const Scenario&, std::size_t item)> inItem;
  // The member is left out of the file while the value is not finite (a cylinder's open top, no
  // ground), and an absent member keeps it.
  bool optional = false;
  // The member's place in its object when it is not the table's (the panel's) order: before this
  // member ("" keeps the table's order).
  std::string fileBefore;
  // The file's word "auto" stands for this value (duration); NaN: no such word.
  double autoValue = std::numeric_limits<double>::quiet_NaN();
  // What reading the member from a file does (a new shape resets the obstacle's weights to its
  // shape's); empty: `set`.
  std::function<void(Scenario&, std::size_t item, double value)> load;
  // The value of a new scenario (Scenario{}): the struct's member initialiser, read when the
  // table is built (the room that uses a value owns its default, so the controllers stand alone
  // without this table). NaN for list items, whose defaults are the item's (Obstacle::sphere, Gust).
  double defaultValue = std::numeric_limits<double>::quiet_NaN();
};

// Every setting, in file order (the order of the panel within a group).
const std::vector<Setting>& settings();
// The setting whose path (or template, for list items) is `path`; nullptr when none is.
const Setting* findSetting(const std::string& templatePath);

// A setting of one scenario: a description and, for list items, the item's index.
struct SettingRef {
  const Setting* setting = nullptr;
  std::size_t item = 0;
};
// The concrete path, e.g. "obstacles[1].radius" for template "obstacles[i].radius" and item 1.
std::string settingPath(const SettingRef& ref);
std::string settingPath(const Setting& setting, std::size_t item);
// Number of items of `list` in `scenario` (1 for SettingList::None).
std::size_t itemCount(const Scenario& scenario, SettingList list);
// Parses a concrete path; false (with `error` naming the path) when it names no setting of
// `scenario`, e.g. "obstacles[5].radius" in a scenario of two obstacles.
bool resolveSetting(const Scenario& scenario, const std::string& path, SettingRef* ref, std::string* error);
// Every concrete setting of `scenario` (templates expanded over its obstacles and waypoints).
std::vector<SettingRef> concreteSettings(const Scenario& scenario);

// Unchecked typed access. For a whole-scenario check use validateScenario (scenario_io.hpp).
double settingValue(const Scenario& scenario, const SettingRef& ref);
void setSettingValue(Scenario& scenario, const SettingRef& ref, double value);
// Checked: sets the value and validates the whole scenario (ranges and the rules that tie settings
// together); on refusal leaves `scenario` unchanged and `error` says why ("path: problem").
bool setSetting(Scenario* scenario, const std::string& path, double value, std::string* error);

// The paths of the settings whose values differ between `a` and `b`, in description order; a
// change in the number of obstacles, waypoints or gusts is reported as "obstacles" /
// "reference.waypoints" / "environment.wind.gusts".
std::vector<std::string> changedSettings(const Scenario& a, const Scenario& b);
// Whether going from `a` to `b` changes a setting flagged SettingApply::Restart.
bool needsRestart(const Scenario& a, const Scenario& b);

// The shortest text that reads back as the same double ("0.1", "1e+05", "inf", "nan").
std::string formatShortest(double value);

// Limits of lengths, shared with the loader's rules that tie settings together.
constexpr double kMinObstacleRadius = 0.05;  // m: thinner is invisible at the planner's scale
constexpr double kMaxObstacleRadius = 1e5;   // m: spans a 47 km sphere and km-size geofences
constexpr double kMaxCoordinate = 1e6;       // m: beyond, squares lose the solvers' precision

}  // namespace mpc
