#pragma once
// Internal to the settings description (settings*.cpp): the legal ranges and display spans the
// entries share, and the builder of the table, so that a part of the table can live in its own
// source file (settings_estimation.cpp).
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "core/io/settings.hpp"

namespace mpc {
namespace settings_table {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;

constexpr LegalRange kAny{};
constexpr LegalRange kPositive{0, false};
constexpr LegalRange kNonNegative{0, true};
constexpr LegalRange kFraction{0, true, 1, false};
constexpr LegalRange kCoordinate{-kMaxCoordinate, true, kMaxCoordinate, true};
constexpr LegalRange kRadius{kMinObstacleRadius, true, kMaxObstacleRadius, true};
constexpr LegalRange kMargin{0, true, kMaxCoordinate, true};
constexpr LegalRange kPositiveOrInfinite{0, false, kInf, true, true};
constexpr LegalRange kLength{0, false, kMaxCoordinate, true};
constexpr LegalRange kSpeed{-1e3, true, 1e3, true};  // m/s: beyond, a unit mistake
// Model error: the controllers' mass and inertia stay positive (the sign rule is the loader's).
constexpr LegalRange kModelError{-1, false, 1, false};
constexpr LegalRange kSeed{0, true, 9007199254740992.0, true};  // integers a double holds exactly
constexpr LegalRange kAltitudeOrNone{-kMaxCoordinate, true, kMaxCoordinate, true, true};  // +inf (null): none
// Physical bounds, wide enough for any VTOL vehicle from a 1 g micro drone to a 10 t air taxi and
// narrow enough that no product of the dynamics (m g, I⁻¹ τ, the MPCs' weights times them)
// overflows: a file cannot ask for a NaN flight (docs/files-and-faults.md).
constexpr LegalRange kMass{1e-3, true, 1e4, true};          // kg
constexpr LegalRange kInertia{1e-7, true, 1e3, true};       // kg m²
constexpr LegalRange kGravity{0, true, 100, true};          // m/s²: none (space) to ten Earths
constexpr LegalRange kDrag{0, true, 100, true};             // N s/m
constexpr LegalRange kThrust{0, false, 1e7, true, true};    // N, or unlimited
constexpr LegalRange kTorque{0, false, 1e6, true, true};    // N m, or unlimited
constexpr LegalRange kFlightSpeed{0, false, kMaxReferenceSpeed, true};  // m/s along the reference
constexpr LegalRange kAcceleration{0, false, 1e3, true};    // m/s², a hundred g
constexpr LegalRange kSampleTime{0, false, 10, true};       // s
constexpr LegalRange kWindSigma{0, true, 100, true};        // m/s
constexpr LegalRange kSensorNoise{0, true, 100, true};      // m, m/s, rad, rad/s of sensor noise
constexpr LegalRange kRisk{0, false, 1, false, true};       // a probability in (0, 1), or null: off

struct Display {
  double min, max;
  int decimals;
  SettingScale scale;
};
constexpr Display kWeight{0.01, 100.0, 2, SettingScale::Log};
constexpr Display kPosition{-100.0, 100.0, 2, SettingScale::Linear};
constexpr Display kBound{-20.0, 20.0, 2, SettingScale::Linear};
constexpr Display kMetric{0.0, 20.0, 2, SettingScale::Linear};
constexpr Display kContraction{0.01, 0.99, 2, SettingScale::Linear};

inline SettingList listOf(const std::string& path) {
  if (path.rfind("obstacles[i]", 0) == 0) return SettingList::Obstacles;
  if (path.rfind("reference.waypoints[i]", 0) == 0) return SettingList::Waypoints;
  if (path.rfind("environment.wind.gusts[i]", 0) == 0) return SettingList::Gusts;
  return SettingList::None;
}

// Builds the table: each call is one setting (a vector: one per component). `group` and `apply`
// hold for the calls that follow them.
class Table {
 public:
  void group(SettingGroup g, SettingApply apply = SettingApply::Live) {
    group_ = g;
    apply_ = apply;
    advanced_ = false;
  }
  // Marks the settings that follow (until the next group() call) as rarely changed.
  void advanced() { advanced_ = true; }

  // `field(scenario, item)` returns a reference to the stored double.
  template <class Field>
  Setting& number(const char* path, const char* label, const char* unit, const LegalRange& legal, const Display& display,
                  const char* help, Field field) {
    Setting& s = add(path, label, unit, legal, display, help);
    s.get = [field](const Scenario& sc, std::size_t i) { return field(sc, i); };
    s.set = [field](Scenario& sc, std::size_t i, double v) { field(sc, i) = v; };
    return s;
  }

  // `field(scenario, item)` returns a reference to a fixed-size Eigen vector of labels.size() entries.
  template <class Field>
  void vector(const char* path, const std::vector<const char*>& labels, const char* unit, const LegalRange& legal,
              const Display& display, const char* help, Field field) {
    for (std::size_t k = 0; k < labels.size(); ++k) {
      const std::string p = std::string(path) + "[" + std::to_string(k) + "]";
      const Eigen::Index c = static_cast<Eigen::Index>(k);
      Setting& s = add(p, labels[k], unit, legal, display, help);
      s.get = [field, c](const Scenario& sc, std::size_t i) { return field(sc, i)[c]; };
      s.set = [field, c](Scenario& sc, std::size_t i, double v) { field(sc, i)[c] = v; };
    }
  }

  // The enum's one name table (core/plant/choice_names.hpp) gives the file's names, their order
  // (the value is the index) and the loader's noun; `field` returns a reference to the enum.
  template <class Enum, std::size_t N, class Field>
  Setting& choice(const char* path, const char* label, const ChoiceNames<Enum, N>& names, const char* help,
                  Field field) {
    Setting& s = add(path, label, "", kAny, Display{0, static_cast<double>(N - 1), 0, SettingScale::Linear}, help);
    s.kind = SettingKind::Choice;
    s.legal = LegalRange{0, true, static_cast<double>(N - 1), true};
    s.noun = names.noun;
    for (const Named<Enum>& e : names.entries) s.choices.push_back(e.name);
    s.get = [field, names](const Scenario& sc, std::size_t i) { return static_cast<double>(names.index(field(sc, i))); };
    s.set = [field, names](Scenario& sc, std::size_t i, double v) {
      field(sc, i) = names.entries[static_cast<std::size_t>(std::lround(v))].value;
    };
    return s;
  }

  std::vector<Setting> take() { return std::move(settings_); }
  Setting& last() { return settings_.back(); }
  std::size_t size() const { return settings_.size(); }
  Setting& at(std::size_t k) { return settings_[k]; }

 private:
  Setting& add(const std::string& path, const char* label, const char* unit, const LegalRange& legal,
               const Display& display, const char* help) {
    Setting s;
    s.path = path;
    s.label = label;
    s.unit = unit;
    s.displayUnit = unit;
    s.help = help;
    s.group = group_;
    s.apply = apply_;
    s.advanced = advanced_;
    s.list = listOf(path);
    s.legal = legal;
    s.displayMin = display.min;
    s.displayMax = display.max;
    s.decimals = display.decimals;
    s.scale = display.scale;
    s.sliderGain = display.scale == SettingScale::Log ? 4.0 : (display.max - display.min) / 8.0;
    settings_.push_back(std::move(s));
    return settings_.back();
  }

  SettingGroup group_ = SettingGroup::Advanced;
  SettingApply apply_ = SettingApply::Live;
  bool advanced_ = false;
  std::vector<Setting> settings_;
};

// The estimator's settings and the sensors' additions (settings_estimation.cpp).
void estimation(Table& t);

}  // namespace settings_table
}  // namespace mpc
