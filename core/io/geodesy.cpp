#include "core/io/geodesy.hpp"

#include <cmath>

#include <GeographicLib/LocalCartesian.hpp>
#include <QByteArray>
#include <QLocale>

namespace mpc {
namespace {

std::string shortest(double value) {
  return QByteArray::number(value, 'g', QLocale::FloatingPointShortest).toStdString();
}

// Beyond this an altitude is a unit mistake (feet, millimetres), not a flight.
constexpr double kMaxAltitude = 1e5;  // m

}  // namespace

std::string geoPointProblem(const GeoPoint& p) {
  const auto range = [](const char* name, double value, double limit) -> std::string {
    if (std::isfinite(value) && std::abs(value) <= limit) return {};
    return std::string(name) + ": must be in [" + shortest(-limit) + ", " + shortest(limit) + "] (got " +
           shortest(value) + ")";
  };
  if (std::string problem = range("latitude", p.latitude, 90); !problem.empty()) return problem;
  if (std::string problem = range("longitude", p.longitude, 180); !problem.empty()) return problem;
  return range("altitude", p.altitude, kMaxAltitude);
}

LocalFrame::LocalFrame(const GeoPoint& origin)
    : origin_(origin),
      projection_(std::make_shared<const GeographicLib::LocalCartesian>(origin.latitude, origin.longitude,
                                                                        origin.altitude)) {}

Vec3 LocalFrame::toLocal(const GeoPoint& p) const {
  double east = 0, north = 0, up = 0;
  projection_->Forward(p.latitude, p.longitude, p.altitude, east, north, up);
  return Vec3(north, east, -up);
}

GeoPoint LocalFrame::toGeo(const Vec3& ned) const {
  GeoPoint p;
  projection_->Reverse(ned.y(), ned.x(), -ned.z(), p.latitude, p.longitude, p.altitude);
  return p;
}

GeoPoint LocalFrame::toGeoAtAltitude(const Eigen::Vector2d& northEast, double altitude) const {
  // Fixed-point iteration on the plane's point: the map from it to the level point's north and
  // east is the identity to within a relative h/R (a few 1e-5 at 100 km), so each round gains
  // about five digits.
  Eigen::Vector2d aim = northEast;
  GeoPoint g;
  for (int round = 0; round < 8; ++round) {
    g = toGeo(Vec3(aim.x(), aim.y(), 0.0));
    g.altitude = altitude;
    const Eigen::Vector2d miss = northEast - toLocal(g).head<2>();
    if (!(miss.norm() > 1e-7)) break;
    aim += miss;
  }
  return g;
}

}  // namespace mpc
