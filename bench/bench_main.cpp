// Benchmarks of the two MPCs on the paper's scenario (section 4, constraint mode, both obstacles):
//
//   replay/<loop>/<config>     every sample of one recorded closed-loop run, replayed in order
//                              (fresh controller per replay) with each solver configuration:
//                              time per solve, evaluations, cost and constraints at the solution;
//   closed_loop/<state>/<cfg>  the whole 28 s run with that configuration in both loops: wall time,
//                              real-time factor and what the flight looked like;
//   scaling/<what>/<n>         our configuration against the horizon length and the number of
//                              detected obstacles, on the same recorded states.
//
// Times are per solve (manual timing around PositionMpc::solve / AttitudeMpc::solve only). Each
// configuration replays the run kReplays times; median_us / p99_us / mean_us are over the samples
// of each sample's fastest replay, raw_median_us / raw_p99_us over every timed solve.
#include <benchmark/benchmark.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/control/attitude_mpc.hpp"
#include "core/control/position_mpc.hpp"
#include "core/sim/run_summary.hpp"
#include "core/io/scenario.hpp"
#include "core/sim/simulation.hpp"
#include "recording.hpp"

namespace mpc_bench {
void registerWorldShapes();  // world_shapes.cpp
void registerEstimation();   // estimation.cpp
}

namespace {

using mpc::NloptAlgorithm;
using mpc::SolverOptions;
using mpc::Vec3;
using mpc_bench::Recording;

// ---- what is run, and how often ------------------------------------------------------------

struct Config {
  std::string key;
  std::string label;
  SolverOptions options;
};

SolverOptions options(NloptAlgorithm algorithm, bool finiteDifferences = false) {
  SolverOptions o;
  o.algorithm = algorithm;
  o.finiteDifferenceGradients = finiteDifferences;
  return o;
}

SolverOptions withoutShortcuts() {
  SolverOptions o;
  o.exactShortcuts = false;
  return o;
}

SolverOptions withGaussNewton() {
  SolverOptions o;
  o.gaussNewton = true;
  return o;
}

SolverOptions withoutPositionSqp() {
  SolverOptions o;
  o.positionSqp = false;
  return o;
}

SolverOptions withoutSubspace() {
  SolverOptions o;
  o.subspaceReduction = false;
  return o;
}

const Config kOurs{"slsqp_analytic", "SQP fast path, SLSQP fallback (ours)", options(NloptAlgorithm::Slsqp)};
// The attitude loop's configuration under the same key, so that "ours" names both loops' product
// defaults everywhere (the closed loops pair the configurations by key).
const Config kOursAttitude{"slsqp_analytic", "Gauss-Newton SQP, SLSQP fallback (fast path)", withGaussNewton()};
const Config kPreviousAttitude{"slsqp_alone", "SLSQP alone, analytic gradients (previous round, default)", options(NloptAlgorithm::Slsqp)};

std::vector<Config> configs(bool positionLoop) {
  std::vector<Config> c{kOurs};
  if (positionLoop) {
    // What our two position-loop devices buy: the closed-form / contraction-only exact solutions,
    // and the reduction of the NLopt problem to the span of the constraint gradients.
    c.push_back({"slsqp_no_sqp", "SLSQP alone on the hard samples (previous round)", withoutPositionSqp()});
    c.push_back({"slsqp_no_shortcuts", "SLSQP, analytic, without exact shortcuts", withoutShortcuts()});
    c.push_back({"slsqp_no_subspace", "SLSQP, analytic, without subspace reduction", withoutSubspace()});
  } else {
    // The attitude loop's fast path against the previous round's solver, SLSQP alone.
    c.front() = kOursAttitude;
    c.push_back(kPreviousAttitude);
  }
  c.push_back({"slsqp_fd", "SLSQP, finite-difference gradients", options(NloptAlgorithm::Slsqp, true)});
  c.push_back({"mma", "MMA, analytic gradients", options(NloptAlgorithm::Mma)});
  c.push_back({"ccsaq", "CCSAQ, analytic gradients", options(NloptAlgorithm::Ccsaq)});
  c.push_back({"auglag_lbfgs", "AUGLAG + L-BFGS, analytic gradients", options(NloptAlgorithm::AugLag)});
  // The NLopt alternatives run alone, as the previous rounds measured them.
  for (Config& config : c) {
    if (!positionLoop && config.key != kOursAttitude.key) config.options.gaussNewton = false;
    if (positionLoop && config.key != kOurs.key) config.options.positionSqp = false;
  }
  return c;
}

struct Budget {
  int replays;  // whole replays of the recorded sequence
  int samples;  // replay only the first `samples` samples (0: all)
};

mpc::Scenario benchScenario() {
  mpc::Scenario s = mpc::paperScenario();
  s.avoidance = mpc::AvoidanceMode::Constraints;
  return s;
}

bool gQuick = false;  // --mpc_quick: one short replay each, for a smoke test

// Every configuration replays the run the same number of times, so that the per-sample best of
// the replays is the same estimator for all. The whole suite then takes about two minutes on a
// 2-core machine: MMA and CCSAQ take seconds per position replay (single solves up to the core's
// 250 ms cap), the finite-difference attitude loop about 30x ours.
constexpr int kReplays = 3;

Budget replayBudget() {
  if (gQuick) return {1, 40};
  return {kReplays, 0};
}

// The run's length, resolved ("auto": the arrival plus the settling time).
int scenarioSamples() { return static_cast<int>(std::lround(mpc::runDuration(benchScenario()) / benchScenario().sampleTime)); }

// ---- recorded run ---------------------------------------------------------------------------

const Recording& paperRecording() {
  static const Recording recording = mpc_bench::recordClosedLoop(benchScenario());
  return recording;
}

// ---- statistics -----------------------------------------------------------------------------

double percentile(std::vector<double> values, double fraction) {
  if (values.empty()) return 0.0;
  const size_t rank = static_cast<size_t>(std::ceil(fraction * static_cast<double>(values.size())));
  const size_t k = std::min(values.size() - 1, rank > 0 ? rank - 1 : 0);
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  return values[k];
}

double mean(const std::vector<double>& values) {
  double sum = 0.0;
  for (double v : values) sum += v;
  return values.empty() ? 0.0 : sum / static_cast<double>(values.size());
}

// ---- one solve and what it produced ----------------------------------------------------------

struct Outcome {
  double seconds = 0.0;     // wall clock
  double cpuSeconds = 0.0;  // this thread's CPU time (less sensitive to other load on the machine)
  double cost = 0.0;          // objective of the configuration's solution (same function for all)
  Vec3 first = Vec3::Zero();  // the applied control (u or gamma)
  bool contractionOk = true;
  mpc::SolveStatus status = mpc::SolveStatus::Converged;
  int evaluations = 0;
  double obstacleViolation = 0.0;  // m inside (radius + margin), position loop
  double contractionExcess = 0.0;  // L2 at the period end minus its bound, attitude loop
  int constraints = 0;             // rows in the last NLopt problem, position loop (0: closed form)
  bool fastPath = false;           // solved by the fast path (attitude: Gauss-Newton, position: SQP), NLopt not called
};

double elapsedSeconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

class PositionReplay {
 public:
  PositionReplay(const Recording& recording, const mpc::PositionMpcParams& params, const SolverOptions& options,
                 const std::vector<mpc::Obstacle>* obstacles = nullptr)
      : recording_(recording), params_(params), options_(options), obstacles_(obstacles) {}

  void restart() {
    mpc_ = std::make_unique<mpc::PositionMpc>(recording_.scenario.vehicle, params_, recording_.scenario.sampleTime);
    mpc_->setSolverOptions(options_);
    mpc_->setLagDecayRate(recording_.scenario.attitudeMpc.lambda);  // as mpc::Simulation sets it
  }

  Outcome solve(int k) {
    const mpc_bench::PositionInput& in = recording_.position[static_cast<size_t>(k)];
    const std::vector<mpc::Obstacle>& obstacles = obstacles_ ? *obstacles_ : in.known;
    const double cpuStart = threadCpuSeconds();
    const auto start = std::chrono::steady_clock::now();
    const mpc::PositionMpcResult r =
        mpc_->solve(in.X, in.t, recording_.reference, obstacles, recording_.scenario.avoidance, in.lag);
    Outcome out;
    out.seconds = elapsedSeconds(start);
    out.cpuSeconds = threadCpuSeconds() - cpuStart;
    out.first = r.u;
    out.contractionOk = r.contractionOk;
    out.status = r.status;
    out.evaluations = r.evaluations;
    out.fastPath = r.fastPath;
    if (r.status != mpc::SolveStatus::ClosedForm) out.constraints = mpc_->lastConstraintCount();
    // The NLopt objective of this sample (whitened variables) at the applied plan: it depends on
    // X, t and the reference only, so it is the same function for every configuration.
    const Eigen::VectorXd w = mpc_->model().whiten(mpc_->plan());
    out.cost = mpc_->lastObjective(w, nullptr);
    // Every obstacle at every predicted end point, against the true obstacle plus the margin.
    const double margin = params_.safetyMargin;
    for (const Vec3& p : mpc_->predictedPositions())
      for (const mpc::Obstacle& o : obstacles) {
        const Vec3 d = p - o.center;
        const double distance = std::sqrt(d.dot(o.constraintP.cwiseProduct(d)));
        out.obstacleViolation = std::max(out.obstacleViolation, o.radius + margin - distance);
      }
    return out;
  }

 private:
  const Recording& recording_;
  mpc::PositionMpcParams params_;
  SolverOptions options_;
  const std::vector<mpc::Obstacle>* obstacles_;
  std::unique_ptr<mpc::PositionMpc> mpc_;
};

class AttitudeReplay {
 public:
  AttitudeReplay(const Recording& recording, const SolverOptions& options) : recording_(recording), options_(options) {}

  void restart() {
    mpc_ = std::make_unique<mpc::AttitudeMpc>(recording_.scenario.vehicle, recording_.scenario.attitudeMpc,
                                              recording_.scenario.sampleTime);
    mpc_->setSolverOptions(options_);
    step_ = 0;
  }

  Outcome solve(int k) {
    const mpc_bench::AttitudeInput& in = recording_.attitude[static_cast<size_t>(k)];
    const double cpuStart = threadCpuSeconds();
    const auto start = std::chrono::steady_clock::now();
    const mpc::AttitudeMpcResult r = mpc_->solve(in.R, in.omega, in.Rd, in.omegaD, in.omegaDotD);
    Outcome out;
    out.seconds = elapsedSeconds(start);
    out.cpuSeconds = threadCpuSeconds() - cpuStart;
    out.first = r.gamma;
    out.contractionOk = r.contractionOk;
    out.status = r.status;
    out.evaluations = r.evaluations;
    out.fastPath = r.fastPath;
    // The model still holds this sample's problem; the period's end is `remaining` samples ahead.
    Eigen::VectorXd plan = mpc_->plan();
    mpc::AttitudeMpcModel& model = mpc_->model();
    const int remaining = model.steps() - step_ % model.steps();
    out.cost = model.cost(plan.data(), nullptr);
    out.contractionExcess = model.lyapunovAtStep(plan.data(), remaining, nullptr) - r.L2Bound;
    ++step_;
    return out;
  }

 private:
  const Recording& recording_;
  SolverOptions options_;
  std::unique_ptr<mpc::AttitudeMpc> mpc_;
  int step_ = 0;
};

// Our configuration's outcomes per sample (untimed replay, computed once), for the comparisons.
template <class Replay>
std::vector<Outcome> untimedReplay(Replay replay, int samples) {
  std::vector<Outcome> out;
  replay.restart();
  for (int k = 0; k < samples; ++k) out.push_back(replay.solve(k));
  return out;
}

const std::vector<Outcome>& reference(bool positionLoop) {
  static const std::vector<Outcome> position = [] {
    const Recording& r = paperRecording();
    return untimedReplay(PositionReplay(r, r.scenario.positionMpc, kOurs.options), static_cast<int>(r.position.size()));
  }();
  static const std::vector<Outcome> attitude = [] {
    const Recording& r = paperRecording();
    return untimedReplay(AttitudeReplay(r, kOursAttitude.options), static_cast<int>(r.attitude.size()));
  }();
  return positionLoop ? position : attitude;
}

// Our configuration's best time per sample, from its benchmark (registered and run first).
std::map<bool, std::vector<double>> gOurBest;

// Per sample, the fastest of the replays (us): every replay solves the same problems, so this is
// the cost of each solve with the noise of other load on the machine taken out.
struct Timings {
  std::vector<double> best;                       // per sample
  std::vector<double> all, cpu;                   // every timed solve, wall and thread CPU
};

std::vector<double> select(const std::vector<double>& perSample, const std::vector<bool>& keep) {
  std::vector<double> out;
  for (size_t i = 0; i < perSample.size() && i < keep.size(); ++i)
    if (keep[i]) out.push_back(perSample[i]);
  return out;
}

// Runs the replay as benchmark iterations, one solve each, and sets the counters.
template <class Replay>
void runReplay(benchmark::State& state, Replay& replay, int samples, bool compare, bool positionLoop, bool ours) {
  Timings t;
  t.best.assign(static_cast<size_t>(samples), std::numeric_limits<double>::infinity());
  std::vector<Outcome> last(static_cast<size_t>(samples));
  bool deterministic = true;
  int k = samples, replays = 0;
  for (auto _ : state) {
    if (k == samples) {
      replay.restart();
      k = 0;
      ++replays;
    }
    const Outcome o = replay.solve(k);
    state.SetIterationTime(o.seconds);
    const auto index = static_cast<size_t>(k);
    t.best[index] = std::min(t.best[index], 1e6 * o.seconds);
    t.all.push_back(1e6 * o.seconds);
    t.cpu.push_back(1e6 * o.cpuSeconds);
    if (replays > 1) deterministic = deterministic && (o.first - last[index].first).norm() == 0.0;
    last[index] = o;
    ++k;
  }
  if (ours) gOurBest[positionLoop] = t.best;

  auto& c = state.counters;
  c["samples"] = samples;
  c["replays"] = replays;
  c["deterministic"] = deterministic ? 1 : 0;
  // Headline statistics: over the samples, of each sample's best replay.
  c["median_us"] = percentile(t.best, 0.5);
  c["p99_us"] = percentile(t.best, 0.99);
  c["mean_us"] = mean(t.best);
  c["max_us"] = *std::max_element(t.best.begin(), t.best.end());
  // The same over every timed solve, as measured (includes whatever else the machine was doing).
  c["raw_median_us"] = percentile(t.all, 0.5);
  c["raw_p99_us"] = percentile(t.all, 0.99);
  c["cpu_median_us"] = percentile(t.cpu, 0.5);
  c["cpu_p99_us"] = percentile(t.cpu, 0.99);
  // PositionMpc stops a sample's NLopt runs after 0.25 s of wall clock (kMaxSolveSeconds, core):
  // solves that long were cut off by that cap, not by the solver.
  c["at_time_cap"] = static_cast<double>(std::count_if(t.best.begin(), t.best.end(), [](double us) { return us >= 245e3; }));
  std::vector<bool> ranNlopt;
  for (const Outcome& o : last) ranNlopt.push_back(o.status != mpc::SolveStatus::ClosedForm && !o.fastPath);
  const std::vector<double> nlopt = select(t.best, ranNlopt);
  if (!nlopt.empty()) c["nlopt_median_us"] = percentile(nlopt, 0.5);

  std::vector<double> evaluations;
  int closedForm = 0, capped = 0, failed = 0, contractionLost = 0;
  double obstacleViolation = 0.0, contractionExcess = 0.0;
  for (const Outcome& o : last) {
    evaluations.push_back(o.evaluations);
    closedForm += o.status == mpc::SolveStatus::ClosedForm || o.fastPath;
    capped += o.status == mpc::SolveStatus::IterationCap;
    failed += o.status == mpc::SolveStatus::Infeasible || o.status == mpc::SolveStatus::Fallback;
    contractionLost += !o.contractionOk;
    obstacleViolation = std::max(obstacleViolation, o.obstacleViolation);
    contractionExcess = std::max(contractionExcess, o.contractionExcess);
  }
  c["evals_mean"] = mean(evaluations);
  c["evals_median"] = percentile(evaluations, 0.5);
  c["evals_max"] = *std::max_element(evaluations.begin(), evaluations.end());
  c["closed_form"] = closedForm;
  c["iteration_cap"] = capped;
  c["failed"] = failed;
  c["contraction_lost"] = contractionLost;
  if (positionLoop) {
    c["obstacle_violation_mm"] = 1e3 * obstacleViolation;
    std::vector<double> rows;
    for (const Outcome& o : last)
      if (o.status != mpc::SolveStatus::ClosedForm) rows.push_back(o.constraints);
    c["nlopt_constraints_mean"] = mean(rows);
  } else {
    c["contraction_excess"] = contractionExcess;
  }
  if (!compare) return;

  const std::vector<Outcome>& ref = reference(positionLoop);
  // The cost is compared where both solved the same problem: both kept the contraction (a
  // released contraction is a relaxed problem, of lower cost) and neither failed.
  auto failedStatus = [](mpc::SolveStatus st) { return st == mpc::SolveStatus::Infeasible || st == mpc::SolveStatus::Fallback; };
  double excess = 0.0, scale = 0.0, firstDifference = 0.0;
  int worse = 0, better = 0, compared = 0;
  for (int i = 0; i < samples; ++i) {
    const Outcome& a = last[static_cast<size_t>(i)];
    const Outcome& b = ref[static_cast<size_t>(i)];
    firstDifference = std::max(firstDifference, (a.first - b.first).norm());
    if (!a.contractionOk || !b.contractionOk || failedStatus(a.status) || failedStatus(b.status)) continue;
    const double delta = a.cost - b.cost, tolerance = 1e-6 * (1.0 + std::abs(b.cost));
    ++compared;
    excess += delta;
    scale += std::abs(b.cost);
    worse += delta > tolerance;
    better += delta < -tolerance;
  }
  c["cost_compared_samples"] = compared;
  c["cost_excess_pct"] = scale > 0.0 ? 100.0 * excess / scale : 0.0;
  c["cost_worse_samples"] = worse;
  c["cost_better_samples"] = better;
  c["first_control_max_diff"] = firstDifference;

  // "Hard" samples: those our configuration does not solve in closed form. On the others every
  // configuration that keeps the shortcuts returns the same closed form, so the solver comparison
  // proper is on these.
  std::vector<bool> hard;
  for (int i = 0; i < samples; ++i) hard.push_back(ref[static_cast<size_t>(i)].status != mpc::SolveStatus::ClosedForm);
  const std::vector<double> hardTimes = select(t.best, hard);
  c["hard_samples"] = static_cast<double>(hardTimes.size());
  if (!hardTimes.empty()) {
    c["hard_median_us"] = percentile(hardTimes, 0.5);
    c["hard_p99_us"] = percentile(hardTimes, 0.99);
  }
  const auto found = gOurBest.find(positionLoop);
  if (found == gOurBest.end()) return;  // ours filtered out: no ratios
  const std::vector<double> oursTimes(found->second.begin(),
                                      found->second.begin() + std::min<std::ptrdiff_t>(samples, static_cast<std::ptrdiff_t>(found->second.size())));
  c["ours_median_us"] = percentile(oursTimes, 0.5);
  c["ratio_median"] = percentile(t.best, 0.5) / percentile(oursTimes, 0.5);
  c["ratio_p99"] = percentile(t.best, 0.99) / percentile(oursTimes, 0.99);
  c["ratio_mean"] = mean(t.best) / mean(oursTimes);
  const std::vector<double> oursHard = select(oursTimes, hard);
  if (!hardTimes.empty() && !oursHard.empty()) {
    c["hard_ratio_median"] = percentile(hardTimes, 0.5) / percentile(oursHard, 0.5);
    c["hard_ratio_p99"] = percentile(hardTimes, 0.99) / percentile(oursHard, 0.99);
  }
}

// ---- registration ---------------------------------------------------------------------------

void registerReplays(bool positionLoop) {
  for (const Config& config : configs(positionLoop)) {
    const Budget budget = replayBudget();
    const std::string name = std::string("replay/") + (positionLoop ? "position/" : "attitude/") + config.key;
    benchmark::RegisterBenchmark(name.c_str(), [config, budget, positionLoop](benchmark::State& state) {
      const Recording& r = paperRecording();
      const int all = static_cast<int>(r.position.size());
      const int samples = budget.samples > 0 ? std::min(budget.samples, all) : all;
      reference(positionLoop);  // computed before the timed loop
      const bool ours = config.key == (positionLoop ? kOurs.key : kOursAttitude.key);
      state.SetLabel(config.label);
      if (positionLoop) {
        PositionReplay replay(r, r.scenario.positionMpc, config.options);
        runReplay(state, replay, samples, true, true, ours);
      } else {
        AttitudeReplay replay(r, config.options);
        runReplay(state, replay, samples, true, false, ours);
      }
    })
        ->Iterations(static_cast<benchmark::IterationCount>(budget.replays) *
                     (budget.samples > 0 ? std::min(budget.samples, scenarioSamples()) : scenarioSamples()))
        ->UseManualTime()
        ->Unit(benchmark::kMicrosecond);
  }
}

// What a closed-loop run reports, as plain data so that it can cross a pipe.
struct ClosedLoopResult {
  double wallSeconds, realTimeFactor;
  double positionMedianMs, positionP99Ms, attitudeMedianMs, attitudeP99Ms;
  double clearanceSphere, clearanceCylinder, maxError, finalError;
  int collision, contractionLost, failures;
};

ClosedLoopResult runClosedLoop(const mpc::Scenario& scenario, const SolverOptions& position, const SolverOptions& attitude) {
  mpc::Simulation simulation(scenario);
  simulation.setSolverOptions(position, attitude);
  simulation.runToEnd();
  const mpc::RunSummary s = mpc::summarizeRun(scenario, simulation.records(), simulation.wallSeconds());
  return {simulation.wallSeconds(), s.realTimeFactor, s.positionSolveMedianMs, s.positionSolveP99Ms,
          s.attitudeSolveMedianMs, s.attitudeSolveP99Ms, s.minClearancePerObstacle.at(0), s.minClearancePerObstacle.at(1),
          s.maxTrackingError, s.finalTrackingError, s.collision ? 1 : 0, s.contractionViolations,
          s.positionFailures + s.attitudeFailures};
}

// A closed loop with another solver flies states nobody has replayed yet, and a crash in the
// core there must not take the rest of the suite with it: each run is a child process, which
// hands its result back through a pipe. Returns an empty string, or what went wrong.
std::string runClosedLoopIsolated(const mpc::Scenario& scenario, const SolverOptions& position,
                                  const SolverOptions& attitude, ClosedLoopResult* result) {
  int fds[2];
  if (pipe(fds) != 0) return "pipe() failed";
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = fork();
  if (pid < 0) return "fork() failed";
  if (pid == 0) {
    close(fds[0]);
    const ClosedLoopResult r = runClosedLoop(scenario, position, attitude);
    const char* bytes = reinterpret_cast<const char*>(&r);
    size_t done = 0;
    while (done < sizeof r) {
      const ssize_t n = write(fds[1], bytes + done, sizeof r - done);
      if (n <= 0) _exit(3);
      done += static_cast<size_t>(n);
    }
    _exit(0);
  }
  close(fds[1]);
  char* bytes = reinterpret_cast<char*>(result);
  size_t done = 0;
  while (done < sizeof *result) {
    const ssize_t n = read(fds[0], bytes + done, sizeof *result - done);
    if (n <= 0) break;
    done += static_cast<size_t>(n);
  }
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (WIFSIGNALED(status))
    return std::string("crashed: signal ") + std::to_string(WTERMSIG(status)) + " (" + strsignal(WTERMSIG(status)) + ")";
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || done != sizeof *result) return "the run did not finish";
  return "";
}

void registerClosedLoops() {
  std::vector<Config> position = configs(true);
  const std::vector<Config> attitude = configs(false);
  // The previous round's product: our position loop with SLSQP alone in the attitude loop.
  position.insert(position.begin() + 1, Config{kPreviousAttitude.key, kPreviousAttitude.label, kOurs.options});
  for (mpc::ContractionState contraction : {mpc::ContractionState::Nominal, mpc::ContractionState::Measured}) {
    for (const Config& p : position) {
      // Both loops use the configuration; the position-only variants keep our attitude solver.
      Config a = kOursAttitude;
      for (const Config& candidate : attitude)
        if (candidate.key == p.key) a = candidate;
      const std::string name = std::string("closed_loop/") + mpc::toString(contraction) + "/" + p.key;
      benchmark::RegisterBenchmark(name.c_str(), [p, a, contraction](benchmark::State& state) {
        mpc::Scenario scenario = benchScenario();
        scenario.positionMpc.contractionState = contraction;
        state.SetLabel(p.label);
        ClosedLoopResult r{};
        std::vector<double> factors;
        for (auto _ : state) {
          const std::string error = runClosedLoopIsolated(scenario, p.options, a.options, &r);
          if (!error.empty()) {
            state.SkipWithError(error.c_str());
            break;
          }
          state.SetIterationTime(r.wallSeconds);
          factors.push_back(r.realTimeFactor);
        }
        if (factors.empty()) return;
        auto& c = state.counters;
        c["real_time_factor"] = percentile(factors, 0.5);
        c["position_median_us"] = 1e3 * r.positionMedianMs;
        c["position_p99_us"] = 1e3 * r.positionP99Ms;
        c["attitude_median_us"] = 1e3 * r.attitudeMedianMs;
        c["attitude_p99_us"] = 1e3 * r.attitudeP99Ms;
        c["collision"] = r.collision;
        c["min_clearance_sphere_m"] = r.clearanceSphere;
        c["min_clearance_cylinder_m"] = r.clearanceCylinder;
        c["max_error_m"] = r.maxError;
        c["final_error_m"] = r.finalError;
        c["contraction_lost"] = r.contractionLost;
        c["failures"] = r.failures;
      })
          ->Iterations(gQuick || (p.key != kOurs.key && p.key != kPreviousAttitude.key) ? 1 : 3)
          ->UseManualTime()
          ->Unit(benchmark::kMillisecond);
    }
  }
}

void registerScaling() {
  static std::map<int, std::vector<mpc::Obstacle>> obstacleSets;
  const int samples = gQuick ? 40 : scenarioSamples();
  for (int Pp : {10, 20, 30, 60}) {
    const int replays = gQuick ? 1 : kReplays;
    const std::string name = "scaling/horizon/" + std::to_string(Pp);
    benchmark::RegisterBenchmark(name.c_str(), [Pp, samples](benchmark::State& state) {
      const Recording& r = paperRecording();
      mpc::PositionMpcParams params = r.scenario.positionMpc;
      params.horizon = Pp * r.scenario.sampleTime;
      PositionReplay replay(r, params, kOurs.options);
      runReplay(state, replay, samples, false, true, false);
      state.counters["horizon_steps"] = Pp;
      state.counters["variables"] = 3 * Pp;
    })
        ->Iterations(replays * samples)
        ->UseManualTime()
        ->Unit(benchmark::kMicrosecond);
  }
  for (int count : {0, 2, 10, 50}) {
    const int replays = gQuick ? 1 : kReplays;
    const std::string name = "scaling/obstacles/" + std::to_string(count);
    benchmark::RegisterBenchmark(name.c_str(), [count, samples](benchmark::State& state) {
      const Recording& r = paperRecording();
      std::vector<mpc::Obstacle>& set = obstacleSets[count];
      if (count == 0) set.clear();
      else if (count <= 2) set.assign(r.scenario.obstacles.begin(), r.scenario.obstacles.begin() + count);
      else set = mpc_bench::scatteredObstacles(r.scenario, count - 2);
      PositionReplay replay(r, r.scenario.positionMpc, kOurs.options, &set);
      runReplay(state, replay, samples, false, true, false);
      state.counters["obstacles"] = count;
      // The recorded path (flown with the paper's two) against the whole set: extras never block it.
      double clearance = 1e9;
      for (const mpc_bench::PositionInput& in : r.position)
        clearance = std::min(clearance, mpc::minSignedDistance(set, in.X.head<3>() + r.reference.at(in.t).position));
      if (!set.empty()) state.counters["recorded_path_clearance_m"] = clearance;
    })
        ->Iterations(replays * samples)
        ->UseManualTime()
        ->Unit(benchmark::kMicrosecond);
  }
}

}  // namespace

int main(int argc, char** argv) {
  // Our own flag first (Google Benchmark rejects flags it does not know).
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    if (std::strcmp(argv[i], "--mpc_quick") == 0)
      gQuick = true;
    else
      args.push_back(argv[i]);
  }
  int count = static_cast<int>(args.size());
  registerReplays(true);
  registerReplays(false);
  registerClosedLoops();
  registerScaling();
  mpc_bench::registerWorldShapes();
  mpc_bench::registerEstimation();
  benchmark::Initialize(&count, args.data());
  if (benchmark::ReportUnrecognizedArguments(count, args.data())) return 1;
  benchmark::AddCustomContext("recorded_through", "mpc::Simulation");
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
