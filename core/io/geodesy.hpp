#pragma once
// WGS84 positions and the scenario's local frame, through GeographicLib's LocalCartesian.
// The local frame is the paper's: north-east-down about a geo origin (x north, y east, z down).
// Heights: the plan files give altitudes above mean sea level (AMSL); without a geoid model they
// are used as heights above the WGS84 ellipsoid. The geoid's offset between the two is nearly
// constant over a mission's few kilometres (centimetres of change), so local positions and
// relative altitudes are unaffected; only the absolute ellipsoidal height is off by that offset.
#include <memory>
#include <string>

#include "core/plant/so3.hpp"

namespace GeographicLib {
class LocalCartesian;
}

namespace mpc {

struct GeoPoint {
  double latitude = 0.0;   // deg, [-90, 90]
  double longitude = 0.0;  // deg, [-180, 180]
  double altitude = 0.0;   // m AMSL
  bool operator==(const GeoPoint& o) const {
    return latitude == o.latitude && longitude == o.longitude && altitude == o.altitude;
  }
};

// "" when valid; else the first problem, naming the coordinate ("latitude: must be in [-90, 90]
// (got 91)").
std::string geoPointProblem(const GeoPoint& point);

class LocalFrame {
 public:
  // The origin must be valid (geoPointProblem empty).
  explicit LocalFrame(const GeoPoint& origin);
  const GeoPoint& origin() const { return origin_; }
  // North-east-down metres about the origin.
  Vec3 toLocal(const GeoPoint& point) const;
  GeoPoint toGeo(const Vec3& ned) const;
  // The point at `altitude` (m AMSL) whose north and east are `northEast`: the inverse of how a
  // mission's footprint is placed (its corners at one altitude, the local height dropped). Far
  // from the origin the tangent plane and a level surface part (tens of metres at 20 km), so
  // toGeo of the plane's point would come back elsewhere; within 1e-6 m here.
  GeoPoint toGeoAtAltitude(const Eigen::Vector2d& northEast, double altitude) const;

 private:
  GeoPoint origin_;
  std::shared_ptr<const GeographicLib::LocalCartesian> projection_;  // immutable, shared by copies
};

}  // namespace mpc
