// mpc-sim --merge: the shards' CSVs joined into the file one machine writes, every row checked.
#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "core/io/output_file.hpp"
#include "core/sim/monte_carlo.hpp"
#include "core/sim/run_csv.hpp"

namespace mpc {

namespace {

// One shard file, read line by line through a descriptor opened only if it is a regular file.
class ShardReader {
 public:
  explicit ShardReader(const std::string& path) : path_(path) {}
  ~ShardReader() {
    if (file_) std::fclose(file_);
    std::free(buffer_);
  }
  ShardReader(const ShardReader&) = delete;
  ShardReader& operator=(const ShardReader&) = delete;

  bool open(std::string* error) {
    std::string why;
    const int fd = openRegularForReading(path_, &why);
    if (fd >= 0) file_ = ::fdopen(fd, "r");
    if (!file_) *error = "cannot read \"" + path_ + "\": " + (why.empty() ? std::strerror(errno) : why);
    return file_ != nullptr;
  }
  // The next line without its line end; false at the end of the file or on a read error.
  bool next(std::string_view* line, bool* ended) {
    const ssize_t got = ::getline(&buffer_, &capacity_, file_);
    if (got < 0) return false;
    ++number_;
    std::size_t size = static_cast<std::size_t>(got);
    *ended = size > 0 && buffer_[size - 1] == '\n';
    while (size > 0 && (buffer_[size - 1] == '\n' || buffer_[size - 1] == '\r')) --size;
    *line = std::string_view(buffer_, size);
    return true;
  }
  bool failed() const { return std::ferror(file_) != 0; }
  std::string where() const { return path_ + ", line " + std::to_string(number_); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  FILE* file_ = nullptr;
  char* buffer_ = nullptr;
  std::size_t capacity_ = 0;
  int number_ = 0;
};

bool isNumber(std::string_view cell) {
  if (cell.empty() || cell.size() > 64) return false;
  const std::string text(cell);
  char* end = nullptr;
  std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size();
}

bool isCount(std::string_view cell, unsigned long long* value) {
  if (cell.empty() || cell.size() > 19 || !std::all_of(cell.begin(), cell.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return false;
  *value = std::strtoull(std::string(cell).c_str(), nullptr, 10);
  return true;
}

// What one file holds, from the first pass.
struct ShardRange {
  std::string path;
  unsigned long long first = 0, last = 0, rows = 0;
  bool ascending = true;   // each run above the one before
  unsigned long long gap = 0;  // the first run missing between first and last, when not contiguous
  bool contiguous = true;
};

struct Study {
  std::string header;
  std::vector<std::string> columns;
  unsigned long long size = 0;
};

// The problem with one data row, "" when it is sound.
std::string rowProblem(std::string_view line, bool ended, const Study& study, unsigned long long* run,
                       unsigned long long* size) {
  if (!ended) return "the last row has no line end (the file was cut short?)";
  const std::vector<std::string_view> cells = splitCsvLine(line);
  if (cells.size() != study.columns.size())
    return std::to_string(cells.size()) + " fields, but the header has " + std::to_string(study.columns.size());
  if (!isCount(cells[0], run)) return "run \"" + std::string(cells[0]) + "\" is not a run index (0, 1, 2 ...)";
  if (!isCount(cells[1], size) || *size == 0) return "runs \"" + std::string(cells[1]) + "\" is not a study size";
  for (std::size_t c = 2; c < cells.size(); ++c)
    if (!isNumber(cells[c])) return study.columns[c] + ": \"" + std::string(cells[c]).substr(0, 40) + "\" is not a number";
  if (study.size != 0 && *size != study.size)
    return "belongs to a study of " + std::to_string(*size) + " runs, not " + std::to_string(study.size);
  if (*run >= *size) return "run " + std::to_string(*run) + " is beyond the study's " + std::to_string(*size);
  return {};
}

// The first pass over one file: its header against the study's, every row checked.
bool scanShard(const std::string& path, Study* study, ShardRange* range, std::string* error) {
  ShardReader reader(path);
  if (!reader.open(error)) return false;
  range->path = path;
  std::string_view line;
  bool ended = false, headed = false;
  while (reader.next(&line, &ended)) {
    if (!headed) {
      headed = true;
      if (line.rfind("run,runs,", 0) != 0) return (*error = reader.where() + ": not a Monte Carlo study file (expected run,runs,...)"), false;
      if (!study->header.empty() && line != study->header)
        return (*error = reader.where() + ": header differs from that of the first file"), false;
      study->header = std::string(line);
      study->columns.clear();
      for (std::string_view c : splitCsvLine(line)) study->columns.emplace_back(c);
      continue;
    }
    if (line.empty() && ended) continue;
    unsigned long long run = 0, size = 0;
    if (const std::string problem = rowProblem(line, ended, *study, &run, &size); !problem.empty())
      return (*error = reader.where() + ": " + problem), false;
    study->size = size;
    if (range->rows == 0) range->first = run;
    else if (run <= range->last) range->ascending = false;
    else if (run != range->last + 1 && range->contiguous) {
      range->contiguous = false;
      range->gap = range->last + 1;
    }
    range->last = std::max(range->last, run);
    ++range->rows;
  }
  if (reader.failed()) return (*error = "cannot read \"" + path + "\": " + std::strerror(errno)), false;
  if (!headed) return (*error = "\"" + path + "\" is empty (expected the header row)"), false;
  return true;
}

// Shards whose runs interleave (never written by mpc-sim, but legal): every row held and sorted.
bool mergeInMemory(const std::vector<ShardRange>& ranges, const Study& study, AtomicFile* out, std::string* error) {
  std::map<unsigned long long, std::string> rows;
  for (const ShardRange& range : ranges) {
    ShardReader reader(range.path);
    if (!reader.open(error)) return false;
    std::string_view line;
    bool ended = false;
    reader.next(&line, &ended);  // the header, checked in the first pass
    while (reader.next(&line, &ended)) {
      if (line.empty()) continue;
      const unsigned long long run = std::strtoull(std::string(line.substr(0, line.find(','))).c_str(), nullptr, 10);
      if (!rows.emplace(run, std::string(line)).second)
        return (*error = reader.where() + ": run " + std::to_string(run) + " appears twice"), false;
    }
  }
  if (rows.size() != study.size) {
    unsigned long long missing = 0;
    while (rows.count(missing)) ++missing;
    *error = "the shards hold " + std::to_string(rows.size()) + " of the study's " + std::to_string(study.size) +
             " runs (run " + std::to_string(missing) + " is missing)";
    return false;
  }
  for (const auto& [run, line] : rows) {
    out->write(line);
    out->write("\n", 1);
  }
  return true;
}

// The usual case, shards of disjoint runs: each file copied through in the order of its runs.
bool mergeStreaming(std::vector<ShardRange> ranges, const Study& study, AtomicFile* out, std::string* error) {
  std::sort(ranges.begin(), ranges.end(), [](const ShardRange& a, const ShardRange& b) { return a.first < b.first; });
  unsigned long long expected = 0, held = 0;
  for (const ShardRange& r : ranges) held += r.rows;
  for (const ShardRange& r : ranges) {
    if (r.rows == 0) continue;
    const unsigned long long missing = r.first != expected ? expected : !r.contiguous ? r.gap : r.last + 1;
    if (r.first != expected || !r.contiguous) {
      *error = "the shards hold " + std::to_string(held) + " of the study's " + std::to_string(study.size) + " runs (run " +
               std::to_string(missing) + " is missing)";
      return false;
    }
    expected = r.last + 1;
    ShardReader reader(r.path);
    if (!reader.open(error)) return false;
    std::string_view line;
    bool ended = false;
    reader.next(&line, &ended);
    while (reader.next(&line, &ended)) {
      if (line.empty()) continue;
      out->write(line);
      out->write("\n", 1);
    }
  }
  if (expected != study.size) {
    *error = "the shards hold " + std::to_string(held) + " of the study's " + std::to_string(study.size) + " runs (run " +
             std::to_string(expected) + " is missing)";
    return false;
  }
  return true;
}

}  // namespace

bool mergeStudyCsv(const std::vector<std::string>& inputs, const std::string& output, std::string* error) {
  std::string problem;
  const auto fail = [&] {
    if (error) *error = problem;
    return false;
  };
  if (inputs.empty()) return (problem = "--merge needs at least one file"), fail();
  Study study;
  std::vector<ShardRange> ranges(inputs.size());
  for (std::size_t i = 0; i < inputs.size(); ++i)
    if (!scanShard(inputs[i], &study, &ranges[i], &problem)) return fail();
  if (study.size == 0) return (problem = "the files hold no run"), fail();
  // Disjoint ranges of ascending runs can be copied through; anything else is sorted in memory.
  std::vector<ShardRange> byFirst = ranges;
  std::sort(byFirst.begin(), byFirst.end(), [](const ShardRange& a, const ShardRange& b) { return a.first < b.first; });
  bool streamable = true;
  for (std::size_t i = 0; i < byFirst.size(); ++i) {
    streamable = streamable && byFirst[i].ascending;
    if (i > 0 && byFirst[i - 1].rows > 0 && byFirst[i].rows > 0 && byFirst[i].first <= byFirst[i - 1].last) streamable = false;
  }
  AtomicFile out(output, FileSync::Durable);
  if (!out.open(&problem)) return fail();
  out.write(study.header);
  out.write("\n", 1);
  if (!(streamable ? mergeStreaming(ranges, study, &out, &problem) : mergeInMemory(ranges, study, &out, &problem)))
    return fail();
  return out.commit(&problem) || fail();
}

}  // namespace mpc
