// Readers of QGroundControl's Plan (JSON) and QGC WPL 110 (text) files into a Mission: the file's
// items as written, checked for structure and types. What the items mean is mission_import.cpp's.
#include <QByteArray>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QJsonParseError>
#include <QJsonValue>
#include <QLocale>
#include <QString>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>

#include "core/io/mission.hpp"
#include "core/io/json_messages.hpp"

namespace mpc {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// A mission of QGroundControl has at most a few thousand items; beyond this the file is not one.
constexpr std::size_t kMaxItems = 10000;
constexpr std::size_t kMaxVertices = 10000;

struct ParseError {
  std::string message;
};

[[noreturn]] void fail(const std::string& where, const std::string& problem) {
  throw ParseError{where.empty() ? problem : where + ": " + problem};
}

std::string number(double value) {
  return QByteArray::number(value, 'g', QLocale::FloatingPointShortest).toStdString();
}

std::string got(const QJsonValue& value) {
  switch (value.type()) {
    case QJsonValue::Null: return " (got null)";
    case QJsonValue::Bool: return value.toBool() ? " (got true)" : " (got false)";
    case QJsonValue::Double: return " (got " + number(value.toDouble()) + ")";
    case QJsonValue::String: {
      const QString text = value.toString();
      const QByteArray json = QJsonDocument(QJsonArray{text.left(40)}).toJson(QJsonDocument::Compact);
      return " (got the string " + json.mid(1, json.size() - 2).toStdString() + ")";
    }
    case QJsonValue::Array: return " (got an array of " + std::to_string(value.toArray().size()) + ")";
    case QJsonValue::Object: return " (got an object)";
    case QJsonValue::Undefined: return " (missing)";
  }
  return {};
}

QJsonObject objectAt(const QJsonValue& value, const std::string& where) {
  if (!value.isObject()) fail(where, "expected an object" + got(value));
  return value.toObject();
}

QJsonArray arrayAt(const QJsonValue& value, const std::string& where) {
  if (!value.isArray()) fail(where, "expected an array" + got(value));
  return value.toArray();
}

double numberAt(const QJsonValue& value, const std::string& where) {
  if (!value.isDouble()) fail(where, "expected a number" + got(value));
  return value.toDouble();
}

// A MAVLink enum value: a whole number in [0, 65535].
int enumAt(const QJsonValue& value, const std::string& where) {
  const double v = numberAt(value, where);
  if (v != std::floor(v) || v < 0 || v > 65535) fail(where, "expected a whole number in [0, 65535]" + got(value));
  return static_cast<int>(v);
}

// [latitude, longitude] or, with `altitude`, [latitude, longitude, altitude].
std::array<double, 3> coordinateAt(const QJsonValue& value, const std::string& where, bool altitude) {
  const QJsonArray a = arrayAt(value, where);
  const qsizetype n = altitude ? 3 : 2;
  if (a.size() != n) {
    fail(where, std::string("expected [latitude, longitude") + (altitude ? ", altitude]" : "]") + got(value));
  }
  std::array<double, 3> out{0, 0, 0};
  for (qsizetype i = 0; i < n; ++i) {
    const std::string at = where + "[" + std::to_string(i) + "]";
    // A null altitude is QGroundControl's "not known"; the import refuses it with its reason.
    out[static_cast<std::size_t>(i)] = (i == 2 && a[i].isNull()) ? kNaN : numberAt(a[i], at);
  }
  return out;
}

GeoPoint homeAt(const QJsonValue& value, const std::string& where) {
  // The current form is [lat, lon, alt]; older plans held a mission item with a "coordinate".
  if (value.isObject()) return homeAt(value.toObject().value("coordinate"), where + ".coordinate");
  const std::array<double, 3> c = coordinateAt(value, where, true);
  return GeoPoint{c[0], c[1], c[2]};
}

MissionItem simpleItem(const QJsonObject& json, const std::string& where) {
  MissionItem item;
  item.where = where;
  item.command = enumAt(json.value("command"), where + ".command");
  item.frame = enumAt(json.value("frame"), where + ".frame");
  const auto param = [&](const QJsonValue& v, const std::string& key) {
    return v.isNull() ? kNaN : numberAt(v, where + "." + key);
  };
  if (json.contains("coordinate")) {
    // The older form: params 1..4 (an array of 4, or keys param1..param4) and a coordinate.
    const std::array<double, 3> c = coordinateAt(json.value("coordinate"), where + ".coordinate", true);
    if (json.contains("params")) {
      const QJsonArray p = arrayAt(json.value("params"), where + ".params");
      if (p.size() != 4) fail(where + ".params", "expected 4 values beside a coordinate" + got(json.value("params")));
      for (int i = 0; i < 4; ++i) {
        item.paramKeys[i] = "params[" + std::to_string(i) + "]";
        item.params[i] = param(p[i], item.paramKeys[i]);
      }
    } else {
      for (int i = 0; i < 4; ++i) {
        item.paramKeys[i] = "param" + std::to_string(i + 1);
        const QJsonValue v = json.value(QString::fromStdString(item.paramKeys[i]));
        item.params[i] = v.isUndefined() ? 0.0 : param(v, item.paramKeys[i]);
      }
    }
    for (int i = 0; i < 3; ++i) {
      item.paramKeys[4 + i] = "coordinate[" + std::to_string(i) + "]";
      item.params[4 + i] = c[i];
    }
  } else {
    const QJsonArray p = arrayAt(json.value("params"), where + ".params");
    if (p.size() != 7) fail(where + ".params", "expected 7 values (param1..4, latitude, longitude, altitude)" + got(json.value("params")));
    for (int i = 0; i < 7; ++i) {
      item.paramKeys[i] = "params[" + std::to_string(i) + "]";
      item.params[i] = param(p[i], item.paramKeys[i]);
    }
  }
  for (std::string& key : item.paramKeys) key = where + "." + key;
  return item;
}

void readItems(const QJsonObject& mission, Mission& out) {
  const QJsonArray items = arrayAt(mission.value("items"), "mission.items");
  if (static_cast<std::size_t>(items.size()) > kMaxItems) {
    fail("mission.items", "more than " + std::to_string(kMaxItems) + " items (got " + std::to_string(items.size()) + ")");
  }
  for (qsizetype i = 0; i < items.size(); ++i) {
    const std::string where = "mission.items[" + std::to_string(i) + "]";
    const QJsonObject item = objectAt(items[i], where);
    const QString type = item.value("type").toString();
    if (type == QLatin1String("ComplexItem")) {
      const QString kind = item.value("complexItemType").toString();
      fail(where, "complex item \"" + kind.left(40).toStdString() +
                      "\" (survey, corridor or structure scan) is not supported: QGroundControl computes its "
                      "waypoints itself; add them as simple waypoints to fly them here");
    }
    if (type != QLatin1String("SimpleItem") && type != QLatin1String("missionItem")) {
      fail(where + ".type", "expected \"SimpleItem\" or \"ComplexItem\"" + got(item.value("type")));
    }
    out.items.push_back(simpleItem(item, where));
  }
}

void readGeoFence(const QJsonObject& root, Mission& out) {
  if (!root.contains("geoFence")) return;
  const QJsonObject fence = objectAt(root.value("geoFence"), "geoFence");
  if (fence.contains("circles")) {
    const QJsonArray circles = arrayAt(fence.value("circles"), "geoFence.circles");
    for (qsizetype i = 0; i < circles.size(); ++i) {
      const std::string where = "geoFence.circles[" + std::to_string(i) + "]";
      const QJsonObject json = objectAt(circles[i], where);
      const QJsonObject circle = objectAt(json.value("circle"), where + ".circle");
      GeoFenceCircle c;
      c.where = where;
      c.homeCentered = json.value("homeCentered").toBool(false);
      const QJsonValue inclusion = json.value("inclusion");
      if (!inclusion.isBool()) fail(where + ".inclusion", "expected true or false" + got(inclusion));
      c.inclusion = inclusion.toBool() || c.homeCentered;
      if (!c.homeCentered) {
        const std::array<double, 3> center = coordinateAt(circle.value("center"), where + ".circle.center", false);
        c.latitude = center[0];
        c.longitude = center[1];
      }
      c.radius = numberAt(circle.value("radius"), where + ".circle.radius");
      if (!(c.radius > 0) || c.radius > 1e6) fail(where + ".circle.radius", "must be in (0, 1e+06] m (got " + number(c.radius) + ")");
      out.circles.push_back(c);
    }
  }
  const auto readPolygon = [&out](const QJsonValue& value, const std::string& where, bool inclusion) {
    GeoFencePolygon p;
    p.where = where;
    p.inclusion = inclusion;
    const QJsonArray vertices = arrayAt(value, where + ".polygon");
    if (vertices.size() < 3) fail(where + ".polygon", "need at least 3 vertices (got " + std::to_string(vertices.size()) + ")");
    if (static_cast<std::size_t>(vertices.size()) > kMaxVertices) fail(where + ".polygon", "too many vertices");
    for (qsizetype j = 0; j < vertices.size(); ++j) {
      const std::array<double, 3> c = coordinateAt(vertices[j], where + ".polygon[" + std::to_string(j) + "]", false);
      p.vertices.push_back({c[0], c[1]});
    }
    out.polygons.push_back(p);
  };
  if (fence.contains("polygons")) {
    const QJsonArray polygons = arrayAt(fence.value("polygons"), "geoFence.polygons");
    for (qsizetype i = 0; i < polygons.size(); ++i) {
      const std::string where = "geoFence.polygons[" + std::to_string(i) + "]";
      const QJsonObject json = objectAt(polygons[i], where);
      const QJsonValue inclusion = json.value("inclusion");
      if (!inclusion.isUndefined() && !inclusion.isBool()) fail(where + ".inclusion", "expected true or false" + got(inclusion));
      readPolygon(json.value("polygon"), where, inclusion.toBool(true));
    }
  }
  // Geofence version 1 (older QGroundControl): one inclusion polygon of [lat, lon] pairs; empty
  // (as QGroundControl writes it without a fence, e.g. its own SectionTest.plan): no fence.
  if (fence.contains("polygon") && !(fence.value("polygon").isArray() && fence.value("polygon").toArray().isEmpty()))
    readPolygon(fence.value("polygon"), "geoFence", true);
}

std::string syntaxError(const QByteArray& text, const QJsonParseError& error) {
  if (const std::string encoding = encodingProblem(text); !encoding.empty()) return encoding;
  int line = 1, column = 1;
  const qsizetype end = std::min<qsizetype>(error.offset, text.size());
  for (qsizetype i = 0; i < end; ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else if ((static_cast<unsigned char>(text[i]) & 0xC0) != 0x80) {
      ++column;
    }
  }
  return "JSON syntax error at line " + std::to_string(line) + ", column " + std::to_string(column) + ": " +
         error.errorString().toStdString();
}

Mission parsePlan(const QByteArray& text) {
  if (text.trimmed().isEmpty()) fail("", "empty file (expected a QGroundControl Plan, a JSON object)");
  QJsonParseError parseError;
  const QJsonDocument document = QJsonDocument::fromJson(text, &parseError);
  if (parseError.error != QJsonParseError::NoError) fail("", syntaxError(text, parseError));
  if (!document.isObject()) fail("", "expected a JSON object at the top level (a QGroundControl Plan)");
  const QJsonObject root = document.object();
  if (root.value("fileType") != QJsonValue(QLatin1String("Plan"))) {
    fail("fileType", "expected \"Plan\" (a QGroundControl Plan file)" + got(root.value("fileType")));
  }
  if (root.value("version") != QJsonValue(1)) fail("version", "expected 1, the documented Plan version" + got(root.value("version")));
  Mission out;
  const QJsonObject mission = objectAt(root.value("mission"), "mission");
  if (mission.contains("plannedHomePosition")) out.home = homeAt(mission.value("plannedHomePosition"), out.homeWhere);
  if (mission.contains("hoverSpeed")) {
    out.hoverSpeed = numberAt(mission.value("hoverSpeed"), "mission.hoverSpeed");
    if (!(out.hoverSpeed >= 0) || out.hoverSpeed > kMaxReferenceSpeed) {
      fail("mission.hoverSpeed", "must be in [0, " + number(kMaxReferenceSpeed) + "] m/s (got " + number(out.hoverSpeed) + ")");
    }
  }
  readItems(mission, out);
  readGeoFence(root, out);
  return out;
}

// strtod on the whole field; "nan" (what QGroundControl writes for an unset param) is NaN.
bool parseField(const std::string& field, double* value) {
  if (field.empty()) return false;
  char* end = nullptr;
  *value = std::strtod(field.c_str(), &end);
  return end == field.c_str() + field.size();
}

std::vector<std::string> splitFields(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t tab = line.find('\t', start);
    fields.push_back(line.substr(start, tab == std::string::npos ? std::string::npos : tab - start));
    if (tab == std::string::npos) break;
    start = tab + 1;
  }
  if (fields.size() == 12) return fields;
  // Some tools write spaces; the documented separator is a tab.
  std::istringstream words(line);
  std::vector<std::string> spaced;
  for (std::string w; words >> w;) spaced.push_back(w);
  return spaced.size() == 12 ? spaced : fields;
}

const char* const kWplFieldNames[12] = {"index", "current", "frame", "command", "param1", "param2",
                                        "param3", "param4", "latitude", "longitude", "altitude", "autocontinue"};

Mission parseWpl(const std::string& text, std::vector<std::string>& warnings) {
  std::istringstream lines(text);
  std::string line;
  int lineNumber = 0;
  Mission out;
  out.homeWhere = "line 2 (item 0, home)";
  while (std::getline(lines, line)) {
    ++lineNumber;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (lineNumber == 1) {
      if (line.rfind("QGC WPL ", 0) != 0) fail("line 1", "expected \"QGC WPL 110\" (a QGroundControl waypoint file)");
      if (line != "QGC WPL 110") warnings.push_back("line 1: \"" + line.substr(0, 40) + "\" read as QGC WPL 110");
      continue;
    }
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    const std::size_t itemIndex = out.items.size() + (out.home ? 1 : 0);
    const std::string where = "line " + std::to_string(lineNumber) + " (item " + std::to_string(itemIndex) + ")";
    if (itemIndex > kMaxItems) fail(where, "more than " + std::to_string(kMaxItems) + " items");
    const std::vector<std::string> fields = splitFields(line);
    if (fields.size() != 12) {
      fail(where, "expected 12 tab-separated fields (index, current, frame, command, param1..4, latitude, "
                  "longitude, altitude, autocontinue), got " + std::to_string(fields.size()));
    }
    double values[12];
    for (int i = 0; i < 12; ++i) {
      if (!parseField(fields[static_cast<std::size_t>(i)], &values[i])) {
        std::string shown = fields[static_cast<std::size_t>(i)].substr(0, 20);
        for (char& c : shown) if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) c = '?';
        fail(where + ", field " + std::to_string(i + 1) + " (" + kWplFieldNames[i] + ")", "expected a number (got \"" + shown + "\")");
      }
    }
    for (int i : {0, 2, 3}) {
      if (values[i] != std::floor(values[i]) || values[i] < 0 || values[i] > 65535) {
        fail(where + ", field " + std::to_string(i + 1) + " (" + kWplFieldNames[i] + ")",
             "expected a whole number in [0, 65535] (got " + number(values[i]) + ")");
      }
    }
    if (values[0] != static_cast<double>(itemIndex)) {
      warnings.push_back(where + ": index " + number(values[0]) + " out of sequence (read as item " + std::to_string(itemIndex) + ")");
    }
    if (!out.home) {
      // Item 0 is the home position, its altitude above mean sea level.
      out.home = GeoPoint{values[8], values[9], values[10]};
      out.homeWhere = where;
      continue;
    }
    MissionItem item;
    item.where = where;
    item.frame = static_cast<int>(values[2]);
    item.command = static_cast<int>(values[3]);
    for (int i = 0; i < 7; ++i) {
      item.params[static_cast<std::size_t>(i)] = values[4 + i];
      item.paramKeys[static_cast<std::size_t>(i)] = where + ", field " + std::to_string(5 + i) + " (" + kWplFieldNames[4 + i] + ")";
    }
    out.items.push_back(item);
  }
  if (lineNumber == 0) fail("line 1", "empty file (expected \"QGC WPL 110\")");
  return out;
}

template <class Parse>
MissionParseResult guarded(Parse parse) {
  MissionParseResult result;
  try {
    result.mission = parse(result.warnings);
    result.ok = true;
  } catch (const ParseError& e) {
    result.error = oneLine(e.message);
  }
  for (std::string& w : result.warnings) w = oneLine(w);
  return result;
}

}  // namespace

MissionParseResult parsePlanJson(const std::string& text) {
  return guarded([&](std::vector<std::string>&) { return parsePlan(QByteArray::fromStdString(text)); });
}

MissionParseResult parseWaypointsText(const std::string& text) {
  return guarded([&](std::vector<std::string>& warnings) { return parseWpl(text, warnings); });
}

MissionParseResult parseMissionText(const std::string& text) {
  const std::size_t start = text.find_first_not_of(" \t\r\n");
  if (start != std::string::npos && text.compare(start, 7, "QGC WPL") == 0) return parseWaypointsText(text.substr(start));
  return parsePlanJson(text);
}

}  // namespace mpc
