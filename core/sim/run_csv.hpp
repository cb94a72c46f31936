#pragma once
// Run files: CSV, one header row, one row per control sample; the paper's frame (e3 down).
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "core/io/output_file.hpp"
#include "core/sim/sample_record.hpp"

namespace mpc {

// The header row, comma separated, without newline. The true state is in x..r, the measured one
// in x_meas..r_meas; with `obstacleColumns` > 0 (a run in which an obstacle moves) each
// obstacle's centre follows as obs1_x, obs1_y, obs1_z, ...
std::string runCsvHeader(std::size_t obstacleColumns = 0);
std::string runCsvRow(const SampleRecord& record, std::size_t obstacleColumns = 0);

// Atomic write (temporary file + rename, output_file.hpp); `sync` says whether the file is forced
// to the disk first.
bool writeRunCsv(const std::vector<SampleRecord>& records, const std::string& path, std::string* error,
                 FileSync sync = FileSync::Durable);
// The cells of one CSV line split at its commas (no quoting: the project's CSVs hold numbers).
std::vector<std::string_view> splitCsvLine(std::string_view line);
// Reads a file written by writeRunCsv. On failure returns false and names the line and column.
bool readRunCsv(const std::string& path, std::vector<SampleRecord>* records, std::string* error);

}  // namespace mpc
