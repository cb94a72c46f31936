#include "status_text.hpp"

#include "ui/status/number_format.hpp"

#include <cmath>

#include <QRegularExpression>

#include "core/io/scenario.hpp"
#include "core/sim/run_summary.hpp"

namespace mpcui {

namespace {
bool bad(mpc::SolveStatus st) { return st == mpc::SolveStatus::Infeasible || st == mpc::SolveStatus::Fallback; }

QString clearanceText(double minClearance) {
  return fmt::clearance(minClearance);
}
}  // namespace

QString StatusText::speedName(SimSpeed s) {
  switch (s) {
    case SimSpeed::RealTime:
      return tr("real time");
    case SimSpeed::Double:
      return QString::fromUtf8("2\xC3\x97");
    case SimSpeed::Five:
      return QString::fromUtf8("5\xC3\x97");
    case SimSpeed::AsFastAsPossible:
      return tr("as fast as it goes");
  }
  return {};
}

StatusBadges StatusText::idleBadges() {
  StatusBadges b;
  b.time = {tr("t = 0.00 s"), {}};
  b.position = {tr("position: \xE2\x80\x94"), {}};
  b.attitude = {tr("attitude: \xE2\x80\x94"), {}};
  b.contraction = {tr("contraction: \xE2\x80\x94"), {}};
  b.clearance = {tr("clearance: \xE2\x80\x94"), {}};
  return b;
}

StatusBadges StatusText::badges(const SimSnapshot& s) {
  StatusBadges b = idleBadges();
  b.time = {tr("t = %1 / %2 s").arg(fmt::time(s.time), fmt::time(mpc::runDuration(s.scenario))), {}};
  if (!s.haveRecord) return b;
  const mpc::SampleRecord& r = s.last;
  const QString warning = QLatin1String(kWarning);
  b.position = {
      tr("position: %1 %2 ms").arg(QLatin1String(mpc::toString(r.positionStatus))).arg(r.positionSolveMs, 0, 'f', 1),
      bad(r.positionStatus) ? warning : QString()};
  b.attitude = {
      tr("attitude: %1 %2 ms").arg(QLatin1String(mpc::toString(r.attitudeStatus))).arg(r.attitudeSolveMs, 0, 'f', 1),
      bad(r.attitudeStatus) ? warning : QString()};
  b.contraction = {r.contractionOk()
                       ? tr("contraction held")
                       : tr("contraction relaxed (%1%2)")
                             .arg(r.positionContractionOk ? "" : "position")
                             .arg(r.attitudeContractionOk ? "" : (r.positionContractionOk ? "attitude" : ", attitude")),
                   r.contractionOk() ? QString() : warning};
  // A state gone non-finite has no clearance (it showed as ∞): the run failed, and says why.
  if (const std::string failure = mpc::nonFiniteProblem(r); !failure.empty()) {
    b.clearance = Badge{tr("RUN FAILED: %1").arg(QString::fromStdString(failure)), QLatin1String(kCollision)};
    return b;
  }
  const QString clearance = clearanceText(r.minClearance);
  b.clearance =
      s.collision
          ? Badge{tr("COLLISION (min %1) \xC2\xB7 clearance %2").arg(fmt::clearance(s.minClearance), clearance),
                  QLatin1String(kCollision)}
          : Badge{tr("clearance %1").arg(clearance), {}};
  return b;
}

QString StatusText::rate(double realTimeFactor, double framesPerSecond) {
  return tr("%1\xC3\x97 real time \xC2\xB7 %2 fps").arg(realTimeFactor, 0, 'f', 1).arg(framesPerSecond, 0, 'f', 0);
}

QString StatusText::liveHud(const SimSnapshot& s, SimSpeed speed) {
  const bool nonFinite = s.haveRecord && !mpc::nonFiniteProblem(s.last).empty();
  const QString state = !s.error.empty() ? tr("stopped on an error")
                        : nonFinite      ? tr("FAILED: the state became non-finite")
                        : s.finished     ? tr("finished")
                        : s.running      ? tr("running, %1").arg(speedName(speed))
                                         : tr("paused");
  int detected = 0;
  for (bool b : s.detected) detected += b;
  const QString known = std::isfinite(s.scenario.detectionRange)
                            ? tr("obstacles detected: %1/%2 (range %3 m)")
                                  .arg(detected)
                                  .arg(s.detected.size())
                                  .arg(s.scenario.detectionRange)
                            : tr("%1 obstacle(s), all known").arg(s.scenario.obstacles.size());
  // The collision note leads: the line wraps in a narrow view, and the note is what must be seen.
  return tr("%5t = %1 s  \xC2\xB7  %2  \xC2\xB7  avoidance: %3  \xC2\xB7  %4")
      .arg(fmt::time(s.time))
      .arg(state)
      .arg(QLatin1String(mpc::toString(s.scenario.avoidance)))
      .arg(known)
      .arg(s.collision ? tr("COLLISION  \xC2\xB7  ") : QString());
}

QString StatusText::plainText(const QString& text) {
  if (!text.contains(QLatin1Char('<'))) return text;
  // "P<sub>i</sub><sup>obs</sup>" reads "P_i^obs": the indices stay apart from the name.
  QString plain = text;
  static const QRegularExpression sub(QStringLiteral("<sub>(.*?)</sub>"));
  static const QRegularExpression sup(QStringLiteral("<sup>(.*?)</sup>"));
  static const QRegularExpression tag(QStringLiteral("<[^>]*>"));
  plain.replace(sub, QStringLiteral("_\\1")).replace(sup, QStringLiteral("^\\1")).remove(tag);
  return plain.replace(QLatin1String("&lt;"), QLatin1String("<"))
      .replace(QLatin1String("&gt;"), QLatin1String(">"))
      .replace(QLatin1String("&amp;"), QLatin1String("&"));
}

QString StatusText::replayHud(const mpc::SampleRecord& r) {
  return tr("replay t = %1 s  \xC2\xB7  position error %2 m  \xC2\xB7  clearance %3  \xC2\xB7  %4  \xC2\xB7  Live: "
            "back to the flight")
      .arg(fmt::time(r.t))
      .arg(fmt::fixed((r.state.position - r.referencePosition).norm(), fmt::kClearanceDecimals))
      .arg(clearanceText(r.minClearance))
      .arg(r.contractionOk() ? tr("contraction held") : tr("contraction relaxed"));
}

QString StatusText::replayPastEndHud(double t) {
  return tr("replay t = %1 s  \xC2\xB7  kept runs at their dots  \xC2\xB7  Live: back to the flight").arg(fmt::time(t));
}

QString StatusText::finished(double t, double shortBy) {
  if (shortBy > mpc::kArrivalTolerance)
    return tr("Run finished at t = %1 s, NOT ARRIVED: the vehicle ended %2 m from the last waypoint (a longer "
              "duration, or \"auto\", lets it get there).")
        .arg(fmt::time(t))
        .arg(fmt::fixed(shortBy, fmt::kLengthDecimals));
  return tr("Run finished at t = %1 s: Start runs it again from t = 0, File \xE2\x96\xB8 Export Run as CSV saves it.")
      .arg(fmt::time(t));
}

QString StatusText::stopped(const std::string& error) {
  return tr("Simulation stopped: %1").arg(QString::fromStdString(error));
}

QString StatusText::controlsHelp() {
  return tr(
      "<b>Camera</b>: left-drag on empty space orbits (Alt+left-drag in any tool), middle-drag pans, right-drag or the "
      "wheel zooms. F fits, T/Shift+S/I are the top/side/iso views.<br><b>Tools</b> (1-4): select/move, edit path, "
      "place sphere, place cylinder. Shift while dragging changes altitude. Delete removes the selection, Esc clears "
      "it.<br><b>Simulation</b>: Space start/pause, S one step, R reset. Edits apply at the next control "
      "period.<br><b>Frame</b>: the paper's x, y, z with z pointing down; altitude = \xE2\x88\x92z.");
}

}  // namespace mpcui
