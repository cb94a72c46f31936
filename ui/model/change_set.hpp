#pragma once
// What an edit of the document changed, as the document announces it (ScenarioDocument::changed)
// and as the worker receives it with the scenario. What a change does to a running simulation
// (live or restart) is not decided here: Simulation::applyScenario decides it from the settings
// description (core/io/settings.hpp).
namespace mpcui {

struct ChangeSet {
  enum Kind : unsigned {
    Reference = 1u << 0,
    Obstacles = 1u << 1,
    Avoidance = 1u << 2,
    PositionParams = 1u << 3,
    AttitudeParams = 1u << 4,
    DetectionRange = 1u << 5,
    Duration = 1u << 6,
    Structure = 1u << 7,  // a setting whose record restarts the run (SettingApply::Restart)
    GeoOrigin = 1u << 8,  // mission data: applies live
    Settings = 1u << 9,   // vehicle, environment, sensors, model error (ScenarioDocument::setSettings)
    Boundaries = 1u << 10,  // inclusion fences: mission data, applies live
  };
  unsigned kinds = 0;
  // A new document (New, Open, a restored autosave): everything changed and a new run begins,
  // even when the scenario is equal to the old one.
  bool replaced = false;

  bool has(Kind kind) const { return replaced || (kinds & kind) != 0; }
  bool empty() const { return !replaced && kinds == 0; }
  ChangeSet& operator|=(const ChangeSet& other) {
    kinds |= other.kinds;
    replaced = replaced || other.replaced;
    return *this;
  }
};

}  // namespace mpcui
