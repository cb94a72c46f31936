#include "mpc_sim_study.hpp"

#include <chrono>
#include <cstdio>

int runMonteCarloStudy(const std::vector<mpc::StudyPoint>& points, std::size_t obstacles, const StudyOptions& o) {
  const std::uint64_t base = o.haveSeed ? o.seed : points.front().scenario.environment.seedValue();
  const std::vector<mpc::StudyRun> all = mpc::monteCarloRuns(points, o.realisations, base);
  const mpc::Slice slice = mpc::shardSlice(all.size(), o.shard, o.shards);
  std::vector<mpc::RunRequest> requests;
  for (std::size_t i = slice.begin; i < slice.end; ++i) requests.push_back(all[i].request);

  const auto start = std::chrono::steady_clock::now();
  const std::vector<mpc::FinishedRun> runs = mpc::runBatch(requests, 0, nullptr, /*keepRecords=*/false);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  if (!o.quiet) {
    if (o.shards > 1)
      std::printf("shard %d of %d: runs %zu..%zu of %zu\n", o.shard, o.shards, slice.begin, slice.end - 1, all.size());
    for (std::size_t p = 0; p < points.size(); ++p) {
      std::vector<mpc::RunSummary> summaries;
      for (std::size_t i = slice.begin; i < slice.end; ++i)
        if (all[i].point == p) summaries.push_back(runs[i - slice.begin].summary);
      if (summaries.empty()) continue;
      if (!points[p].values.empty()) {
        std::string heading;
        for (std::size_t c = 0; c < points[p].values.size(); ++c)
          heading += (c ? ", " : "") + o.sweepColumns[c] + " = " + points[p].values[c];
        std::printf("%s== %s\n", p ? "\n" : "", heading.c_str());
      }
      std::fputs(mpc::formatMonteCarlo(mpc::monteCarloStats(summaries)).c_str(), stdout);
    }
    std::printf("wall time: %.1f s for %zu runs\n", seconds, requests.size());
  }
  if (o.outPath.empty()) return 0;
  std::vector<mpc::StudyRow> rows;
  for (std::size_t i = slice.begin; i < slice.end; ++i)
    rows.push_back({all[i].index, points[all[i].point].values, all[i].seed, runs[i - slice.begin].summary});
  std::string error;
  if (!mpc::writeStudyCsv(o.sweepColumns, all.size(), obstacles, rows, o.outPath, &error)) {
    std::fprintf(stderr, "mpc-sim: %s\n", error.c_str());
    return 1;
  }
  return 0;
}
