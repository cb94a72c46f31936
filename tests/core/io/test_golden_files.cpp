// Every scenario the project ships or tests with, and every mission it imports, saved as the
// program saves it (or refused with the loader's message), compared byte for byte with the
// expected output in tests/core/fixtures/golden/. The file's reader and writer are generated from
// the settings table (core/io/settings.hpp): these files prove that a change of that machinery
// reads every file to the same scenario, writes it back to the same bytes and refuses a bad file
// with the same message. A deliberate change of the format: run the test with
// MPC_UPDATE_GOLDEN=1 and commit the new expected files with the change.
#include "core/io/mission.hpp"
#include "core/io/scenario_io.hpp"

#include <gtest/gtest.h>

#include <QDir>
#include <QDirIterator>
#include <QFile>

#include <algorithm>
#include <cstdlib>
#include <string>
#include <vector>

namespace mpc {
namespace {

const QString kGolden = QStringLiteral(MPC_TEST_FIXTURES "/golden/");

std::string readText(const QString& path) {
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly)) return "(missing " + path.toStdString() + ")";
  return f.readAll().toStdString();
}

// The loader's whole answer: the saved scenario and the warnings, or the refusal.
std::string loaded(const ScenarioLoadResult& r) {
  if (!r.ok) return "error: " + r.error + "\n";
  std::string text = scenarioToJson(r.scenario);
  for (const std::string& w : r.warnings) text += "warning: " + w + "\n";
  return text;
}

// The importer's scenario only: its warnings are the importer's business, not the file format's.
std::string imported(const MissionImport& m) {
  return m.ok ? scenarioToJson(m.scenario) : "error: " + m.error + "\n";
}

void expectGolden(const QString& name, const std::string& actual) {
  SCOPED_TRACE(name.toStdString());
  const QString path = kGolden + name;
  if (std::getenv("MPC_UPDATE_GOLDEN") != nullptr) {
    QFile out(path);
    ASSERT_TRUE(out.open(QIODevice::WriteOnly | QIODevice::Truncate));
    out.write(actual.data(), static_cast<qint64>(actual.size()));
    return;
  }
  EXPECT_EQ(readText(path), actual);
}

// "resources/scenarios/slalom.json" -> "resources__scenarios__slalom.json.out".
QString goldenName(const QString& relative) { return QString(relative).replace('/', QStringLiteral("__")) + ".out"; }

std::vector<QString> filesUnder(const QString& dir, const QStringList& patterns) {
  std::vector<QString> files;
  QDirIterator it(dir, patterns, QDir::Files, QDirIterator::Subdirectories);
  while (it.hasNext()) files.push_back(it.next());
  std::sort(files.begin(), files.end());
  return files;
}

TEST(GoldenFiles, EveryScenarioFileLoadsAndSavesAsBefore) {
  const QDir root(QStringLiteral(MPC_SOURCE_DIR));
  std::vector<QString> files = filesUnder(root.filePath("resources/scenarios"), {"*.json"});
  for (const QString& f : filesUnder(QStringLiteral(MPC_TEST_FIXTURES), {"*.json"}))
    if (!f.startsWith(kGolden) && !f.contains(QStringLiteral("/missions/"))) files.push_back(f);
  ASSERT_GE(files.size(), 20u);
  for (const QString& file : files) expectGolden(goldenName(root.relativeFilePath(file)), loaded(loadScenarioFile(file.toStdString())));
}

TEST(GoldenFiles, EveryMissionImportsToTheSameScenario) {
  const QDir root(QStringLiteral(MPC_SOURCE_DIR));
  const std::vector<QString> files =
      filesUnder(QStringLiteral(MPC_TEST_FIXTURES "/missions"), {"*.plan", "*.waypoints"});
  ASSERT_GE(files.size(), 10u);
  for (const QString& file : files)
    expectGolden(goldenName(root.relativeFilePath(file)), imported(importMissionFile(file.toStdString())));
}

TEST(GoldenFiles, TheProgramsOwnScenariosSaveAsBefore) {
  expectGolden("default.json.out", scenarioToJson(Scenario{}));
  expectGolden("paper.json.out", scenarioToJson(paperScenario()));
  expectGolden("paper-settings.json.out", scenarioToJson(withPaperSettings(paperScenario())));
}

}  // namespace
}  // namespace mpc
