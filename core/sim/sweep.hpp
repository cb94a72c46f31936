#pragma once
// A grid over one or two numeric settings, named by their path in the scenario file: what
// `mpc-sim --sweep PATH=FROM:TO:COUNT` flies and what the planner's Compare > Sweep... flies.
#include <string>
#include <vector>

#include "core/sim/monte_carlo.hpp"

namespace mpc {

struct SweepAxis {
  std::string path;            // e.g. "position_mpc.k1", "obstacles[0].penalty.K"
  std::vector<double> values;  // COUNT values evenly spaced from FROM to TO
};

constexpr int kMaxSweepCount = 1000;

// FROM, FROM + step, ..., TO (one value, FROM, when count is 1). False with `error` when the
// numbers are not finite or count is outside [1, kMaxSweepCount].
bool makeSweepAxis(const std::string& path, double from, double to, int count, SweepAxis* axis, std::string* error);
// "PATH=FROM:TO:COUNT"; the error quotes `text`.
bool parseSweepAxis(const std::string& text, SweepAxis* axis, std::string* error);
// One point per combination, the first axis outermost, each value applied through the checked
// setter (a value the file would refuse, or a path that names no setting, is an error naming it).
bool sweepPoints(const Scenario& scenario, const std::vector<SweepAxis>& axes, std::vector<StudyPoint>* points,
                 std::string* error);

// The study's grid without holding it: how many points, and point `index` (first axis outermost),
// each value applied through the checked setter as sweepPoints does.
std::size_t sweepPointCount(const std::vector<SweepAxis>& axes);
bool sweepPoint(const Scenario& scenario, const std::vector<SweepAxis>& axes, std::size_t index, StudyPoint* point,
                std::string* error);
// Every value of every axis tried alone on `scenario`, so that a value the file refuses is named
// before anything flies (a combination refused only with another value is found when built).
bool checkSweepValues(const Scenario& scenario, const std::vector<SweepAxis>& axes, std::string* error);

}  // namespace mpc
