#include "scenario_edit.hpp"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QRegularExpression>

#include "scenario_io.hpp"

namespace mpc {
namespace {

struct Step {
  QString key;  // object member, or empty for an array index
  int index = -1;
};

bool parsePath(const std::string& path, std::vector<Step>* steps) {
  static const QRegularExpression token(R"(^([A-Za-z_][A-Za-z0-9_]*)((?:\[\d+\])*)$)");
  for (const QString& part : QString::fromStdString(path).split('.')) {
    const QRegularExpressionMatch m = token.match(part);
    if (!m.hasMatch()) return false;
    steps->push_back({m.captured(1), -1});
    static const QRegularExpression index(R"(\[(\d+)\])");
    for (auto it = index.globalMatch(m.captured(2)); it.hasNext();) {
      bool ok = false;
      const int value = it.next().captured(1).toInt(&ok);
      if (!ok) return false;  // an index beyond int would otherwise read as 0 and edit the wrong item
      steps->push_back({QString(), value});
    }
  }
  return !steps->empty();
}

// Writes `value` at steps[i..] inside `node`; false when the path does not name an existing number.
bool assign(QJsonValue& node, const std::vector<Step>& steps, size_t i, double value) {
  if (i == steps.size()) {
    if (!node.isDouble()) return false;
    node = value;
    return true;
  }
  const Step& s = steps[i];
  if (!s.key.isEmpty()) {
    if (!node.isObject()) return false;
    QJsonObject object = node.toObject();
    if (!object.contains(s.key)) return false;
    QJsonValue child = object.value(s.key);
    if (!assign(child, steps, i + 1, value)) return false;
    object.insert(s.key, child);
    node = object;
    return true;
  }
  if (!node.isArray()) return false;
  QJsonArray array = node.toArray();
  if (s.index < 0 || s.index >= array.size()) return false;
  QJsonValue child = array.at(s.index);
  if (!assign(child, steps, i + 1, value)) return false;
  array.replace(s.index, child);
  node = array;
  return true;
}

}  // namespace

bool setScenarioNumber(Scenario* scenario, const std::string& path, double value, std::string* error) {
  std::vector<Step> steps;
  if (!parsePath(path, &steps)) {
    *error = path + ": not a setting path (expected e.g. position_mpc.k1 or obstacles[0].radius)";
    return false;
  }
  QJsonValue root = QJsonDocument::fromJson(QByteArray::fromStdString(scenarioToJson(*scenario))).object();
  // Infinity has no JSON form; the file writes it as null.
  if (path == "detection_range") {
    QJsonObject o = root.toObject();
    o.insert("detection_range", value);
    root = o;
  } else if (!assign(root, steps, 0, value)) {
    *error = path + ": no such numeric setting in this scenario";
    return false;
  }
  const ScenarioLoadResult parsed = parseScenarioJson(QJsonDocument(root.toObject()).toJson().toStdString());
  if (!parsed.ok) {
    *error = parsed.error;
    return false;
  }
  *scenario = parsed.scenario;
  return true;
}

}  // namespace mpc
