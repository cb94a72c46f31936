#include "core/sim/sweep.hpp"

#include <cmath>
#include <cstdio>

#include "core/io/scenario_edit.hpp"

namespace mpc {

bool makeSweepAxis(const std::string& path, double from, double to, int count, SweepAxis* axis, std::string* error) {
  if (!std::isfinite(from) || !std::isfinite(to) || count < 1 || count > kMaxSweepCount) {
    *error = path + ": expected finite FROM and TO and 1 <= COUNT <= " + std::to_string(kMaxSweepCount);
    return false;
  }
  axis->path = path;
  axis->values.clear();
  // The last value is TO as typed: from + (to - from) can round away from it (0.2 + 0.7 is
  // 0.8999999999999999), which would fly a value the label does not show or leave a legal range.
  for (int i = 0; i < count; ++i)
    axis->values.push_back(count == 1 ? from : i == count - 1 ? to : from + (to - from) * i / (count - 1));
  return true;
}

bool parseSweepAxis(const std::string& text, SweepAxis* axis, std::string* error) {
  const size_t eq = text.find('=');
  double from = 0, to = 0;
  int count = 0;
  char tail = 0;
  if (eq == std::string::npos || std::sscanf(text.c_str() + eq + 1, "%lf:%lf:%d%c", &from, &to, &count, &tail) != 3 ||
      !makeSweepAxis(text.substr(0, eq), from, to, count, axis, error)) {
    *error = text + ": expected PATH=FROM:TO:COUNT with 1 <= COUNT <= " + std::to_string(kMaxSweepCount);
    return false;
  }
  return true;
}

std::size_t sweepPointCount(const std::vector<SweepAxis>& axes) {
  std::size_t count = 1;
  for (const SweepAxis& a : axes) count *= a.values.size();
  return count;
}

bool sweepPoint(const Scenario& scenario, const std::vector<SweepAxis>& axes, std::size_t index, StudyPoint* point,
                std::string* error) {
  point->scenario = scenario;
  point->values.clear();
  const std::size_t inner = axes.size() > 1 ? axes[1].values.size() : 1;
  const std::size_t at[2] = {index / inner, index % inner};
  for (std::size_t axis = 0; axis < axes.size() && axis < 2; ++axis) {
    const double value = axes[axis].values[at[axis]];
    if (!setScenarioNumber(&point->scenario, axes[axis].path, value, error)) return false;
    char text[64];
    std::snprintf(text, sizeof text, "%.6g", value);
    point->values.push_back(text);
  }
  return true;
}

bool checkSweepValues(const Scenario& scenario, const std::vector<SweepAxis>& axes, std::string* error) {
  for (const SweepAxis& axis : axes) {
    for (const double value : axis.values) {
      Scenario trial = scenario;
      if (!setScenarioNumber(&trial, axis.path, value, error)) return false;
    }
  }
  return true;
}

bool sweepPoints(const Scenario& scenario, const std::vector<SweepAxis>& axes, std::vector<StudyPoint>* points,
                 std::string* error) {
  const std::size_t count = sweepPointCount(axes);
  for (std::size_t i = 0; i < count; ++i) {
    StudyPoint point;
    if (!sweepPoint(scenario, axes, i, &point, error)) return false;
    points->push_back(std::move(point));
  }
  return true;
}

}  // namespace mpc
