#include "core/io/comparison_io.hpp"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QString>

#include "core/io/json_messages.hpp"
#include "core/io/output_file.hpp"
#include "core/io/scenario_io.hpp"

namespace mpc {
namespace {

constexpr const char* kFormat = "mpc-planner-comparison";
constexpr qint64 kMaxFileBytes = 16 * 1024 * 1024;

struct Refusal {
  std::string message;
};

ComparisonRun readRun(const QJsonValue& value, std::size_t index) {
  std::string where = "runs";
  appendIndex(where, index);
  if (!value.isObject()) throw Refusal{where + ": expected an object" + describeJsonValue(value)};
  const QJsonObject o = value.toObject();
  for (auto it = o.begin(); it != o.end(); ++it) {
    const QString key = it.key();
    if (key != QLatin1String("label") && key != QLatin1String("visible") && key != QLatin1String("scenario")) {
      throw Refusal{where + ": unknown key " + quotedText(key)};
    }
  }
  ComparisonRun run;
  const QJsonValue label = o.value(QLatin1String("label"));
  if (!label.isString()) throw Refusal{where + ".label: expected a string" + describeJsonValue(label)};
  run.label = oneLine(label.toString().toStdString());
  const QJsonValue visible = o.value(QLatin1String("visible"));
  if (!visible.isUndefined() && !visible.isBool()) {
    throw Refusal{where + ".visible: expected true or false" + describeJsonValue(visible)};
  }
  run.visible = visible.toBool(true);
  const QJsonValue scenario = o.value(QLatin1String("scenario"));
  if (!scenario.isObject()) throw Refusal{where + ".scenario: expected an object" + describeJsonValue(scenario)};
  const ScenarioLoadResult loaded = parseScenarioJson(QJsonDocument(scenario.toObject()).toJson().toStdString());
  if (!loaded.ok) throw Refusal{where + ".scenario: " + loaded.error};
  run.scenario = loaded.scenario;
  return run;
}

}  // namespace

std::string comparisonToJson(const std::vector<ComparisonRun>& runs) {
  QJsonArray array;
  for (const ComparisonRun& r : runs) {
    const QJsonObject scenario = QJsonDocument::fromJson(QByteArray::fromStdString(scenarioToJson(r.scenario))).object();
    array.append(QJsonObject{{"label", QString::fromStdString(r.label)}, {"visible", r.visible}, {"scenario", scenario}});
  }
  const QJsonObject root{{"format", kFormat}, {"version", 1}, {"runs", array}};
  return QJsonDocument(root).toJson(QJsonDocument::Indented).toStdString();
}

ComparisonLoadResult parseComparisonJson(const std::string& jsonText) {
  ComparisonLoadResult result;
  const QByteArray bytes = QByteArray::fromStdString(jsonText);
  QJsonParseError parseError;
  const QJsonDocument doc = QJsonDocument::fromJson(bytes, &parseError);
  try {
    if (parseError.error != QJsonParseError::NoError) throw Refusal{syntaxErrorMessage(bytes, parseError)};
    if (!doc.isObject()) throw Refusal{"expected a JSON object at the top level"};
    const QJsonObject root = doc.object();
    const QJsonValue format = root.value(QLatin1String("format"));
    if (format.toString() != QLatin1String(kFormat)) {
      throw Refusal{std::string("format: expected \"") + kFormat + "\"" + describeJsonValue(format) +
                    (format.toString() == QLatin1String("mpc-planner-scenario") ? " (a scenario: open it with File > Open)" : "")};
    }
    const QJsonValue version = root.value(QLatin1String("version"));
    if (version.toDouble(-1) != 1) throw Refusal{"version: expected 1" + describeJsonValue(version)};
    const QJsonValue runs = root.value(QLatin1String("runs"));
    if (!runs.isArray()) throw Refusal{"runs: expected an array" + describeJsonValue(runs)};
    const QJsonArray array = runs.toArray();
    if (array.isEmpty()) throw Refusal{"runs: empty (nothing to compare)"};
    if (static_cast<std::size_t>(array.size()) > kMaxComparisonRuns) {
      throw Refusal{"runs: " + std::to_string(array.size()) + " runs, at most " + std::to_string(kMaxComparisonRuns)};
    }
    for (qsizetype i = 0; i < array.size(); ++i) result.runs.push_back(readRun(array.at(i), static_cast<std::size_t>(i)));
    result.ok = true;
  } catch (const Refusal& r) {
    result = ComparisonLoadResult{};
    result.error = oneLine(r.message);
  }
  return result;
}

ComparisonLoadResult loadComparisonFile(const std::string& path) {
  ComparisonLoadResult failure;
  std::string text, reason;
  if (!readRegularFile(path, kMaxFileBytes, &text, &reason)) {
    failure.error = "cannot load \"" + path + "\": " + reason;
    return failure;
  }
  if (text.size() > static_cast<std::size_t>(kMaxFileBytes)) {
    failure.error = "cannot load \"" + path + "\": file is too large (over 16 MiB)";
    return failure;
  }
  ComparisonLoadResult result = parseComparisonJson(text);
  if (!result.ok) result.error = "\"" + path + "\": " + result.error;
  return result;
}

bool saveComparisonFile(const std::vector<ComparisonRun>& runs, const std::string& path, std::string* error) {
  const auto fail = [&](const std::string& reason) {
    if (error) *error = "cannot save \"" + path + "\": " + reason;
    return false;
  };
  if (runs.empty()) return fail("no run to save");
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (const std::string invalid = validateScenario(runs[i].scenario); !invalid.empty()) {
      return fail("runs[" + std::to_string(i) + "].scenario: " + invalid);
    }
  }
  const std::string text = comparisonToJson(runs);
  return writeFileAtomically(path, text, FileSync::Durable, error);
}

}  // namespace mpc
