#include "run_csv.hpp"

#include <QFile>
#include <QSaveFile>
#include <QString>

#include <charconv>
#include <string_view>
#include <system_error>
#include <utility>

#include "output_file.hpp"
#include "so3.hpp"

namespace mpc {
namespace {

// A record as the file sees it: attitude as Euler angles, and the derived contraction_ok column.
struct Row {
  SampleRecord record;
  Vec3 euler = Vec3::Zero();  // roll, pitch, yaw
  bool contractionOk = true;
};

Row rowOf(const SampleRecord& record) {
  return Row{record, eulerFromRotation(record.state.attitude), record.contractionOk()};
}

// The one list of columns, in file order; the header, the writer and the reader all walk it.
template <class Column>
void forEachColumn(Row& row, Column&& column) {
  SampleRecord& r = row.record;
  column("t", r.t);
  column("x", r.state.position.x());
  column("y", r.state.position.y());
  column("z", r.state.position.z());
  column("vx", r.state.velocity.x());
  column("vy", r.state.velocity.y());
  column("vz", r.state.velocity.z());
  column("roll", row.euler.x());
  column("pitch", row.euler.y());
  column("yaw", row.euler.z());
  column("p", r.state.angularVelocity.x());
  column("q", r.state.angularVelocity.y());
  column("r", r.state.angularVelocity.z());
  column("xd", r.referencePosition.x());
  column("yd", r.referencePosition.y());
  column("zd", r.referencePosition.z());
  column("thrust", r.thrust);
  column("tau1", r.torque.x());
  column("tau2", r.torque.y());
  column("tau3", r.torque.z());
  column("ux", r.u.x());
  column("uy", r.u.y());
  column("uz", r.u.z());
  column("L1", r.L1);
  column("L1_bound", r.L1Bound);
  column("L2", r.L2);
  column("L2_bound", r.L2Bound);
  column("contraction_ok", row.contractionOk);
  column("pos_contraction_ok", r.positionContractionOk);
  column("att_contraction_ok", r.attitudeContractionOk);
  column("pos_status", r.positionStatus);
  column("att_status", r.attitudeStatus);
  column("pos_evals", r.positionEvaluations);
  column("att_evals", r.attitudeEvaluations);
  column("pos_solve_ms", r.positionSolveMs);
  column("att_solve_ms", r.attitudeSolveMs);
  column("min_clearance", r.minClearance);
  column("detected", r.detected);
}

std::vector<const char*> columnNames() {
  std::vector<const char*> names;
  Row row;
  forEachColumn(row, [&names](const char* name, const auto&) { names.push_back(name); });
  return names;
}

// std::to_chars and std::from_chars: exact round trip (shortest form), "inf" and "nan" both ways,
// and unlike printf/strtod they ignore the C locale, which a Qt application sets from the system.
void appendCell(std::string& out, double value) {
  char buffer[32];
  out.append(buffer, std::to_chars(buffer, buffer + sizeof buffer, value).ptr);
}
void appendCell(std::string& out, int value) {
  char buffer[16];
  out.append(buffer, std::to_chars(buffer, buffer + sizeof buffer, value).ptr);
}
void appendCell(std::string& out, bool value) { out += value ? '1' : '0'; }
void appendCell(std::string& out, SolveStatus value) { out += toString(value); }

template <class Number>
bool parseNumber(std::string_view text, Number& value) {
  const char* end = text.data() + text.size();
  const std::from_chars_result result = std::from_chars(text.data(), end, value);
  return result.ec == std::errc() && result.ptr == end;
}

// Each returns what is wrong with `text`, or nullptr when it parsed.
const char* parseCell(std::string_view text, double& value) {
  return parseNumber(text, value) ? nullptr : "not a number";
}
const char* parseCell(std::string_view text, int& value) {
  return parseNumber(text, value) ? nullptr : "not an integer";
}
const char* parseCell(std::string_view text, bool& value) {
  if (text != "0" && text != "1") return "not 0 or 1";
  value = text == "1";
  return nullptr;
}
const char* parseCell(std::string_view text, SolveStatus& value) {
  return solveStatusFromString(std::string(text).c_str(), &value) ? nullptr : "not a solver status";
}

std::vector<std::string_view> splitCells(std::string_view line) {
  std::vector<std::string_view> cells;
  for (std::size_t start = 0;;) {
    const std::size_t comma = line.find(',', start);
    cells.push_back(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    if (comma == std::string_view::npos) return cells;
    start = comma + 1;
  }
}

std::string linePrefix(int line) { return "line " + std::to_string(line); }

// Empty when `line` is the header.
std::string headerProblem(std::string_view line, const std::vector<const char*>& names) {
  const std::vector<std::string_view> cells = splitCells(line);
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i >= cells.size()) return linePrefix(1) + ": not a run file: the header ends before column \"" + names[i] + "\"";
    if (cells[i] != names[i]) {
      return linePrefix(1) + ", column " + std::to_string(i + 1) + ": not a run file: expected \"" + names[i] +
             "\" in the header (got \"" + std::string(cells[i]) + "\")";
    }
  }
  if (cells.size() > names.size()) {
    return linePrefix(1) + ": not a run file: the header has " + std::to_string(cells.size()) + " columns, expected " +
           std::to_string(names.size());
  }
  return {};
}

// Empty when `line` holds a valid record, which is then stored in `record`.
std::string parseRow(std::string_view line, int lineNumber, std::size_t columnCount, SampleRecord& record) {
  const std::vector<std::string_view> cells = splitCells(line);
  if (cells.size() != columnCount) {
    return linePrefix(lineNumber) + ": expected " + std::to_string(columnCount) + " columns, found " +
           std::to_string(cells.size());
  }
  Row row;
  std::string problem;
  std::size_t i = 0;
  forEachColumn(row, [&](const char* name, auto& value) {
    if (problem.empty()) {
      if (const char* wrong = parseCell(cells[i], value)) {
        problem = linePrefix(lineNumber) + ", column \"" + name + "\": " + wrong + " (\"" + std::string(cells[i]) + "\")";
      }
    }
    ++i;
  });
  if (!problem.empty()) return problem;
  // A derived column that disagrees with its sources means the file was edited inconsistently.
  if (row.contractionOk != row.record.contractionOk()) {
    return linePrefix(lineNumber) + ", column \"contraction_ok\": disagrees with pos_contraction_ok and att_contraction_ok";
  }
  record = std::move(row.record);
  record.state.attitude = rotationFromEuler(row.euler.x(), row.euler.y(), row.euler.z());
  return {};
}

}  // namespace

std::string runCsvHeader() {
  std::string header;
  for (const char* name : columnNames()) {
    if (!header.empty()) header += ',';
    header += name;
  }
  return header;
}

std::string runCsvRow(const SampleRecord& record) {
  Row row = rowOf(record);
  std::string out;
  bool first = true;
  forEachColumn(row, [&](const char*, const auto& value) {
    if (!first) out += ',';
    first = false;
    appendCell(out, value);
  });
  return out;
}

bool writeRunCsv(const std::vector<SampleRecord>& records, const std::string& path, std::string* error) {
  QSaveFile file(QString::fromStdString(path));
  // Where no temporary file can be made but the file itself is writable, write it in place.
  file.setDirectWriteFallback(true);
  const auto fail = [&]() {
    if (error) *error = writeFailure(path, file.errorString().toStdString());
    return false;
  };
  if (!file.open(QIODevice::WriteOnly)) return fail();
  // Written in chunks: a long run does not need a second copy of itself in memory.
  constexpr std::size_t kChunkBytes = 1 << 20;
  std::string chunk = runCsvHeader() + '\n';
  const auto flush = [&]() {
    file.write(chunk.data(), static_cast<qint64>(chunk.size()));
    chunk.clear();
  };
  for (const SampleRecord& record : records) {
    chunk += runCsvRow(record);
    chunk += '\n';
    if (chunk.size() >= kChunkBytes) flush();
  }
  flush();
  if (!file.commit()) return fail();  // also reports a failed write
  return true;
}

bool readRunCsv(const std::string& path, std::vector<SampleRecord>* records, std::string* error) {
  QFile file(QString::fromStdString(path));
  const auto fail = [&](const std::string& problem) {
    if (error) *error = "cannot read \"" + path + "\": " + problem;
    return false;
  };
  if (!file.open(QIODevice::ReadOnly)) return fail(file.errorString().toStdString());
  const std::vector<const char*> names = columnNames();
  std::vector<SampleRecord> result;
  int lineNumber = 0;
  while (!file.atEnd()) {
    const QByteArray bytes = file.readLine();
    if (file.error() != QFileDevice::NoError) return fail(file.errorString().toStdString());
    ++lineNumber;
    std::string_view line(bytes.constData(), static_cast<std::size_t>(bytes.size()));
    if (!line.empty() && line.back() == '\n') line.remove_suffix(1);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (lineNumber == 1) {
      if (const std::string problem = headerProblem(line, names); !problem.empty()) return fail(problem);
      continue;
    }
    SampleRecord record;
    if (const std::string problem = parseRow(line, lineNumber, names.size(), record); !problem.empty()) {
      return fail(problem);
    }
    result.push_back(record);
  }
  if (lineNumber == 0) return fail("empty file (expected the header row)");
  if (records) *records = std::move(result);
  return true;
}

}  // namespace mpc
