#include "mpc_sim_study.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <map>
#include <memory>

#include "core/io/output_file.hpp"
#include "core/sim/study_stream.hpp"

namespace {

using Clock = std::chrono::steady_clock;

// Runs done, runs/s and the time left, on stderr every few seconds (never with --quiet), and
// once, when the study will take more than an hour, how long that is and how to split it.
class Progress {
 public:
  Progress(std::size_t total, bool quiet) : total_(total), quiet_(quiet), start_(Clock::now()), last_(start_) {}

  void done(std::size_t count) {
    if (quiet_) return;
    const Clock::time_point now = Clock::now();
    if (now - last_ < std::chrono::seconds(kEverySeconds) || count >= total_) return;
    last_ = now;
    const double seconds = std::chrono::duration<double>(now - start_).count();
    const double rate = count / seconds;
    const double left = (total_ - count) / rate;
    std::fprintf(stderr, "mpc-sim: %zu of %zu runs (%.1f %%), %.3g runs/s, ETA %s\n", count, total_,
                 100.0 * count / total_, rate, duration(left).c_str());
    if (left > 3600 && !warned_) {
      warned_ = true;
      std::fprintf(stderr,
                   "mpc-sim: note: at this rate the study needs about %s more on this machine; --shard K/N splits it "
                   "over machines (scripts/monte-carlo-slurm.sh, scripts/monte-carlo-parallel.sh)\n",
                   duration(left).c_str());
    }
  }

  void finish(std::size_t count) const {
    if (quiet_) return;
    const double seconds = std::chrono::duration<double>(Clock::now() - start_).count();
    std::fprintf(stderr, "mpc-sim: %zu of %zu runs done in %s (%.3g runs/s)\n", count, total_, duration(seconds).c_str(),
                 seconds > 0 ? count / seconds : 0.0);
  }

  double seconds() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

 private:
  static constexpr int kEverySeconds = 3;
  static std::string duration(double s) {
    char text[64];
    if (s < 120) std::snprintf(text, sizeof text, "%.0f s", s);
    else if (s < 7200) std::snprintf(text, sizeof text, "%.0f min", s / 60);
    else if (s < 172800) std::snprintf(text, sizeof text, "%.1f h", s / 3600);
    else std::snprintf(text, sizeof text, "%.1f days", s / 86400);
    return text;
  }

  std::size_t total_;
  bool quiet_, warned_ = false;
  Clock::time_point start_, last_;
};

// Failed runs (non-finite state) are named on stderr, the first few of them, and counted.
class Failures {
 public:
  void note(std::size_t run, const std::string& label, const std::string& failure) {
    if (++count_ <= 5) std::fprintf(stderr, "mpc-sim: run %zu (%s) FAILED: %s\n", run, label.c_str(), failure.c_str());
  }
  int exitCode() const {
    if (count_ > 5) std::fprintf(stderr, "mpc-sim: %zu runs FAILED in all\n", count_);
    return count_ > 0 ? kExitRunFailed : 0;
  }

 private:
  std::size_t count_ = 0;
};

// The points of the study, built on demand: a grid of a million points is never held.
struct Grid {
  std::size_t count;
  std::function<bool(std::size_t index, mpc::StudyPoint* point, std::string* error)> point;
};

std::string heading(const std::vector<std::string>& columns, const std::vector<std::string>& values) {
  std::string text;
  for (std::size_t c = 0; c < values.size() && c < columns.size(); ++c) text += (c ? ", " : "") + columns[c] + " = " + values[c];
  return text;
}

int flyMonteCarlo(const Grid& grid, std::size_t obstacles, std::uint64_t base, const StudyOptions& o) {
  const std::size_t realisations = static_cast<std::size_t>(o.realisations);
  const std::size_t total = grid.count * realisations;
  const mpc::Slice slice = mpc::shardSlice(total, o.shard, o.shards);
  std::unique_ptr<mpc::StudyCsvStream> csv;
  std::string error;
  if (!o.outPath.empty()) {
    csv = std::make_unique<mpc::StudyCsvStream>(o.outPath, o.sweepColumns, total, obstacles);
    if (!csv->open(&error)) return std::fprintf(stderr, "mpc-sim: %s\n", error.c_str()), 1;
  }
  if (!o.quiet && o.shards > 1)
    std::printf("shard %d of %d: runs %zu..%zu of %zu\n", o.shard, o.shards, slice.begin, slice.end - 1, total);
  std::map<std::size_t, mpc::MonteCarloTally> tallies;  // per point of the shard
  std::map<std::size_t, std::vector<std::string>> values;
  Progress progress(slice.end - slice.begin, o.quiet);
  Failures failures;
  bool outputFailed = false;
  const auto make = [&](std::size_t index, mpc::RunRequest* request, std::string* why) {
    mpc::StudyPoint point;
    if (!grid.point(index / realisations, &point, why)) return false;
    *request = mpc::monteCarloRun(point, index / realisations, o.realisations, base, index).request;
    return true;
  };
  const auto take = [&](std::size_t index, const mpc::RunSummary& summary, std::string* why) {
    const std::size_t p = index / realisations;
    mpc::StudyPoint point;
    if (!values.count(p)) {
      if (!grid.point(p, &point, why)) return false;
      values[p] = point.values;
    }
    const std::uint64_t seed = base + index % realisations;
    if (!summary.failure.empty()) failures.note(index, heading(o.sweepColumns, values[p]) + " seed " + std::to_string(seed), summary.failure);
    tallies[p].add(summary);
    progress.done(index - slice.begin + 1);
    if (csv && !csv->add({index, values[p], seed, summary}, why)) return !(outputFailed = true);
    return true;
  };
  if (!mpc::streamRuns(slice.begin, slice.end, 0, make, take, &error)) {
    std::fprintf(stderr, "mpc-sim: %s%s\n", outputFailed ? "" : "--sweep: ", error.c_str());
    return outputFailed ? 1 : 2;
  }
  progress.finish(slice.end - slice.begin);
  if (!o.quiet) {
    for (const auto& [p, tally] : tallies) {
      if (!values[p].empty()) std::printf("%s== %s\n", p != tallies.begin()->first ? "\n" : "", heading(o.sweepColumns, values[p]).c_str());
      std::fputs(mpc::formatMonteCarlo(tally.stats()).c_str(), stdout);
    }
    std::printf("wall time: %.1f s for %zu runs\n", progress.seconds(), slice.end - slice.begin);
  }
  if (csv && !csv->commit(&error)) return std::fprintf(stderr, "mpc-sim: %s\n", error.c_str()), 1;
  return failures.exitCode();
}

}  // namespace

int runMonteCarloStudy(const mpc::Scenario& scenario, const std::vector<mpc::SweepAxis>& axes, const StudyOptions& o) {
  std::string error;
  mpc::StudyPoint first;
  if (!mpc::checkSweepValues(scenario, axes, &error) || !mpc::sweepPoint(scenario, axes, 0, &first, &error))
    return std::fprintf(stderr, "mpc-sim: --sweep: %s\n", error.c_str()), 2;
  const std::uint64_t base = o.haveSeed ? o.seed : first.scenario.environment.seedValue();
  const Grid grid{mpc::sweepPointCount(axes), [&](std::size_t i, mpc::StudyPoint* p, std::string* e) {
                    return mpc::sweepPoint(scenario, axes, i, p, e);
                  }};
  return flyMonteCarlo(grid, scenario.obstacles.size(), base, o);
}

int runMonteCarloStudy(const std::vector<mpc::StudyPoint>& points, std::size_t obstacles, const StudyOptions& o) {
  const std::uint64_t base = o.haveSeed ? o.seed : points.front().scenario.environment.seedValue();
  const Grid grid{points.size(), [&](std::size_t i, mpc::StudyPoint* p, std::string*) {
                    *p = points[i];
                    return true;
                  }};
  return flyMonteCarlo(grid, obstacles, base, o);
}

void printSummaryHeader(int width, const std::string& firstColumn) {
  std::printf("%-*s %9s %10s %9s %9s %7s %8s %17s %17s %7s\n", width, firstColumn.c_str(), "collision", "min clear",
              "max err", "final err", "no-contr", "failures", "pos med/p99 ms", "att med/p99 ms", "RTF");
}

void printSummaryRow(int width, const std::string& label, const mpc::RunSummary& s) {
  if (!s.failure.empty()) {  // no verdict for a run whose state turned non-finite
    std::printf("%-*s %9s  %s\n", width, label.c_str(), "FAILED", s.failure.c_str());
    return;
  }
  char pos[32], att[32];
  std::snprintf(pos, sizeof pos, "%.3f/%.2f", s.positionSolveMedianMs, s.positionSolveP99Ms);
  std::snprintf(att, sizeof att, "%.3f/%.2f", s.attitudeSolveMedianMs, s.attitudeSolveP99Ms);
  std::printf("%-*s %9s %+10.4f %9.4f %9.4f %7d %8d %17s %17s %6.1fx\n", width, label.c_str(), s.collision ? "YES" : "no",
              s.minClearance(), s.maxTrackingError, s.finalTrackingError, s.contractionViolations,
              s.positionFailures + s.attitudeFailures, pos, att, s.realTimeFactor);
}

int runSweepStudy(const mpc::Scenario& scenario, const std::vector<mpc::SweepAxis>& axes, const std::string& outPath,
                  bool quiet) {
  std::string error;
  mpc::StudyPoint first;
  if (!mpc::checkSweepValues(scenario, axes, &error) || !mpc::sweepPoint(scenario, axes, 0, &first, &error))
    return std::fprintf(stderr, "mpc-sim: --sweep: %s\n", error.c_str()), 2;
  std::vector<std::string> columns;
  for (const mpc::SweepAxis& a : axes) columns.push_back(a.path);
  std::string header;
  for (const std::string& c : columns) header += (header.empty() ? "" : ",") + c;
  // The label column as wide as its widest value, known from the axes without the grid.
  int width = std::max<int>(24, static_cast<int>(header.size()));
  int labelWidth = static_cast<int>(axes.size()) - 1;
  for (const mpc::SweepAxis& a : axes) {
    int widest = 0;
    for (const double v : a.values) widest = std::max(widest, std::snprintf(nullptr, 0, "%.6g", v));
    labelWidth += widest;
  }
  width = std::max(width, labelWidth);
  mpc::AtomicFile csv(outPath, mpc::FileSync::Durable);
  if (!outPath.empty()) {
    if (!csv.open(&error)) return std::fprintf(stderr, "mpc-sim: %s\n", error.c_str()), 1;
    csv.write(mpc::summaryCsvHeader(columns));  // a failure sticks: the first row's write reports it
  }
  if (!quiet) printSummaryHeader(width, header);
  const std::size_t total = mpc::sweepPointCount(axes);
  Progress progress(total, quiet);
  Failures failures;
  bool outputFailed = false;
  const auto make = [&](std::size_t index, mpc::RunRequest* request, std::string* why) {
    mpc::StudyPoint point;
    if (!mpc::sweepPoint(scenario, axes, index, &point, why)) return false;
    request->scenario = std::move(point.scenario);
    return true;
  };
  const auto take = [&](std::size_t index, const mpc::RunSummary& summary, std::string* why) {
    mpc::StudyPoint point;
    if (!mpc::sweepPoint(scenario, axes, index, &point, why)) return false;
    std::string label;
    for (const std::string& v : point.values) label += (label.empty() ? "" : ",") + v;
    if (!summary.failure.empty()) failures.note(index, label, summary.failure);
    if (!quiet) printSummaryRow(width, label, summary);
    progress.done(index + 1);
    if (!outPath.empty() && !csv.write(mpc::summaryCsvRow({point.values, summary}))) {
      outputFailed = true;
      csv.commit(why);  // the write's own reason
      return false;
    }
    return true;
  };
  if (!mpc::streamRuns(0, total, 0, make, take, &error)) {
    std::fprintf(stderr, "mpc-sim: %s%s\n", outputFailed ? "" : "--sweep: ", error.c_str());
    return outputFailed ? 1 : 2;
  }
  progress.finish(total);
  if (!outPath.empty() && !csv.commit(&error)) return std::fprintf(stderr, "mpc-sim: %s\n", error.c_str()), 1;
  return failures.exitCode();
}
