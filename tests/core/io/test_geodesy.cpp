// The scenario's local frame on the globe (core/io/geodesy.hpp): north-east-down metres about a
// geo origin, as the mission import and export use it. Checked against numbers published for the
// WGS 84 ellipsoid, not against GeographicLib itself: a wrong axis, sign or height would move an
// imported mission's waypoints and obstacles.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/io/geodesy.hpp"

using namespace mpc;

namespace {

// WGS 84's defining constants (NIMA TR8350.2): semi-major axis and flattening.
constexpr double kA = 6378137.0;
constexpr double kF = 1.0 / 298.257223563;
constexpr double kE2 = kF * (2.0 - kF);
constexpr double kDeg = M_PI / 180.0;

// Earth-centred, earth-fixed coordinates of a geodetic point, in closed form.
Vec3 ecef(const GeoPoint& p) {
  const double phi = p.latitude * kDeg, lambda = p.longitude * kDeg;
  const double n = kA / std::sqrt(1.0 - kE2 * std::sin(phi) * std::sin(phi));
  return Vec3((n + p.altitude) * std::cos(phi) * std::cos(lambda), (n + p.altitude) * std::cos(phi) * std::sin(lambda),
              (n * (1.0 - kE2) + p.altitude) * std::sin(phi));
}

// North-east-down of `p` about `origin`: the ECEF difference in the origin's tangent plane.
Vec3 nedByHand(const GeoPoint& origin, const GeoPoint& p) {
  const Vec3 d = ecef(p) - ecef(origin);
  const double phi = origin.latitude * kDeg, lambda = origin.longitude * kDeg;
  const double east = -std::sin(lambda) * d.x() + std::cos(lambda) * d.y();
  const double north = -std::sin(phi) * std::cos(lambda) * d.x() - std::sin(phi) * std::sin(lambda) * d.y() +
                       std::cos(phi) * d.z();
  const double up = std::cos(phi) * std::cos(lambda) * d.x() + std::cos(phi) * std::sin(lambda) * d.y() + std::sin(phi) * d.z();
  return Vec3(north, east, -up);
}

}  // namespace

// The lengths of one degree of latitude and of longitude on WGS 84, as tabulated (for example in
// the "Latitude" article of Wikipedia, from the meridian and parallel radii of curvature), in
// metres to the metre: a step of 0.01 degree either side of the origin, times 50, is one degree.
TEST(Geodesy, OneDegreeIsThePublishedLengthNorthAndEast) {
  struct Row {
    double latitude, northPerDegree, eastPerDegree;
  };
  for (const Row& row : std::vector<Row>{{0, 110574, 111320}, {15, 110649, 107550}, {30, 110852, 96486},
                                         {45, 111132, 78847}, {60, 111412, 55800}, {75, 111618, 28902}}) {
    const LocalFrame frame(GeoPoint{row.latitude, 10.0, 0.0});
    const Vec3 north = frame.toLocal(GeoPoint{row.latitude + 0.01, 10.0, 0.0}) -
                       frame.toLocal(GeoPoint{row.latitude - 0.01, 10.0, 0.0});
    const Vec3 east = frame.toLocal(GeoPoint{row.latitude, 10.01, 0.0}) - frame.toLocal(GeoPoint{row.latitude, 9.99, 0.0});
    EXPECT_NEAR(north.x() * 50.0, row.northPerDegree, 1.0) << row.latitude;
    EXPECT_NEAR(north.y(), 0.0, 1e-6) << row.latitude;
    EXPECT_NEAR(east.y() * 50.0, row.eastPerDegree, 1.0) << row.latitude;
    EXPECT_NEAR(east.x(), 0.0, 0.01) << row.latitude;  // the parallel curves away from the tangent plane
  }
}

// x north, y east, z down: a point above the origin is at negative z, one west at negative y.
TEST(Geodesy, AxesAreNorthEastDown) {
  const LocalFrame frame(GeoPoint{47.3977419, 8.545594, 487.989});
  EXPECT_TRUE(frame.toLocal(frame.origin()).isZero(1e-9));
  const Vec3 up = frame.toLocal(GeoPoint{47.3977419, 8.545594, 497.989});
  EXPECT_NEAR(up.z(), -10.0, 1e-6);
  EXPECT_NEAR(up.head<2>().norm(), 0.0, 1e-6);
  const Vec3 west = frame.toLocal(GeoPoint{47.3977419, 8.5446, 487.989});
  EXPECT_LT(west.y(), -70.0);
  const Vec3 south = frame.toLocal(GeoPoint{47.3967, 8.545594, 487.989});
  EXPECT_LT(south.x(), -100.0);
}

// Against the closed form of the WGS 84 definition, out to tens of kilometres, south of the
// equator and across the antimeridian (where longitudes jump from 180 to -180).
TEST(Geodesy, MatchesTheClosedFormTangentPlane) {
  struct Case {
    GeoPoint origin, point;
  };
  const std::vector<Case> cases = {
      {{47.3977419, 8.545594, 487.989}, {47.4102, 8.5631, 612.5}},   // Zurich, 2 km away, 125 m up
      {{47.3977419, 8.545594, 487.989}, {47.58, 8.91, 400.0}},       // 34 km away
      {{-33.8688, 151.2093, 20.0}, {-33.85, 151.25, 95.0}},          // Sydney
      {{0.0, 179.999, 0.0}, {0.001, -179.999, 5.0}},                 // across the antimeridian
      {{78.2232, 15.6267, 10.0}, {78.25, 15.5, 300.0}},              // Svalbard
  };
  for (const Case& c : cases) {
    const LocalFrame frame(c.origin);
    const Vec3 expected = nedByHand(c.origin, c.point);
    const Vec3 local = frame.toLocal(c.point);
    EXPECT_LT((local - expected).norm(), 1e-6) << c.point.latitude << "," << c.point.longitude << ": " << local.transpose()
                                               << " vs " << expected.transpose();
  }
  // The antimeridian case is 222 m east, not 40 000 km west.
  const Vec3 across = LocalFrame(cases[3].origin).toLocal(cases[3].point);
  EXPECT_NEAR(across.y(), 222.6, 0.1);
}

TEST(Geodesy, BackAndForthIsTheSamePlace) {
  const LocalFrame frame(GeoPoint{47.3977419, 8.545594, 487.989});
  for (const Vec3& ned : {Vec3(0, 0, 0), Vec3(12.5, -3.25, -2.0), Vec3(-1500, 2200, -120), Vec3(30000, -25000, 50)}) {
    const GeoPoint p = frame.toGeo(ned);
    EXPECT_LT((frame.toLocal(p) - ned).norm(), 1e-6) << ned.transpose();
  }
  const GeoPoint p{47.41, 8.55, 500.0};
  const GeoPoint back = frame.toGeo(frame.toLocal(p));
  EXPECT_NEAR(back.latitude, p.latitude, 1e-10);
  EXPECT_NEAR(back.longitude, p.longitude, 1e-10);
  EXPECT_NEAR(back.altitude, p.altitude, 1e-6);
}

// A footprint's corners are read at one altitude (the importer drops the local height), so the
// exporter must write them where that reading gives its north and east back: 100 km out, the
// tangent plane's own point is 0.8 km above the level and reads back metres off.
TEST(Geodesy, AFootprintCornerComesBackWhereItWasAtItsAltitude) {
  const GeoPoint origin{47.3977419, 7.545594, 488.0};
  const LocalFrame frame(origin);
  for (const Eigen::Vector2d& ne : {Eigen::Vector2d(12.5, -3.25), Eigen::Vector2d(-1500, 2200), Eigen::Vector2d(-111000, 75000),
                                   Eigen::Vector2d(44000, 90000)}) {
    GeoPoint g = frame.toGeoAtAltitude(ne, origin.altitude);
    EXPECT_EQ(g.altitude, origin.altitude);
    EXPECT_LT((frame.toLocal(g).head<2>() - ne).norm(), 1e-6) << ne.transpose();
    if (ne.norm() > 1e5) {
      g = frame.toGeo(Vec3(ne.x(), ne.y(), 0.0));
      g.altitude = origin.altitude;
      EXPECT_GT((frame.toLocal(g).head<2>() - ne).norm(), 1.0) << "the plane's point reads back elsewhere";
    }
  }
}

TEST(Geodesy, ProblemsNameTheCoordinateAndItsRange) {
  EXPECT_EQ(geoPointProblem(GeoPoint{47.4, 8.5, 488}), "");
  EXPECT_EQ(geoPointProblem(GeoPoint{-90, 180, -100000}), "");
  EXPECT_EQ(geoPointProblem(GeoPoint{91, 8, 400}), "latitude: must be in [-90, 90] (got 91)");
  EXPECT_EQ(geoPointProblem(GeoPoint{47, -180.5, 400}), "longitude: must be in [-180, 180] (got -180.5)");
  EXPECT_EQ(geoPointProblem(GeoPoint{47, 8, 1.5e5}), "altitude: must be in [-1e+05, 1e+05] (got 150000)");
  EXPECT_NE(geoPointProblem(GeoPoint{std::nan(""), 8, 0}).find("latitude"), std::string::npos);
}
