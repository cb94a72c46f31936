#include "core/io/obstacles_geojson.hpp"

#include <cmath>
#include <optional>

#include <QByteArray>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QJsonParseError>

#include "core/io/geodesy.hpp"
#include "core/io/json_messages.hpp"
#include "core/io/output_file.hpp"
#include "core/plant/shapes.hpp"

namespace mpc {
namespace {

constexpr std::size_t kMaxBytes = 64u << 20;  // a city district's buildings fit many times over

struct Refusal {
  std::string message;
};

std::string num(double value) { return QString::number(value, 'g', 10).toStdString(); }

std::string indexed(const std::string& path, qsizetype index) {
  std::string out = path;
  appendIndex(out, static_cast<std::size_t>(index));
  return out;
}

class Reader {
 public:
  Reader(const Scenario& scenario, MapObstacles& out)
      : frame_(*scenario.geoOrigin),
        ground_(std::isfinite(scenario.environment.ground) ? scenario.environment.ground : 0.0),
        out_(out) {}

  void root(const QJsonObject& json) {
    const QString type = json.value("type").toString();
    if (type == "FeatureCollection") {
      const QJsonValue features = json.value("features");
      if (!features.isArray()) throw Refusal{"features: expected an array of features" + describeJsonValue(features)};
      const QJsonArray list = features.toArray();
      for (qsizetype i = 0; i < list.size(); ++i) {
        const std::string where = indexed("features", i);
        if (!list[i].isObject()) throw Refusal{where + ": expected a feature object" + describeJsonValue(list[i])};
        feature(list[i].toObject(), where);
      }
    } else if (type == "Feature") {
      feature(json, "feature");
    } else if (type == "Polygon" || type == "MultiPolygon" || type == "Point") {
      geometry(json, "geometry", QJsonObject{}, "properties");
    } else {
      throw Refusal{"type: expected \"FeatureCollection\", \"Feature\" or a geometry" + describeJsonValue(json.value("type"))};
    }
    if (defaultHeights_ > 0)
      out_.warnings.push_back(std::to_string(defaultHeights_) + " feature(s) without a height property: " + num(kDefaultMapHeight) +
                              " m assumed");
  }

 private:
  void feature(const QJsonObject& json, const std::string& where) {
    const QJsonValue g = json.value("geometry");
    if (g.isNull() || g.isUndefined()) {
      out_.warnings.push_back(where + ": no geometry, skipped");
      return;
    }
    if (!g.isObject()) throw Refusal{where + ".geometry: expected a geometry object" + describeJsonValue(g)};
    const QJsonValue p = json.value("properties");
    if (!p.isNull() && !p.isUndefined() && !p.isObject())
      throw Refusal{where + ".properties: expected an object or null" + describeJsonValue(p)};
    geometry(g.toObject(), where + ".geometry", p.toObject(), where + ".properties");
  }

  void geometry(const QJsonObject& g, const std::string& where, const QJsonObject& properties, const std::string& propertiesWhere) {
    const QString type = g.value("type").toString();
    const QJsonValue coordinates = g.value("coordinates");
    const std::string at = where + ".coordinates";
    if (type == "Polygon" || type == "MultiPolygon") {
      const double top = ground_ + height(properties, propertiesWhere);
      if (type == "Polygon") {
        polygon(coordinates, at, top);
      } else {
        const QJsonArray polygons = array(coordinates, at, "an array of polygons");
        if (polygons.isEmpty()) throw Refusal{at + ": a MultiPolygon needs at least one polygon"};
        for (qsizetype k = 0; k < polygons.size(); ++k) polygon(polygons[k], indexed(at, k), top);
      }
    } else if (type == "Point") {
      const QJsonValue r = properties.value("radius");
      const std::optional<double> radius = number(r);
      if (!radius) throw Refusal{propertiesWhere + ".radius: a Point needs a radius in m to be a cylinder" + describeJsonValue(r)};
      if (!(*radius > 0.0 && *radius <= 1e4))
        throw Refusal{propertiesWhere + ".radius: must be in (0, 10000] m (got " + num(*radius) + ")"};
      const Eigen::Vector2d c = local(coordinates, at);
      Obstacle o = Obstacle::cylinder(Vec3(c.x(), c.y(), -ground_), *radius);
      o.bottom = ground_;
      o.top = ground_ + height(properties, propertiesWhere);
      out_.obstacles.push_back(o);
    } else {
      out_.warnings.push_back(where + ".type: " + (type.isEmpty() ? std::string("none") : type.toStdString()) +
                              " is not an obstacle (Polygon, MultiPolygon or Point), skipped");
    }
  }

  // The feature's height (m above the ground), or the default.
  double height(const QJsonObject& properties, const std::string& where) {
    const QJsonValue h = properties.value("height");
    if (h.isUndefined() || h.isNull()) {
      ++defaultHeights_;
      return kDefaultMapHeight;
    }
    const std::optional<double> value = number(h);
    if (!value) throw Refusal{where + ".height: expected a number of metres" + describeJsonValue(h)};
    if (!(*value > 0.0 && *value <= kMaxMapHeight))
      throw Refusal{where + ".height: must be in (0, " + num(kMaxMapHeight) + "] m (got " + num(*value) + ")"};
    return *value;
  }

  // A number, or a string holding one (OpenStreetMap's tags are strings: "height": "12.5").
  static std::optional<double> number(const QJsonValue& v) {
    if (v.isDouble()) return v.toDouble();
    if (!v.isString()) return std::nullopt;
    bool ok = false;
    const double value = v.toString().trimmed().toDouble(&ok);
    return ok ? std::optional<double>(value) : std::nullopt;
  }

  static QJsonArray array(const QJsonValue& v, const std::string& where, const char* what) {
    if (!v.isArray()) throw Refusal{where + ": expected " + what + describeJsonValue(v)};
    return v.toArray();
  }

  // [longitude, latitude(, altitude)] in the local frame's north, east.
  Eigen::Vector2d local(const QJsonValue& v, const std::string& where) const {
    const QJsonArray p = v.toArray();
    if (!v.isArray() || p.size() < 2 || !p[0].isDouble() || !p[1].isDouble())
      throw Refusal{where + ": expected a position [longitude, latitude]" + describeJsonValue(v)};
    const double longitude = p[0].toDouble(), latitude = p[1].toDouble();
    if (!(longitude >= -180.0 && longitude <= 180.0))
      throw Refusal{indexed(where, 0) + ": longitude must be in [-180, 180] (got " + num(longitude) + ")"};
    if (!(latitude >= -90.0 && latitude <= 90.0))
      throw Refusal{indexed(where, 1) + ": latitude must be in [-90, 90] (got " + num(latitude) + ")"};
    const Vec3 ned = frame_.toLocal(GeoPoint{latitude, longitude, frame_.origin().altitude});
    return ned.head<2>();
  }

  // A Polygon's rings: the first is the footprint (closed, RFC 7946 section 3.1.6), holes ignored.
  void polygon(const QJsonValue& v, const std::string& where, double top) {
    const QJsonArray rings = array(v, where, "an array of linear rings");
    if (rings.isEmpty()) throw Refusal{where + ": a Polygon needs its outer ring"};
    const std::string ringWhere = indexed(where, 0);
    const QJsonArray ring = array(rings[0], ringWhere, "a linear ring (an array of positions)");
    if (ring.size() < 4) throw Refusal{ringWhere + ": ring needs at least 4 positions (got " + std::to_string(ring.size()) + ")"};
    std::vector<Eigen::Vector2d> footprint;
    for (qsizetype k = 0; k < ring.size(); ++k) footprint.push_back(local(ring[k], indexed(ringWhere, k)));
    if (ring.first() != ring.last())
      throw Refusal{ringWhere + ": ring is not closed (its last position must repeat its first)"};
    footprint.pop_back();
    if (const std::string problem = polygonProblem(footprint); !problem.empty()) throw Refusal{ringWhere + ": " + problem};
    if (rings.size() > 1)
      out_.warnings.push_back(where + ": " + std::to_string(rings.size() - 1) + " hole(s) ignored (the footprint is taken as solid)");
    out_.obstacles.push_back(Obstacle::prism(std::move(footprint), ground_, top));
  }

  LocalFrame frame_;
  double ground_;
  MapObstacles& out_;
  int defaultHeights_ = 0;
};

}  // namespace

MapObstacles parseMapObstacles(const std::string& text, const Scenario& scenario) {
  MapObstacles out;
  try {
    if (!scenario.geoOrigin)
      throw Refusal{"geo_origin: the scenario has none, and a map's WGS84 positions need one (import a mission, or give "
                    "the scenario a geo_origin)"};
    const QByteArray bytes = QByteArray::fromStdString(text);
    if (const std::string encoding = encodingProblem(bytes); !encoding.empty()) throw Refusal{encoding};
    QJsonParseError parseError;
    const QJsonDocument document = QJsonDocument::fromJson(bytes, &parseError);
    if (parseError.error != QJsonParseError::NoError) throw Refusal{syntaxErrorMessage(bytes, parseError)};
    if (!document.isObject()) throw Refusal{"expected a GeoJSON object (a FeatureCollection, Feature or geometry)"};
    Reader(scenario, out).root(document.object());
    if (out.obstacles.empty()) throw Refusal{"features: none is a Polygon, MultiPolygon or Point with a radius"};
    out.ok = true;
  } catch (const Refusal& r) {
    out = MapObstacles{};
    out.error = oneLine(r.message);
  }
  return out;
}

MapObstacles loadMapObstaclesFile(const std::string& path, const Scenario& scenario) {
  std::string text, reason;
  if (!readRegularFile(path, kMaxBytes, &text, &reason)) {
    MapObstacles out;
    out.error = "cannot load \"" + path + "\": " + reason;
    return out;
  }
  if (text.size() > kMaxBytes) {
    MapObstacles out;
    out.error = "cannot load \"" + path + "\": file is too large (over 64 MiB)";
    return out;
  }
  MapObstacles out = parseMapObstacles(text, scenario);
  if (!out.ok) out.error = path + ": " + out.error;
  return out;
}

}  // namespace mpc
