#pragma once
// One text per kind of quantity, for every place that shows a number to the operator: the status
// bar, the HUD, the replay timeline, the mission and comparison tables, the sweep and the plots'
// tick labels. A value that rounds to zero is shown as 0, never "-0.000" (which reads as a
// collision in a clearance column).
#include <QString>

#include <Eigen/Core>

namespace mpcui::fmt {

inline constexpr int kLengthDecimals = 2;     // positions, radii, path lengths, m
inline constexpr int kClearanceDecimals = 3;  // clearances and tracking errors, m: millimetres count
inline constexpr int kSpeedDecimals = 2;      // m/s
inline constexpr int kTimeDecimals = 2;       // simulated time, s
inline constexpr int kSolveDecimals = 2;      // solve times, ms

// `value` at `decimals`, without a minus sign on a rounded zero; "∞" for +infinity.
QString fixed(double value, int decimals);
QString metres(double m);     // "1.25 m"
QString clearance(double m);  // "0.035 m", "∞"
QString speed(double mps);    // "0.50 m/s"
QString seconds(double s);    // "2.90 s"
// Simulated time without its unit ("2.90"), as the time fields and the replay label show it.
QString time(double s);
// "x, y, z" at `decimals`, e.g. a velocity cell "-0.64, 0.69, 0".
QString vector(const Eigen::Vector3d& v, int decimals);
// A chart axis over [lo, hi] with about `ticks` ticks: a round step (1, 2 or 5 times a power of
// ten) and the printf format of its labels, one number of decimals for the whole axis ("%.2f").
double tickStep(double lo, double hi, int ticks);
QString tickFormat(double step);

}  // namespace mpcui::fmt
