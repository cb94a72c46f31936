#include "number_format.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mpcui::fmt {

QString fixed(double value, int decimals) {
  if (value == std::numeric_limits<double>::infinity()) return QString::fromUtf8("\xE2\x88\x9E");
  const double scale = std::pow(10.0, decimals);
  if (std::round(value * scale) == 0.0) value = 0.0;  // no "-0.00"
  return QString::number(value, 'f', decimals);
}

QString metres(double m) { return fixed(m, kLengthDecimals) + QStringLiteral(" m"); }

QString clearance(double m) {
  return std::isfinite(m) ? fixed(m, kClearanceDecimals) + QStringLiteral(" m") : fixed(m, kClearanceDecimals);
}

QString speed(double mps) { return fixed(mps, kSpeedDecimals) + QStringLiteral(" m/s"); }

QString seconds(double s) { return time(s) + QStringLiteral(" s"); }

QString time(double s) { return fixed(s, kTimeDecimals); }

QString vector(const Eigen::Vector3d& v, int decimals) {
  // Trailing zeros dropped per component ("0" rather than "0.00"), one rounding for all three.
  auto part = [decimals](double x) {
    QString t = fixed(x, decimals);
    if (t.contains(QLatin1Char('.'))) {
      while (t.endsWith(QLatin1Char('0'))) t.chop(1);
      if (t.endsWith(QLatin1Char('.'))) t.chop(1);
    }
    return t;
  };
  return QStringLiteral("%1, %2, %3").arg(part(v.x()), part(v.y()), part(v.z()));
}

double tickStep(double lo, double hi, int ticks) {
  const double raw = std::abs(hi - lo) / std::max(1, ticks - 1);
  if (!(raw > 0.0) || !std::isfinite(raw)) return 1.0;
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (m * decade >= raw * 0.999) return m * decade;
  return 10.0 * decade;
}

QString tickFormat(double step) {
  int decimals = 0;
  if (step > 0.0 && std::isfinite(step)) decimals = std::clamp(static_cast<int>(std::ceil(-std::log10(step) - 1e-9)), 0, 6);
  return QStringLiteral("%.%1f").arg(decimals);
}

}  // namespace mpcui::fmt
