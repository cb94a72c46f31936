#pragma once
// Run files: CSV, one header row, one row per control sample; the paper's frame (e3 down).
#include <string>
#include <vector>

#include "sample_record.hpp"

namespace mpc {

// The header row, comma separated, without newline.
std::string runCsvHeader();
std::string runCsvRow(const SampleRecord& record);

// Atomic write (temporary file + rename).
bool writeRunCsv(const std::vector<SampleRecord>& records, const std::string& path, std::string* error);
// Reads a file written by writeRunCsv. On failure returns false and names the line and column.
bool readRunCsv(const std::string& path, std::vector<SampleRecord>* records, std::string* error);

}  // namespace mpc
