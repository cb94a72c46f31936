#include "core/sim/run_csv.hpp"

#include <gtest/gtest.h>

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QTemporaryDir>

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "core/plant/so3.hpp"

namespace mpc {
namespace {

const char* const kHeader =
    "t,x,y,z,vx,vy,vz,roll,pitch,yaw,p,q,r,xd,yd,zd,thrust,tau1,tau2,tau3,ux,uy,uz,L1,L1_bound,L2,L2_bound,"
    "contraction_ok,pos_contraction_ok,att_contraction_ok,pos_status,att_status,pos_evals,att_evals,"
    "pos_solve_ms,att_solve_ms,min_clearance,detected,contraction_release,thrust_saturated,torque_saturated,wind_x,wind_y,wind_z,"
    "x_meas,y_meas,z_meas,vx_meas,vy_meas,vz_meas,roll_meas,pitch_meas,yaw_meas,p_meas,q_meas,r_meas,"
    "x_est,y_est,z_est,vx_est,vy_est,vz_est,roll_est,pitch_est,yaw_est,dx_est,dy_est,dz_est,margin";

const SolveStatus kStatuses[] = {SolveStatus::ClosedForm, SolveStatus::Converged, SolveStatus::IterationCap,
                                 SolveStatus::Infeasible, SolveStatus::Fallback};

// Every field differs from its neighbours and from the defaults, and few are short decimals.
std::vector<SampleRecord> distinctiveRecords() {
  const double eulers[][3] = {{0.1, -0.2, 3.0}, {-1.0 / 3.0, 1.5, -3.1}, {0, 0, 0}, {2.5, -1.2, 0.7}, {-0.01, 0.02, 1e-9}};
  std::vector<SampleRecord> records;
  for (int k = 0; k < 5; ++k) {
    const double s = k + 1.0 / 7.0;
    SampleRecord r;
    r.t = 0.1 * k;
    r.state.position = Vec3(s, -2e-17 * s, 1e10 + s);
    r.state.velocity = Vec3(-s / 3, s * M_PI, -0.5);
    r.state.attitude = rotationFromEuler(eulers[k][0], eulers[k][1], eulers[k][2]);
    r.state.angularVelocity = Vec3(0.01 * s, -0.02 * s, 0.03 * s);
    r.referencePosition = Vec3(s / 11, s / 13, 2);
    r.thrust = 78.48 + s;
    r.torque = Vec3(-1.5 + s, 1e-300, -s);
    r.u = Vec3(6 - s, -6 + s, std::nextafter(0.0, 1.0));
    r.L1 = 12.5 / s;
    r.L1Bound = 0.5 * r.L1;
    r.L2 = std::sqrt(s);
    r.L2Bound = 0.1 * r.L2;
    r.positionContractionOk = k % 2 == 0;
    r.attitudeContractionOk = k % 3 != 1;
    r.positionStatus = kStatuses[k];
    r.attitudeStatus = kStatuses[(k + 2) % 5];
    r.positionEvaluations = 1000 * k + 7;
    r.attitudeEvaluations = 123456789 - k;
    r.positionSolveMs = 16.6 * s;
    r.attitudeSolveMs = 2.5 / s;
    r.minClearance = k == 0 ? std::numeric_limits<double>::infinity() : k == 1 ? -0.07 : 0.25 * s;
    r.detected = k;
    // A reason exactly where a loop did not hold its contraction, as the simulation records it.
    r.contractionRelease = !r.positionContractionOk ? (k == 1 ? ContractionRelease::NoControl : ContractionRelease::Obstacle)
                           : !r.attitudeContractionOk ? ContractionRelease::Attitude
                                                      : ContractionRelease::Held;
    r.thrustSaturated = k % 2 == 1;
    r.torqueSaturated = k % 3 == 2;
    r.wind = Vec3(2 + s, -s / 9, 0.125 * s);
    r.measured.position = r.state.position + Vec3(1e-3 * s, -2e-3, 1.0 / 3.0);
    r.measured.velocity = r.state.velocity - Vec3(s / 17, 0, 1e-5);
    r.measured.attitude = rotationFromEuler(eulers[k][0] + 0.01, eulers[k][1] - 0.02, 0.3);
    r.measured.angularVelocity = Vec3(-0.5 * s, 0.25, s / 19);
    r.estimated.position = r.state.position - Vec3(2e-3 * s, 1.0 / 7.0, -3e-4);
    r.estimated.velocity = r.state.velocity + Vec3(s / 23, 1e-6, -0.1);
    r.estimated.attitude = rotationFromEuler(eulers[k][0] - 0.003, eulers[k][1] + 0.004, 0.29);
    r.disturbanceEstimate = Vec3(0.1 * s, -1.0 / 11.0, 0.875);
    r.margin = 0.01 * s + 1.0 / 3.0;
    records.push_back(r);
  }
  return records;
}

void expectSameRecord(const SampleRecord& a, const SampleRecord& b) {
  EXPECT_EQ(a.t, b.t);
  EXPECT_EQ(a.state.position, b.state.position);
  EXPECT_EQ(a.state.velocity, b.state.velocity);
  EXPECT_LE((a.state.attitude - b.state.attitude).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(a.state.angularVelocity, b.state.angularVelocity);
  EXPECT_EQ(a.referencePosition, b.referencePosition);
  EXPECT_EQ(a.thrust, b.thrust);
  EXPECT_EQ(a.torque, b.torque);
  EXPECT_EQ(a.u, b.u);
  EXPECT_EQ(a.L1, b.L1);
  EXPECT_EQ(a.L1Bound, b.L1Bound);
  EXPECT_EQ(a.L2, b.L2);
  EXPECT_EQ(a.L2Bound, b.L2Bound);
  EXPECT_EQ(a.positionContractionOk, b.positionContractionOk);
  EXPECT_EQ(a.attitudeContractionOk, b.attitudeContractionOk);
  EXPECT_EQ(a.positionStatus, b.positionStatus);
  EXPECT_EQ(a.attitudeStatus, b.attitudeStatus);
  EXPECT_EQ(a.positionEvaluations, b.positionEvaluations);
  EXPECT_EQ(a.attitudeEvaluations, b.attitudeEvaluations);
  EXPECT_EQ(a.positionSolveMs, b.positionSolveMs);
  EXPECT_EQ(a.attitudeSolveMs, b.attitudeSolveMs);
  EXPECT_EQ(a.minClearance, b.minClearance);
  EXPECT_EQ(a.detected, b.detected);
  EXPECT_EQ(a.contractionRelease, b.contractionRelease);
  EXPECT_EQ(a.thrustSaturated, b.thrustSaturated);
  EXPECT_EQ(a.torqueSaturated, b.torqueSaturated);
  EXPECT_EQ(a.wind, b.wind);
  EXPECT_EQ(a.measured.position, b.measured.position);
  EXPECT_EQ(a.measured.velocity, b.measured.velocity);
  EXPECT_LE((a.measured.attitude - b.measured.attitude).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(a.measured.angularVelocity, b.measured.angularVelocity);
  EXPECT_EQ(a.estimated.position, b.estimated.position);
  EXPECT_EQ(a.estimated.velocity, b.estimated.velocity);
  EXPECT_LE((a.estimated.attitude - b.estimated.attitude).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(a.disturbanceEstimate, b.disturbanceEstimate);
  EXPECT_EQ(a.margin, b.margin);
  ASSERT_EQ(a.obstacleCenters.size(), b.obstacleCenters.size());
  for (std::size_t i = 0; i < a.obstacleCenters.size(); ++i) EXPECT_EQ(a.obstacleCenters[i], b.obstacleCenters[i]);
}

// Keeps a trailing empty cell (the contraction_release of a held sample); drops the empty piece
// after a final line break.
std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (std::size_t at; (at = text.find(separator, start)) != std::string::npos; start = at + 1)
    parts.push_back(text.substr(start, at - start));
  if (start < text.size() || separator != '\n') parts.push_back(text.substr(start));
  return parts;
}

std::string join(const std::vector<std::string>& parts, char separator) {
  std::string text;
  for (const std::string& part : parts) text += part + separator;
  return text;
}

class RunCsv : public testing::Test {
 protected:
  void SetUp() override { ASSERT_TRUE(dir_.isValid()); }
  std::string path(const std::string& name) const { return dir_.filePath(QString::fromStdString(name)).toStdString(); }

  std::string readText(const std::string& file) const {
    QFile f(QString::fromStdString(file));
    EXPECT_TRUE(f.open(QIODevice::ReadOnly));
    return f.readAll().toStdString();
  }
  void writeText(const std::string& file, const std::string& text) const {
    QFile f(QString::fromStdString(file));
    ASSERT_TRUE(f.open(QIODevice::WriteOnly));
    f.write(text.data(), static_cast<qint64>(text.size()));
  }

  // Writes the distinctive records, replaces one cell (line numbers as an editor shows them) and
  // returns what readRunCsv says about the result.
  std::string errorAfterReplacing(int line, const std::string& column, const std::string& cell) {
    std::string error;
    EXPECT_TRUE(writeRunCsv(distinctiveRecords(), path("run.csv"), &error)) << error;
    std::vector<std::string> lines = split(readText(path("run.csv")), '\n');
    const std::vector<std::string> names = split(kHeader, ',');
    std::vector<std::string> cells = split(lines[static_cast<std::size_t>(line - 1)], ',');
    cells[static_cast<std::size_t>(std::find(names.begin(), names.end(), column) - names.begin())] = cell;
    std::string edited;
    for (std::size_t i = 0; i < cells.size(); ++i) edited += (i ? "," : "") + cells[i];
    lines[static_cast<std::size_t>(line - 1)] = edited;
    writeText(path("run.csv"), join(lines, '\n'));
    std::vector<SampleRecord> records(1);
    EXPECT_FALSE(readRunCsv(path("run.csv"), &records, &error));
    EXPECT_EQ(records.size(), 1u) << "a failed read must leave the output alone";
    return error;
  }

  QTemporaryDir dir_;
};

TEST(RunCsvFormat, HeaderIsExact) {
  EXPECT_EQ(runCsvHeader(), kHeader);
}

TEST(RunCsvFormat, RowHasOneCellPerColumnInTheHeadersOrder) {
  SampleRecord r;
  r.t = 1.25;
  r.state.position = Vec3(1, 2, 3);
  r.state.attitude = rotationFromEuler(0.5, -0.25, 0.125);
  r.thrust = 78.5;
  r.positionContractionOk = false;
  r.positionStatus = SolveStatus::IterationCap;
  r.attitudeStatus = SolveStatus::Infeasible;
  r.minClearance = std::numeric_limits<double>::infinity();
  r.detected = 2;
  const std::vector<std::string> cells = split(runCsvRow(r), ',');
  const std::vector<std::string> names = split(kHeader, ',');
  ASSERT_EQ(cells.size(), names.size());
  const auto cell = [&](const std::string& name) {
    return cells[static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin())];
  };
  EXPECT_EQ(cell("t"), "1.25");
  EXPECT_EQ(cell("z"), "3");
  EXPECT_EQ(std::stod(cell("roll")), 0.5);
  EXPECT_NEAR(std::stod(cell("pitch")), -0.25, 1e-15);
  EXPECT_NEAR(std::stod(cell("yaw")), 0.125, 1e-15);
  EXPECT_EQ(cell("thrust"), "78.5");
  EXPECT_EQ(cell("contraction_ok"), "0");
  EXPECT_EQ(cell("pos_contraction_ok"), "0");
  EXPECT_EQ(cell("att_contraction_ok"), "1");
  EXPECT_EQ(cell("pos_status"), "iteration_cap");
  EXPECT_EQ(cell("att_status"), "infeasible");
  EXPECT_EQ(cell("min_clearance"), "inf");
  EXPECT_EQ(cell("detected"), "2");
  EXPECT_EQ(cell("contraction_release"), "");  // held
  r.contractionRelease = ContractionRelease::Obstacle;
  const std::vector<std::string> released = split(runCsvRow(r), ',');
  EXPECT_EQ(released[static_cast<std::size_t>(std::find(names.begin(), names.end(), "contraction_release") - names.begin())],
            "obstacle");
}

TEST_F(RunCsv, RecordsRoundTripFieldByField) {
  const std::vector<SampleRecord> records = distinctiveRecords();
  std::string error;
  ASSERT_TRUE(writeRunCsv(records, path("run.csv"), &error)) << error;
  std::vector<SampleRecord> read;
  ASSERT_TRUE(readRunCsv(path("run.csv"), &read, &error)) << error;
  ASSERT_EQ(read.size(), records.size());
  for (std::size_t i = 0; i < records.size(); ++i) {
    SCOPED_TRACE("record " + std::to_string(i));
    expectSameRecord(read[i], records[i]);
  }
  const std::string text = readText(path("run.csv"));
  EXPECT_EQ(text.rfind(std::string(kHeader) + "\n", 0), 0u);
  EXPECT_EQ(split(text, '\n').size(), records.size() + 1);
}

TEST_F(RunCsv, MovingObstacleCentresFollowTheFixedColumnsAndRoundTrip) {
  std::vector<SampleRecord> records = distinctiveRecords();
  for (std::size_t k = 0; k < records.size(); ++k)
    records[k].obstacleCenters = {Vec3(4, 0.3 * k, 2), Vec3(6, 6, -1.0 / 3.0 - k)};
  std::string error;
  ASSERT_TRUE(writeRunCsv(records, path("run.csv"), &error)) << error;
  const std::string text = readText(path("run.csv"));
  EXPECT_EQ(text.rfind(std::string(kHeader) + ",obs1_x,obs1_y,obs1_z,obs2_x,obs2_y,obs2_z\n", 0), 0u) << text.substr(0, 600);
  std::vector<SampleRecord> read;
  ASSERT_TRUE(readRunCsv(path("run.csv"), &read, &error)) << error;
  ASSERT_EQ(read.size(), records.size());
  for (std::size_t i = 0; i < records.size(); ++i) expectSameRecord(read[i], records[i]);
  // Columns after the fixed ones that are not obstacle centres are refused.
  std::string renamed = text;
  renamed.replace(renamed.find("obs2_y"), 6, "banana");
  writeText(path("run.csv"), renamed);
  EXPECT_FALSE(readRunCsv(path("run.csv"), &read, &error));
  EXPECT_NE(error.find("obstacle centres"), std::string::npos) << error;
}

TEST_F(RunCsv, EmptyRunIsJustTheHeader) {
  std::string error;
  ASSERT_TRUE(writeRunCsv({}, path("run.csv"), &error)) << error;
  EXPECT_EQ(readText(path("run.csv")), std::string(kHeader) + "\n");
  std::vector<SampleRecord> read(3);
  ASSERT_TRUE(readRunCsv(path("run.csv"), &read, &error)) << error;
  EXPECT_TRUE(read.empty());
}

TEST_F(RunCsv, WindowsLineEndingsAreRead) {
  std::string error;
  ASSERT_TRUE(writeRunCsv(distinctiveRecords(), path("run.csv"), &error)) << error;
  std::string crlf;
  for (const std::string& line : split(readText(path("run.csv")), '\n')) crlf += line + "\r\n";
  writeText(path("run.csv"), crlf);
  std::vector<SampleRecord> read;
  ASSERT_TRUE(readRunCsv(path("run.csv"), &read, &error)) << error;
  EXPECT_EQ(read.size(), 5u);
}

TEST_F(RunCsv, BadCellNamesLineAndColumn) {
  EXPECT_NE(errorAfterReplacing(5, "thrust", "abc").find(R"(line 5, column "thrust": not a number ("abc"))"),
            std::string::npos);
  EXPECT_NE(errorAfterReplacing(2, "t", "").find(R"(line 2, column "t": not a number (""))"), std::string::npos);
  EXPECT_NE(errorAfterReplacing(3, "x", "1.5x").find(R"(line 3, column "x": not a number ("1.5x"))"),
            std::string::npos);
  EXPECT_NE(errorAfterReplacing(3, "pos_evals", "1.5").find(R"(line 3, column "pos_evals": not an integer ("1.5"))"),
            std::string::npos);
  EXPECT_NE(errorAfterReplacing(4, "att_contraction_ok", "yes")
                .find(R"(line 4, column "att_contraction_ok": not 0 or 1 ("yes"))"),
            std::string::npos);
  EXPECT_NE(errorAfterReplacing(6, "att_status", "stuck").find(R"(line 6, column "att_status": not a solver status ("stuck"))"),
            std::string::npos);
  // contraction_ok is derived from the other two; the distinctive record 0 has both true.
  EXPECT_NE(errorAfterReplacing(2, "contraction_ok", "0").find(R"(line 2, column "contraction_ok": disagrees)"),
            std::string::npos);
}

TEST_F(RunCsv, BadStructureNamesTheLine) {
  std::string error;
  ASSERT_TRUE(writeRunCsv(distinctiveRecords(), path("run.csv"), &error)) << error;
  std::vector<std::string> lines = split(readText(path("run.csv")), '\n');
  const std::vector<std::string> good = lines;

  lines[3] += ",7";
  writeText(path("run.csv"), join(lines, '\n'));
  std::vector<SampleRecord> read;
  EXPECT_FALSE(readRunCsv(path("run.csv"), &read, &error));
  EXPECT_NE(error.find("line 4: expected 69 columns, found 70"), std::string::npos) << error;

  lines = good;
  lines[0].replace(lines[0].find(",vx,"), 4, ",VX,");
  writeText(path("run.csv"), join(lines, '\n'));
  EXPECT_FALSE(readRunCsv(path("run.csv"), &read, &error));
  EXPECT_NE(error.find(R"(line 1, column 5: not a run file: expected "vx" in the header (got "VX"))"), std::string::npos)
      << error;

  lines = good;
  lines.insert(lines.begin() + 2, "");
  writeText(path("run.csv"), join(lines, '\n'));
  EXPECT_FALSE(readRunCsv(path("run.csv"), &read, &error));
  EXPECT_NE(error.find("line 3: expected 69 columns, found 1"), std::string::npos) << error;

  writeText(path("run.csv"), "");
  EXPECT_FALSE(readRunCsv(path("run.csv"), &read, &error));
  EXPECT_NE(error.find("empty file"), std::string::npos) << error;

  writeText(path("run.csv"), "t,x,y\n0,1,2\n");
  EXPECT_FALSE(readRunCsv(path("run.csv"), &read, &error));
  EXPECT_NE(error.find("line 1: not a run file"), std::string::npos) << error;
  EXPECT_TRUE(read.empty());
}

TEST_F(RunCsv, ReleaseReasonIsReadAndCheckedAgainstTheContractionFlags) {
  // Record 0 holds both contractions, record 1 released the position loop's (no_control).
  EXPECT_NE(errorAfterReplacing(3, "contraction_release", "tired")
                .find(R"(line 3, column "contraction_release": not a contraction release reason ("tired"))"),
            std::string::npos);
  EXPECT_NE(errorAfterReplacing(2, "contraction_release", "solver").find("a reason for a held contraction"),
            std::string::npos);
  EXPECT_NE(errorAfterReplacing(3, "contraction_release", "").find("empty for a contraction not held"),
            std::string::npos);
}

TEST_F(RunCsv, RunFilesWrittenBeforeTheReleaseColumnStillLoad) {
  std::string error;
  ASSERT_TRUE(writeRunCsv(distinctiveRecords(), path("run.csv"), &error)) << error;
  // Such a file ends at "detected": cut every line before the contraction_release column.
  const std::string text = readText(path("run.csv"));
  const std::vector<std::string> header = split(text.substr(0, text.find('\n')), ',');
  const std::size_t kept =
      static_cast<std::size_t>(std::find(header.begin(), header.end(), "contraction_release") - header.begin());
  std::string older;
  for (const std::string& line : split(text, '\n')) {
    if (line.empty()) continue;
    const std::vector<std::string> cells = split(line, ',');
    for (std::size_t i = 0; i < kept; ++i) older += cells[i] + (i + 1 < kept ? "," : "\n");
  }
  writeText(path("run.csv"), older);
  std::vector<SampleRecord> read;
  ASSERT_TRUE(readRunCsv(path("run.csv"), &read, &error)) << error;
  ASSERT_EQ(read.size(), 5u);
  EXPECT_EQ(read[0].contractionRelease, ContractionRelease::Held);
  EXPECT_EQ(read[1].contractionRelease, ContractionRelease::Solver);    // position loop: cannot tell which
  EXPECT_EQ(read[4].contractionRelease, ContractionRelease::Attitude);  // only the attitude loop did not hold
  EXPECT_EQ(read[1].positionContractionOk, false);
}

TEST_F(RunCsv, RunFilesWrittenBeforeTheEstimatorColumnsStillLoad) {
  std::vector<SampleRecord> records = distinctiveRecords();
  for (std::size_t k = 0; k < records.size(); ++k) records[k].obstacleCenters = {Vec3(4, 0.3 * k, 2)};
  std::string error;
  ASSERT_TRUE(writeRunCsv(records, path("run.csv"), &error)) << error;
  // Such a file ends at "r_meas", its obstacle centres after it: cut x_est..margin from every line.
  const std::string text = readText(path("run.csv"));
  const std::vector<std::string> header = split(text.substr(0, text.find('\n')), ',');
  const auto first = static_cast<std::size_t>(std::find(header.begin(), header.end(), "x_est") - header.begin());
  const auto last = static_cast<std::size_t>(std::find(header.begin(), header.end(), "margin") - header.begin());
  ASSERT_LT(first, last);
  std::string older;
  for (const std::string& line : split(text, '\n')) {
    if (line.empty()) continue;
    std::vector<std::string> cells = split(line, ',');
    cells.erase(cells.begin() + static_cast<std::ptrdiff_t>(first), cells.begin() + static_cast<std::ptrdiff_t>(last + 1));
    std::string joined = join(cells, ',');
    joined.back() = '\n';
    older += joined;
  }
  writeText(path("run.csv"), older);
  std::vector<SampleRecord> read;
  ASSERT_TRUE(readRunCsv(path("run.csv"), &read, &error)) << error;
  ASSERT_EQ(read.size(), records.size());
  for (std::size_t i = 0; i < records.size(); ++i) {
    EXPECT_EQ(read[i].measured.angularVelocity, records[i].measured.angularVelocity);
    EXPECT_EQ(read[i].obstacleCenters, records[i].obstacleCenters);
    EXPECT_EQ(read[i].estimated.position, Vec3::Zero());
    EXPECT_EQ(read[i].margin, 0.0);
  }
}

TEST_F(RunCsv, MissingFileNamesThePath) {
  std::vector<SampleRecord> read;
  std::string error;
  EXPECT_FALSE(readRunCsv(path("nope.csv"), &read, &error));
  EXPECT_NE(error.find(path("nope.csv")), std::string::npos) << error;
  EXPECT_NE(error.find("No such file or directory"), std::string::npos) << error;
}

TEST_F(RunCsv, FailedWriteReturnsFalseAndLeavesNoFile) {
  const std::string target = path("missing-dir/run.csv");
  std::string error;
  EXPECT_FALSE(writeRunCsv(distinctiveRecords(), target, &error));
  EXPECT_NE(error.find(target), std::string::npos) << error;
  EXPECT_NE(error.find("No such file or directory"), std::string::npos) << error;
  EXPECT_FALSE(QFile::exists(QString::fromStdString(target)));
  EXPECT_TRUE(QDir(dir_.path()).entryList(QDir::AllEntries | QDir::NoDotAndDotDot).isEmpty());
  EXPECT_FALSE(writeRunCsv({}, target, nullptr));
}

TEST_F(RunCsv, OverwriteReplacesTheOldRunAtomically) {
  std::string error;
  ASSERT_TRUE(writeRunCsv(distinctiveRecords(), path("run.csv"), &error)) << error;
  ASSERT_TRUE(writeRunCsv({distinctiveRecords()[2]}, path("run.csv"), &error)) << error;
  std::vector<SampleRecord> read;
  ASSERT_TRUE(readRunCsv(path("run.csv"), &read, &error)) << error;
  ASSERT_EQ(read.size(), 1u);
  expectSameRecord(read[0], distinctiveRecords()[2]);
  EXPECT_EQ(QDir(dir_.path()).entryList(QDir::Files), QStringList{"run.csv"});
}


// The writer without a forced sync (mpc-sim's runs) keeps every other guarantee of the durable one.
TEST_F(RunCsv, UnsyncedWriteIsTheSameFileWrittenAsAtomically) {
  std::string error;
  ASSERT_TRUE(writeRunCsv(distinctiveRecords(), path("durable.csv"), &error)) << error;
  ASSERT_TRUE(writeRunCsv(distinctiveRecords(), path("run.csv"), &error, FileSync::Reproducible)) << error;
  EXPECT_EQ(readText(path("run.csv")), readText(path("durable.csv")));
  ASSERT_TRUE(writeRunCsv({distinctiveRecords()[2]}, path("run.csv"), &error, FileSync::Reproducible)) << error;
  std::vector<SampleRecord> read;
  ASSERT_TRUE(readRunCsv(path("run.csv"), &read, &error)) << error;
  ASSERT_EQ(read.size(), 1u);
  EXPECT_EQ(QDir(dir_.path()).entryList(QDir::Files), (QStringList{"durable.csv", "run.csv"}));  // no temporary left
}

TEST_F(RunCsv, ReplacingKeepsTheFilesPermissionsAndWritesThroughALink) {
  std::string error;
  ASSERT_TRUE(writeRunCsv(distinctiveRecords(), path("run.csv"), &error, FileSync::Reproducible)) << error;
  const QFileDevice::Permissions own = QFileDevice::ReadOwner | QFileDevice::WriteOwner;
  ASSERT_TRUE(QFile::setPermissions(QString::fromStdString(path("run.csv")), own));
  ASSERT_TRUE(QFile::link(QString::fromStdString(path("run.csv")), QString::fromStdString(path("latest.csv"))));
  ASSERT_TRUE(writeRunCsv({distinctiveRecords()[3]}, path("latest.csv"), &error, FileSync::Reproducible)) << error;
  EXPECT_TRUE(QFileInfo(QString::fromStdString(path("latest.csv"))).isSymLink());  // still a link
  std::vector<SampleRecord> read;
  ASSERT_TRUE(readRunCsv(path("run.csv"), &read, &error)) << error;  // the target was replaced
  ASSERT_EQ(read.size(), 1u);
  expectSameRecord(read[0], distinctiveRecords()[3]);
  struct stat st {};
  ASSERT_EQ(::stat(path("run.csv").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
}

TEST_F(RunCsv, AbandonedWriteLeavesTheOldFileAndNothingElse) {
  std::string error;
  ASSERT_TRUE(writeRunCsv(distinctiveRecords(), path("run.csv"), &error)) << error;
  const std::string before = readText(path("run.csv"));
  {
    AtomicFile file(path("run.csv"), FileSync::Reproducible);
    ASSERT_TRUE(file.open(&error)) << error;
    EXPECT_TRUE(file.write("t\n", 2));
  }  // destroyed before commit()
  EXPECT_EQ(readText(path("run.csv")), before);
  EXPECT_EQ(QDir(dir_.path()).entryList(QDir::Files), QStringList{"run.csv"});
  AtomicFile folder(dir_.path().toStdString(), FileSync::Reproducible);
  EXPECT_FALSE(folder.open(&error));
  EXPECT_NE(error.find("it is a folder"), std::string::npos) << error;
}

}  // namespace
}  // namespace mpc
