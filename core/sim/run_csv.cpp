#include "core/sim/run_csv.hpp"

#include <QFile>
#include <QString>

#include <algorithm>
#include <charconv>
#include <limits>
#include <string_view>
#include <system_error>
#include <utility>

#include <unistd.h>

#include "core/io/output_file.hpp"
#include "core/plant/so3.hpp"

namespace mpc {
namespace {

// A record as the file sees it: attitude as Euler angles, and the derived contraction_ok column.
struct Row {
  SampleRecord record;
  Vec3 euler = Vec3::Zero();          // roll, pitch, yaw
  Vec3 measuredEuler = Vec3::Zero();  // of the measured attitude
  bool contractionOk = true;
  Vec3 estimatedEuler = Vec3::Zero();  // of the estimated attitude
};

Row rowOf(const SampleRecord& record) {
  return Row{record, eulerFromRotation(record.state.attitude), eulerFromRotation(record.measured.attitude),
             record.contractionOk(), eulerFromRotation(record.estimated.attitude)};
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
  column("contraction_release", r.contractionRelease);
  column("thrust_saturated", r.thrustSaturated);
  column("torque_saturated", r.torqueSaturated);
  column("wind_x", r.wind.x());
  column("wind_y", r.wind.y());
  column("wind_z", r.wind.z());
  column("x_meas", r.measured.position.x());
  column("y_meas", r.measured.position.y());
  column("z_meas", r.measured.position.z());
  column("vx_meas", r.measured.velocity.x());
  column("vy_meas", r.measured.velocity.y());
  column("vz_meas", r.measured.velocity.z());
  column("roll_meas", row.measuredEuler.x());
  column("pitch_meas", row.measuredEuler.y());
  column("yaw_meas", row.measuredEuler.z());
  column("p_meas", r.measured.angularVelocity.x());
  column("q_meas", r.measured.angularVelocity.y());
  column("r_meas", r.measured.angularVelocity.z());
  column("x_est", r.estimated.position.x());
  column("y_est", r.estimated.position.y());
  column("z_est", r.estimated.position.z());
  column("vx_est", r.estimated.velocity.x());
  column("vy_est", r.estimated.velocity.y());
  column("vz_est", r.estimated.velocity.z());
  column("roll_est", row.estimatedEuler.x());
  column("pitch_est", row.estimatedEuler.y());
  column("yaw_est", row.estimatedEuler.z());
  column("dx_est", r.disturbanceEstimate.x());
  column("dy_est", r.disturbanceEstimate.y());
  column("dz_est", r.disturbanceEstimate.z());
  column("margin", r.margin);
}

// When any obstacle moves, each one's centre follows the columns above: obs1_x, obs1_y, obs1_z, ...
std::vector<std::string> obstacleColumnNames(std::size_t obstacles) {
  std::vector<std::string> names;
  for (std::size_t i = 1; i <= obstacles; ++i)
    for (const char* axis : {"_x", "_y", "_z"}) names.push_back("obs" + std::to_string(i) + axis);
  return names;
}

// Files written before the contraction_release column end at "detected": they still load, with
// the reason derived from the contraction flags (Solver or Attitude, as it cannot be told better)
// and the uncertain world's columns at their ideal-world defaults.
constexpr const char* kFirstColumnAdded = "contraction_release";
// Files written before the estimator end at "r_meas": they load with the estimate at zero.
constexpr const char* kFirstEstimatorColumn = "x_est";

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
void appendCell(std::string& out, ContractionRelease value) { out += toString(value); }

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
const char* parseCell(std::string_view text, ContractionRelease& value) {
  return contractionReleaseFromString(std::string(text).c_str(), &value) ? nullptr : "not a contraction release reason";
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

// Empty when `line` is the header, whose trailing obstacle centre columns (if any) are counted
// into *obstacles.
std::string headerProblem(std::string_view line, const std::vector<const char*>& names, std::size_t* obstacles) {
  const std::vector<std::string_view> cells = splitCells(line);
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i >= cells.size()) return linePrefix(1) + ": not a run file: the header ends before column \"" + names[i] + "\"";
    if (cells[i] != names[i]) {
      return linePrefix(1) + ", column " + std::to_string(i + 1) + ": not a run file: expected \"" + names[i] +
             "\" in the header (got \"" + std::string(cells[i]) + "\")";
    }
  }
  const std::size_t extra = cells.size() - names.size();
  const std::vector<std::string> centres = obstacleColumnNames(extra / 3);
  bool centresMatch = extra % 3 == 0;
  for (std::size_t i = 0; centresMatch && i < extra; ++i) centresMatch = cells[names.size() + i] == centres[i];
  if (!centresMatch) {
    return linePrefix(1) + ": not a run file: the header has " + std::to_string(cells.size()) + " columns, expected " +
           std::to_string(names.size()) + " (or obstacle centres obs1_x, obs1_y, obs1_z, ... after them)";
  }
  *obstacles = extra / 3;
  return {};
}

// Empty when `line` holds a valid record, which is then stored in `record`. A legacy file's rows
// end at "detected" (fixedColumns counts only the columns it has).
std::string parseRow(std::string_view line, int lineNumber, std::size_t fixedColumns, std::size_t obstacles,
                     bool legacy, SampleRecord& record) {
  const std::vector<std::string_view> cells = splitCells(line);
  const std::size_t columnCount = fixedColumns + 3 * obstacles;
  if (cells.size() != columnCount) {
    return linePrefix(lineNumber) + ": expected " + std::to_string(columnCount) + " columns, found " +
           std::to_string(cells.size());
  }
  Row row;
  std::string problem;
  std::size_t i = 0;
  forEachColumn(row, [&](const char* name, auto& value) {
    if (problem.empty() && i < fixedColumns) {
      if (const char* wrong = parseCell(cells[i], value)) {
        problem = linePrefix(lineNumber) + ", column \"" + name + "\": " + wrong + " (\"" + std::string(cells[i]) + "\")";
      }
    }
    ++i;
  });
  i = fixedColumns;  // an older file's obstacle centres follow its last column
  for (std::size_t o = 0; o < obstacles && problem.empty(); ++o) {
    Vec3 centre;
    for (int axis = 0; axis < 3 && problem.empty(); ++axis, ++i) {
      if (const char* wrong = parseCell(cells[i], centre[axis])) {
        problem = linePrefix(lineNumber) + ", column " + std::to_string(i + 1) + ": " + wrong + " (\"" +
                  std::string(cells[i]) + "\")";
      }
    }
    row.record.obstacleCenters.push_back(centre);
  }
  if (!problem.empty()) return problem;
  // A derived column that disagrees with its sources means the file was edited inconsistently.
  if (row.contractionOk != row.record.contractionOk()) {
    return linePrefix(lineNumber) + ", column \"contraction_ok\": disagrees with pos_contraction_ok and att_contraction_ok";
  }
  SampleRecord& r = row.record;
  if (legacy) {
    r.contractionRelease = r.contractionOk()             ? ContractionRelease::Held
                           : !r.positionContractionOk ? ContractionRelease::Solver
                                                      : ContractionRelease::Attitude;
  } else if ((r.contractionRelease == ContractionRelease::Held) != r.contractionOk()) {
    return linePrefix(lineNumber) + ", column \"contraction_release\": " +
           (r.contractionOk() ? "a reason for a held contraction" : "empty for a contraction not held");
  }
  record = std::move(row.record);
  record.state.attitude = rotationFromEuler(row.euler.x(), row.euler.y(), row.euler.z());
  record.measured.attitude = rotationFromEuler(row.measuredEuler.x(), row.measuredEuler.y(), row.measuredEuler.z());
  record.estimated.attitude = rotationFromEuler(row.estimatedEuler.x(), row.estimatedEuler.y(), row.estimatedEuler.z());
  return {};
}

}  // namespace

std::string runCsvHeader(std::size_t obstacleColumns) {
  std::string header;
  for (const char* name : columnNames()) {
    if (!header.empty()) header += ',';
    header += name;
  }
  for (const std::string& name : obstacleColumnNames(obstacleColumns)) header += ',' + name;
  return header;
}

namespace {

void appendRow(std::string& out, const SampleRecord& record, std::size_t obstacleColumns) {
  Row row = rowOf(record);
  bool first = true;
  forEachColumn(row, [&](const char*, const auto& value) {
    if (!first) out += ',';
    first = false;
    appendCell(out, value);
  });
  for (std::size_t o = 0; o < obstacleColumns; ++o) {
    // An obstacle added during the run has no centre in the rows before it: nan.
    const Vec3 centre = o < record.obstacleCenters.size() ? record.obstacleCenters[o]
                                                          : Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
    for (int axis = 0; axis < 3; ++axis) {
      out += ',';
      appendCell(out, centre[axis]);
    }
  }
}

}  // namespace

std::vector<std::string_view> splitCsvLine(std::string_view line) { return splitCells(line); }

std::string runCsvRow(const SampleRecord& record, std::size_t obstacleColumns) {
  std::string out;
  appendRow(out, record, obstacleColumns);
  return out;
}

bool writeRunCsv(const std::vector<SampleRecord>& records, const std::string& path, std::string* error,
                 FileSync sync) {
  AtomicFile file(path, sync);
  if (!file.open(error)) return false;
  // Written in chunks: a long run does not need a second copy of itself in memory, and a small
  // chunk reuses its pages (every page touched for the first time is a fault, costly on a VM).
  constexpr std::size_t kChunkBytes = 1 << 16;
  std::size_t obstacleColumns = 0;
  for (const SampleRecord& record : records) obstacleColumns = std::max(obstacleColumns, record.obstacleCenters.size());
  std::string chunk = runCsvHeader(obstacleColumns) + '\n';
  chunk.reserve(kChunkBytes + (1 << 14));  // the chunk and a row of the usual width past it
  for (const SampleRecord& record : records) {
    appendRow(chunk, record, obstacleColumns);
    chunk += '\n';
    if (chunk.size() >= kChunkBytes) {
      file.write(chunk.data(), chunk.size());
      chunk.clear();
    }
  }
  file.write(chunk.data(), chunk.size());
  return file.commit(error);  // also reports a failed write
}

bool readRunCsv(const std::string& path, std::vector<SampleRecord>* records, std::string* error) {
  const auto fail = [&](const std::string& problem) {
    if (error) *error = "cannot read \"" + path + "\": " + problem;
    return false;
  };
  std::string notRegular;
  const int fd = openRegularForReading(path, &notRegular);  // a FIFO or device is refused, never waited on
  if (fd < 0) return fail(notRegular);
  QFile file;
  if (!file.open(fd, QIODevice::ReadOnly, QFileDevice::AutoCloseHandle)) {
    ::close(fd);
    return fail(file.errorString().toStdString());
  }
  std::vector<const char*> names = columnNames();
  bool legacy = false;
  std::vector<SampleRecord> result;
  int lineNumber = 0;
  std::size_t obstacles = 0;
  while (!file.atEnd()) {
    const QByteArray bytes = file.readLine();
    if (file.error() != QFileDevice::NoError) return fail(file.errorString().toStdString());
    ++lineNumber;
    std::string_view line(bytes.constData(), static_cast<std::size_t>(bytes.size()));
    if (!line.empty() && line.back() == '\n') line.remove_suffix(1);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (lineNumber == 1) {
      const auto estimator = std::find_if(names.begin(), names.end(), [](const char* name) {
        return std::string_view(name) == kFirstEstimatorColumn;
      });
      const std::vector<const char*> beforeEstimator(names.begin(), estimator);
      if (!headerProblem(line, names, &obstacles).empty() && headerProblem(line, beforeEstimator, &obstacles).empty()) {
        names = beforeEstimator;
        continue;
      }
      if (const std::string problem = headerProblem(line, names, &obstacles); !problem.empty()) {
        const auto added = std::find_if(names.begin(), names.end(),
                                        [](const char* name) { return std::string_view(name) == kFirstColumnAdded; });
        const std::vector<const char*> older(names.begin(), added);
        std::size_t olderObstacles = 0;
        if (!headerProblem(line, older, &olderObstacles).empty() || olderObstacles != 0) return fail(problem);
        legacy = true;
        names = older;
        obstacles = 0;
      }
      continue;
    }
    SampleRecord record;
    if (const std::string problem = parseRow(line, lineNumber, names.size(), obstacles, legacy, record);
        !problem.empty()) {
      return fail(problem);
    }
    result.push_back(record);
  }
  if (lineNumber == 0) return fail("empty file (expected the header row)");
  if (records) *records = std::move(result);
  return true;
}

}  // namespace mpc
