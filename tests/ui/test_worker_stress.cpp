// Stress of the SimulationWorker's command and snapshot paths: one thread fires thousands of
// parameter, obstacle, run-control and structure commands at the running worker while another
// reads snapshots and records, for a bounded time and loop count. Afterwards the worker must be
// consistent: the last applied settings are what its Simulation uses, the run's records are ordered
// in time, one sample time apart and finite, and the snapshot agrees with them. Run under the
// `tsan` and `asan-gui` presets (scripts/run-sanitizers.sh) it also checks races and leaks.
// No window, no GL and no QtTest (its watchdog thread lives in uninstrumented Qt and gives TSan
// false reports): a plain main() that drives the worker directly and returns non-zero on failure.
#include <atomic>
#include <chrono>
#include <cmath>
#include <random>
#include <string>
#include <thread>

#include <cstdio>
#include <limits>

#include "core/io/scenario.hpp"
#include "ui/sim/simulation_worker.hpp"

using namespace mpcui;
using Clock = std::chrono::steady_clock;

namespace {

bool finite(const mpc::SampleRecord& r) {
  return std::isfinite(r.t) && r.state.position.allFinite() && r.state.velocity.allFinite() &&
         r.state.attitude.allFinite() && r.state.angularVelocity.allFinite() && std::isfinite(r.thrust) &&
         r.torque.allFinite() && r.u.allFinite();
}

// "" when the records are one run: t strictly increasing by `ts`, everything finite.
std::string checkRecords(const std::vector<mpc::SampleRecord>& records, double ts) {
  for (size_t i = 0; i < records.size(); ++i) {
    if (!finite(records[i])) return "record " + std::to_string(i) + " not finite";
    if (i > 0 && ts > 0.0 && std::abs(records[i].t - records[i - 1].t - ts) > 1e-6)
      return "records " + std::to_string(i - 1) + ", " + std::to_string(i) + ": t " +
             std::to_string(records[i - 1].t) + " then " + std::to_string(records[i].t);
  }
  return {};
}

mpc::Obstacle sphereAt(double x, double y, double r) { return mpc::Obstacle::sphere(mpc::Vec3(x, y, 2.0), r); }

int failures = 0;
#define CHECK_MSG(cond, msg)                                                                     \
  do {                                                                                           \
    if (!(cond)) {                                                                               \
      std::fprintf(stderr, "%s:%d: FAIL: %s %s\n", __FILE__, __LINE__, #cond, std::string(msg).c_str()); \
      ++failures;                                                                                \
      return;                                                                                    \
    }                                                                                            \
  } while (false)
#define CHECK(cond) CHECK_MSG(cond, "")

}  // namespace

void thousandsOfCommandsFromAnotherThread() {
  const mpc::Scenario base = mpc::paperScenario();
  SimulationWorker worker(base);
  worker.setSpeed(SimSpeed::AsFastAsPossible);
  worker.start();

  // Paced so that the storm lasts about the bounded time while the worker steps in between.
  constexpr int kMaxCommands = 20000;
  const auto deadline = Clock::now() + std::chrono::seconds(2);
  std::atomic<bool> commanderDone{false};
  std::atomic<int> commandsSent{0};
  std::string readerProblem;  // written by the reader thread only, read after join
  std::atomic<long> snapshotsRead{0};
  std::atomic<int> maxRecordsSeen{0};

  std::thread commander([&] {
    std::mt19937 rng(12345);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    // The document's side: the scenario edited so far, sent whole with what changed.
    mpc::Scenario current = base;
    const auto edit = [&](mpcui::ChangeSet::Kind kind) { worker.applyScenario(current, mpcui::ChangeSet{kind, false}); };
    for (int i = 0; i < kMaxCommands && Clock::now() < deadline; ++i) {
      switch (rng() % 14) {
        case 0: case 1: case 2: {
          mpc::PositionMpcParams p = base.positionMpc;
          p.horizon = current.positionMpc.horizon;
          p.k1 = 2.0 + 2.0 * unit(rng);
          p.safetyMargin = 0.06 * unit(rng);
          current.positionMpc = p;
          edit(mpcui::ChangeSet::PositionParams);
          break;
        }
        case 3: case 4: {
          mpc::AttitudeMpcParams a = base.attitudeMpc;
          a.horizon = current.attitudeMpc.horizon;
          a.lambda = 0.5 + 2.0 * unit(rng);
          current.attitudeMpc = a;
          edit(mpcui::ChangeSet::AttitudeParams);
          break;
        }
        case 5: case 6: {
          std::vector<mpc::Obstacle> obstacles;
          const int n = static_cast<int>(rng() % 4);
          for (int k = 0; k < n; ++k) obstacles.push_back(sphereAt(1.0 + 6.0 * unit(rng), 1.0 + 6.0 * unit(rng), 0.2 + 0.5 * unit(rng)));
          current.obstacles = obstacles;
          edit(mpcui::ChangeSet::Obstacles);
          break;
        }
        case 7:
          current.avoidance = static_cast<mpc::AvoidanceMode>(rng() % 3);
          edit(mpcui::ChangeSet::Avoidance);
          break;
        case 8:
          current.detectionRange = unit(rng) < 0.5 ? std::numeric_limits<double>::infinity() : 0.5 + 3.0 * unit(rng);
          edit(mpcui::ChangeSet::DetectionRange);
          break;
        case 9: worker.start(); break;
        case 10: worker.pause(); break;
        case 11: (rng() % 2) ? worker.toggleRun() : worker.stepOnce(); break;
        case 12: worker.reset(); break;
        case 13:
          if (rng() % 50 == 0) {
            current.sampleTime = unit(rng) < 0.5 ? 0.1 : 0.05;
            current.positionMpc.horizon = 3.0;
            current.attitudeMpc.horizon = 1.0;
            edit(mpcui::ChangeSet::Structure);
          } else if (rng() % 50 == 1) {
            current = base;
            worker.applyScenario(current, mpcui::ChangeSet{0, true});
          }
          else
            worker.setSpeed(static_cast<SimSpeed>(rng() % 4));
          break;
      }
      commandsSent.fetch_add(1, std::memory_order_relaxed);
      if (i % 8 == 0) std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
    commanderDone = true;
  });

  std::thread reader([&] {
    std::uint64_t version = 0;
    SimSnapshot s;
    for (int i = 0; i < 2000000 && !commanderDone && readerProblem.empty(); ++i) {
      if (worker.snapshotIfNewer(&version, &s)) {
        snapshotsRead.fetch_add(1, std::memory_order_relaxed);
        if (s.recordCount > maxRecordsSeen) maxRecordsSeen = s.recordCount;
        if (!std::isfinite(s.time) || s.time < 0.0) readerProblem = "snapshot time " + std::to_string(s.time);
        else if (!s.error.empty()) readerProblem = "worker error: " + s.error;
        else if (s.haveRecord && !finite(s.last)) readerProblem = "last record not finite";
        // Records of the run the snapshot belongs to (empty if it was reset meanwhile).
        const std::vector<mpc::SampleRecord> tail = worker.recordsSince(s.runId, 0);
        const std::string bad = checkRecords(tail, 0.0);
        if (!bad.empty()) readerProblem = bad;
        for (size_t k = 1; k < tail.size() && readerProblem.empty(); ++k)
          if (!(tail[k].t > tail[k - 1].t)) readerProblem = "records not ordered in time";
      } else {
        std::this_thread::sleep_for(std::chrono::microseconds(100));
      }
    }
  });

  commander.join();
  reader.join();
  CHECK_MSG(readerProblem.empty(), readerProblem.c_str());
  std::printf("%d commands sent, %ld snapshots read, up to %d records in a run\n", commandsSent.load(),
        snapshotsRead.load(), maxRecordsSeen.load());
  CHECK(commandsSent.load() >= 1000);
  CHECK(snapshotsRead.load() > 0);

  // The last settings, posted after the storm, are what the Simulation uses.
  mpc::PositionMpcParams p = base.positionMpc;
  p.k1 = 2.75;
  p.safetyMargin = 0.02;
  mpc::AttitudeMpcParams a = base.attitudeMpc;
  a.lambda = 1.25;
  const std::vector<mpc::Obstacle> obstacles{sphereAt(3.0, 3.5, 0.4), sphereAt(5.5, 5.0, 0.3)};
  mpc::Scenario last = worker.snapshot().scenario;  // sample time and horizons as the storm left them
  last.positionMpc = p;
  last.positionMpc.horizon = worker.snapshot().scenario.positionMpc.horizon;
  last.attitudeMpc = a;
  last.attitudeMpc.horizon = worker.snapshot().scenario.attitudeMpc.horizon;
  last.obstacles = obstacles;
  last.avoidance = mpc::AvoidanceMode::Penalty;
  last.detectionRange = std::numeric_limits<double>::infinity();
  worker.applyScenario(last, mpcui::ChangeSet{mpcui::ChangeSet::PositionParams | mpcui::ChangeSet::AttitudeParams |
                                                  mpcui::ChangeSet::Obstacles | mpcui::ChangeSet::Avoidance |
                                                  mpcui::ChangeSet::DetectionRange,
                                              false});
  worker.setSpeed(SimSpeed::AsFastAsPossible);
  worker.start();
  CHECK(worker.waitUntilIdle(60000));
  for (int i = 0; i < 3; ++i) worker.stepOnce();  // a few records made with the final settings
  CHECK(worker.waitUntilIdle(60000));
  for (int i = 0; i < 6000 && worker.snapshot().recordCount < 3 && !worker.snapshot().finished; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  CHECK(worker.snapshot().recordCount >= 3 || worker.snapshot().finished);
  worker.pause();
  CHECK(worker.waitUntilIdle(60000));

  const SimSnapshot s = worker.snapshot();
  CHECK_MSG(s.error.empty(), s.error.c_str());
  CHECK(!s.running);
  CHECK((s.scenario.positionMpc.k1) == (2.75));
  CHECK((s.scenario.positionMpc.safetyMargin) == (0.02));
  CHECK((s.scenario.attitudeMpc.lambda) == (1.25));
  CHECK((s.scenario.avoidance) == (mpc::AvoidanceMode::Penalty));
  CHECK(std::isinf(s.scenario.detectionRange));
  CHECK((s.scenario.obstacles.size()) == (obstacles.size()));
  for (size_t i = 0; i < obstacles.size(); ++i) {
    CHECK(s.scenario.obstacles[i].center == obstacles[i].center);
    CHECK((s.scenario.obstacles[i].radius) == (obstacles[i].radius));
  }
  CHECK((s.detected.size()) == (obstacles.size()));

  // The run's records: one sample time apart from the first, finite, and what the snapshot says.
  const std::vector<mpc::SampleRecord> records = worker.allRecords();
  CHECK((static_cast<int>(records.size())) == (s.recordCount));
  CHECK(!records.empty());
  const std::string bad = checkRecords(records, s.scenario.sampleTime);
  CHECK_MSG(bad.empty(), bad.c_str());
  CHECK(std::abs(records.front().t) < 1e-9);  // a run starts at t = 0
  CHECK(s.haveRecord);
  CHECK((s.last.t) == (records.back().t));
  CHECK(std::abs(s.time - (records.back().t + s.scenario.sampleTime)) < 1e-6);
  double minClearance = std::numeric_limits<double>::infinity();
  for (const mpc::SampleRecord& r : records) minClearance = std::min(minClearance, r.minClearance);
  CHECK((s.minClearance) == (minClearance));
  CHECK((s.collision) == (minClearance < 0.0));
}

void destroyWhileRunning() {
  // Workers created, driven and destroyed mid-run, with commands still pending: no hang, no leak.
  const mpc::Scenario base = mpc::paperScenario();
  const auto deadline = Clock::now() + std::chrono::seconds(2);
  int made = 0;
  for (; made < 50 && Clock::now() < deadline; ++made) {
    SimulationWorker worker(base);
    worker.setSpeed(SimSpeed::AsFastAsPossible);
    worker.start();
    mpc::Scenario current = base;
    for (int i = 0; i < 100; ++i) {
      current.positionMpc.k1 = 3.0 + 0.001 * i;
      worker.applyScenario(current, mpcui::ChangeSet{mpcui::ChangeSet::PositionParams, false});
      if (i % 10 == 0) {
        current.obstacles = {sphereAt(2.0, 2.0 + 0.01 * i, 0.5)};
        worker.applyScenario(current, mpcui::ChangeSet{mpcui::ChangeSet::Obstacles, false});
      }
    }
    if (made % 3 == 0) worker.reset();
    std::this_thread::sleep_for(std::chrono::milliseconds(made % 5));
  }
  CHECK(made >= 1);
}

int main() {
  thousandsOfCommandsFromAnotherThread();
  destroyWhileRunning();
  std::printf("%s\n", failures == 0 ? "PASS" : "FAIL");
  return failures == 0 ? 0 : 1;
}
