#pragma once
// The words and colours of the status bar and the HUD over the 3D view, computed from a snapshot
// or a recorded sample alone: no widget, no window, so that a test can read them directly.
#include <QCoreApplication>
#include <QString>

#include "core/sim/sample_record.hpp"
#include "ui/sim/simulation_worker.hpp"

namespace mpcui {

// One badge of the status bar: its text and, when the operator should look, a background colour
// (a CSS colour name; empty = the bar's own).
struct Badge {
  QString text;
  QString background;
  bool operator==(const Badge& o) const { return text == o.text && background == o.background; }
};

struct StatusBadges {
  Badge time, position, attitude, contraction, clearance;
};

class StatusText {
  Q_DECLARE_TR_FUNCTIONS(StatusText)

 public:
  static constexpr const char* kWarning = "#b35a00";    // a solve fell back, a contraction was relaxed
  static constexpr const char* kCollision = "#c0392b";  // the vehicle touched an obstacle

  static QString speedName(SimSpeed speed);
  // The idle state (no snapshot yet, or a new run without a sample): dashes.
  static StatusBadges idleBadges();
  static StatusBadges badges(const SimSnapshot& s);
  // "1.0× real time · 24 fps"
  static QString rate(double realTimeFactor, double framesPerSecond);
  // The live HUD: time, run state (with the speed while running), avoidance, detected obstacles,
  // a collision.
  static QString liveHud(const SimSnapshot& s, SimSpeed speed);
  // The HUD while a recorded sample of the current run is shown.
  static QString replayHud(const mpc::SampleRecord& r);
  // The HUD past the current run's end, where only kept runs have samples.
  static QString replayPastEndHud(double t);
  // `shortBy`: the vehicle's distance to the last waypoint at the end (m); beyond
  // mpc::kArrivalTolerance the message says the mission was not completed.
  static QString finished(double t, double shortBy = 0.0);
  // A message for the status bar in plain text: rich-text labels' indices kept readable
  // ("P<sub>i</sub><sup>obs</sup> z" -> "P_i^obs z"), every other tag dropped.
  static QString plainText(const QString& text);
  static QString stopped(const std::string& error);
  // Help > Controls: the mouse, the keys and the frame, in rich text.
  static QString controlsHelp();
};

}  // namespace mpcui
