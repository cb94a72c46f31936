#include "core/plant/shapes.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace mpc {
namespace {

using Vec2 = Eigen::Vector2d;
constexpr double kInf = std::numeric_limits<double>::infinity();

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// The signed distance of a footprint (d2, gradient g2) extruded between two altitudes: exact for
// the extrusion of any set whose own signed distance d2 is.
double extrude(double d2, const Vec2& g2, double z, double bottom, double top, Vec3* gradient) {
  const double altitude = -z;
  const bool belowIsNearer = bottom - altitude >= altitude - top;
  const double dv = belowIsNearer ? bottom - altitude : altitude - top;
  const double gz = belowIsNearer ? 1.0 : -1.0;  // out through the bottom is down, +z
  if (d2 <= 0.0 && dv <= 0.0) {
    if (gradient) *gradient = d2 >= dv ? Vec3(g2.x(), g2.y(), 0.0) : Vec3(0.0, 0.0, gz);
    return std::max(d2, dv);
  }
  const double a = std::max(d2, 0.0), b = std::max(dv, 0.0), r = std::hypot(a, b);
  if (gradient) *gradient = Vec3(a * g2.x(), a * g2.y(), b * gz) / r;
  return r;
}

Vec2 outwardNormal(const Vec2& a, const Vec2& b, bool counterClockwise) {
  const Vec2 e = (b - a).normalized();
  return counterClockwise ? Vec2(e.y(), -e.x()) : Vec2(-e.y(), e.x());
}

bool segmentsCross(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a), d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
  auto onSegment = [](const Vec2& p, const Vec2& q, const Vec2& r) {
    return std::abs(cross(q - p, r - p)) <= 1e-12 * (q - p).squaredNorm() && (r - p).dot(r - q) <= 0.0;
  };
  return onSegment(a, b, c) || onSegment(a, b, d) || onSegment(c, d, a) || onSegment(c, d, b);
}

bool insideTriangle(const Vec2& p, const Vec2& a, const Vec2& b, const Vec2& c) {
  return cross(b - a, p - a) >= 0.0 && cross(c - b, p - b) >= 0.0 && cross(a - c, p - c) >= 0.0;
}

// Ear clipping of a counter-clockwise simple polygon, as index triples.
std::vector<std::vector<int>> triangulate(const std::vector<Vec2>& P) {
  std::vector<int> rest(P.size());
  for (size_t i = 0; i < P.size(); ++i) rest[i] = static_cast<int>(i);
  std::vector<std::vector<int>> triangles;
  while (rest.size() > 3) {
    const int m = static_cast<int>(rest.size());
    int ear = -1, flattest = 0;
    double flattestCross = kInf;
    for (int k = 0; k < m && ear < 0; ++k) {
      const int a = rest[(k + m - 1) % m], b = rest[k], c = rest[(k + 1) % m];
      const double turn = cross(P[b] - P[a], P[c] - P[b]);
      if (std::abs(turn) < flattestCross) {
        flattestCross = std::abs(turn);
        flattest = k;
      }
      if (turn <= 0.0) continue;
      bool empty = true;
      for (int j : rest)
        if (j != a && j != b && j != c && insideTriangle(P[j], P[a], P[b], P[c])) empty = false;
      if (empty) ear = k;
    }
    // Only a degenerate (collinear) corner can leave no ear: drop the flattest one.
    const int k = ear >= 0 ? ear : flattest;
    const int a = rest[(k + m - 1) % m], b = rest[k], c = rest[(k + 1) % m];
    if (ear >= 0) triangles.push_back({a, b, c});
    rest.erase(rest.begin() + k);
  }
  if (cross(P[rest[1]] - P[rest[0]], P[rest[2]] - P[rest[1]]) > 0.0) triangles.push_back(rest);
  return triangles;
}

bool convexIndices(const std::vector<Vec2>& P, const std::vector<int>& piece) {
  const size_t m = piece.size();
  for (size_t k = 0; k < m; ++k) {
    const Vec2& a = P[piece[(k + m - 1) % m]];
    const Vec2& b = P[piece[k]];
    const Vec2& c = P[piece[(k + 1) % m]];
    if (cross(b - a, c - b) < -1e-12 * (b - a).norm() * (c - b).norm()) return false;
  }
  return true;
}

// Hertel-Mehlhorn: merges two pieces across their shared diagonal whenever the union is convex.
void mergeConvex(const std::vector<Vec2>& P, std::vector<std::vector<int>>& pieces) {
  for (bool merged = true; merged;) {
    merged = false;
    for (size_t p = 0; p < pieces.size() && !merged; ++p) {
      for (size_t q = p + 1; q < pieces.size() && !merged; ++q) {
        const std::vector<int>& A = pieces[p];
        const std::vector<int>& B = pieces[q];
        for (size_t i = 0; i < A.size() && !merged; ++i) {
          const int a = A[i], b = A[(i + 1) % A.size()];
          const auto j = std::find(B.begin(), B.end(), b);
          if (j == B.end() || B[(static_cast<size_t>(j - B.begin()) + 1) % B.size()] != a) continue;
          // A from b round to a, then B's corners strictly between a and b.
          std::vector<int> joined;
          for (size_t k = 0; k < A.size(); ++k) joined.push_back(A[(i + 1 + k) % A.size()]);
          const size_t ja = (static_cast<size_t>(j - B.begin()) + 1) % B.size();
          for (size_t k = 1; k + 1 < B.size(); ++k) joined.push_back(B[(ja + k) % B.size()]);
          if (!convexIndices(P, joined)) continue;
          pieces[p] = std::move(joined);
          pieces.erase(pieces.begin() + static_cast<std::ptrdiff_t>(q));
          merged = true;
        }
      }
    }
  }
}

}  // namespace

double signedArea(const std::vector<Vec2>& polygon) {
  double twice = 0.0;
  for (size_t i = 0; i < polygon.size(); ++i) twice += cross(polygon[i], polygon[(i + 1) % polygon.size()]);
  return 0.5 * twice;
}

bool isConvex(const std::vector<Vec2>& polygon) {
  std::vector<int> all(polygon.size());
  for (size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  return signedArea(polygon) > 0.0 && convexIndices(polygon, all);
}

double polygonExtent(const std::vector<Vec2>& polygon) {
  double extent = 0.0;
  for (const Vec2& v : polygon) extent = std::max(extent, (v - polygon[0]).norm());
  return extent;
}

std::string polygonProblem(const std::vector<Vec2>& polygon) {
  const size_t n = polygon.size();
  if (n < 3) return "need at least 3 vertices (got " + std::to_string(n) + ")";
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 1; j < n; ++j)
      if (polygon[i] == polygon[j]) return "vertices " + std::to_string(i) + " and " + std::to_string(j) + " coincide";
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // adjacent through the closing edge
      if (segmentsCross(polygon[i], polygon[(i + 1) % n], polygon[j], polygon[(j + 1) % n]))
        return "edges " + std::to_string(i) + " and " + std::to_string(j) + " cross";
    }
  const double extent = polygonExtent(polygon);
  if (std::abs(signedArea(polygon)) <= 1e-9 * extent * extent) return "has no area (its vertices are collinear)";
  return "";
}

double polygonSignedDistance(const std::vector<Vec2>& polygon, const Vec2& p, Vec2* gradient) {
  const size_t n = polygon.size();
  double best = kInf;
  Vec2 nearest = polygon[0];
  size_t edge = 0;
  bool inside = false;
  for (size_t i = 0; i < n; ++i) {
    const Vec2& a = polygon[i];
    const Vec2& b = polygon[(i + 1) % n];
    const Vec2 e = b - a;
    const double t = std::clamp((p - a).dot(e) / e.squaredNorm(), 0.0, 1.0);
    const Vec2 q = a + t * e;
    const double d2 = (p - q).squaredNorm();
    if (d2 < best) {
      best = d2;
      nearest = q;
      edge = i;
    }
    if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < a.x() + (p.y() - a.y()) * e.x() / e.y()) inside = !inside;
  }
  const double d = std::sqrt(best);
  if (gradient) {
    const Vec2 away = p - nearest;
    *gradient = d > 1e-12 ? Vec2((inside ? -1.0 : 1.0) * away / d)
                          : outwardNormal(polygon[edge], polygon[(edge + 1) % n], signedArea(polygon) > 0.0);
  }
  return inside ? -d : d;
}

std::vector<Vec2> convexHull(std::vector<Vec2> points) {
  std::sort(points.begin(), points.end(), [](const Vec2& a, const Vec2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  points.erase(std::unique(points.begin(), points.end()), points.end());
  if (points.size() < 3) return points;
  std::vector<Vec2> hull(2 * points.size());
  size_t k = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    while (k >= 2 && cross(hull[k - 1] - hull[k - 2], points[i] - hull[k - 2]) <= 0.0) --k;
    hull[k++] = points[i];
  }
  for (size_t i = points.size() - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && cross(hull[k - 1] - hull[k - 2], points[i] - hull[k - 2]) <= 0.0) --k;
    hull[k++] = points[i];
  }
  hull.resize(k - 1);
  return hull;
}

std::vector<ConvexPart> convexPieces(const std::vector<Vec2>& polygon, double bottom, double top,
                                     const std::vector<char>& external) {
  const int n = static_cast<int>(polygon.size());
  // Counter-clockwise order of the original indices.
  std::vector<int> order(polygon.size());
  const bool reversed = signedArea(polygon) < 0.0;
  for (int i = 0; i < n; ++i) order[i] = reversed ? n - 1 - i : i;
  std::vector<Vec2> P(polygon.size());
  for (int i = 0; i < n; ++i) P[i] = polygon[order[i]];
  auto edgeExternal = [&](int i, int j) {  // original indices
    const bool flagged = external.empty();
    if ((i + 1) % n == j) return flagged || external[i] != 0;
    if ((j + 1) % n == i) return flagged || external[j] != 0;
    return false;  // a diagonal
  };
  std::vector<std::vector<int>> pieces;
  std::vector<int> all(polygon.size());
  for (int i = 0; i < n; ++i) all[i] = i;
  if (convexIndices(P, all)) {
    pieces.push_back(all);
  } else {
    pieces = triangulate(P);
    mergeConvex(P, pieces);
  }
  std::vector<ConvexPart> parts;
  for (const std::vector<int>& piece : pieces) {
    ConvexPart part;
    part.bottom = bottom;
    part.top = top;
    for (size_t k = 0; k < piece.size(); ++k) {
      part.vertices.push_back(P[piece[k]]);
      part.external.push_back(edgeExternal(order[piece[k]], order[piece[(k + 1) % piece.size()]]) ? 1 : 0);
    }
    parts.push_back(std::move(part));
  }
  return parts;
}

namespace {

// A disc's or a polygon's signed distance at p2, extruded between two altitudes.
double extrudedFootprint(bool disc, const Vec2& centre, double radius, const std::vector<Vec2>& polygon, const Vec2& p2,
                         double z, double bottom, double top, Vec3* gradient) {
  Vec2 g2 = Vec2::UnitX();
  double d2 = 0.0;
  if (disc) {
    const Vec2 v = p2 - centre;
    const double r = v.norm();
    if (r > 1e-12) g2 = v / r;
    d2 = r - radius;
  } else {
    d2 = polygonSignedDistance(polygon, p2, &g2);
  }
  Vec3 g;
  const double d = extrude(d2, g2, z, bottom, top, &g);
  if (gradient) *gradient = g;
  return d;
}

}  // namespace

double ConvexPart::signedDistance(const Vec3& p, Vec3* gradient) const {
  return extrudedFootprint(disc, centre, radius, vertices, p.head<2>(), p.z(), bottom, top, gradient);
}

double extrusionSignedDistance(const Obstacle& o, const Vec3& p, Vec3* gradient) {
  // The footprint's own corners against p relative to the centre: no copy (this is the plant's
  // clearance, evaluated many times per sub-step).
  const bool disc = o.shape == ObstacleShape::Cylinder;
  const Vec2 p2 = disc ? Vec2(p.head<2>()) : Vec2(p.head<2>() - o.center.head<2>());
  return extrudedFootprint(disc, o.center.head<2>(), o.radius, o.vertices, p2, p.z(), o.bottom, o.top, gradient);
}

std::vector<SupportPlane> ConvexPart::faces() const {
  std::vector<SupportPlane> out;
  if (!disc) {
    const bool anyExternal = std::find(external.begin(), external.end(), 1) != external.end();
    for (size_t i = 0; i < vertices.size(); ++i) {
      if (anyExternal && !external[i]) continue;
      const Vec2 n = outwardNormal(vertices[i], vertices[(i + 1) % vertices.size()], true);
      out.push_back({Vec3(n.x(), n.y(), 0.0), Vec3(vertices[i].x(), vertices[i].y(), 0.0)});
    }
  }
  if (std::isfinite(bottom)) out.push_back({Vec3::UnitZ(), Vec3(0.0, 0.0, -bottom)});
  if (std::isfinite(top)) out.push_back({-Vec3::UnitZ(), Vec3(0.0, 0.0, -top)});
  return out;
}

SupportPlane ConvexPart::sidePlane(const Vec3& p) const {
  const Vec2 v = p.head<2>() - centre;
  const double r = v.norm();
  const Vec2 n = r > 1e-12 ? Vec2(v / r) : Vec2::UnitX();
  const Vec2 a = centre + radius * n;
  return {Vec3(n.x(), n.y(), 0.0), Vec3(a.x(), a.y(), p.z())};
}

SupportPlane ConvexPart::support(const Vec3& p) const {
  Vec3 g;
  const double d = signedDistance(p, &g);
  if (d > 0.0) return {g, p - d * g};
  double best = -kInf;
  Vec3 normal = Vec3::UnitX();
  auto consider = [&](double value, const Vec3& n) {
    if (value > best) {
      best = value;
      normal = n;
    }
  };
  if (disc) {
    const SupportPlane side = sidePlane(p);
    consider(side.value(p), side.normal);
  }
  for (const SupportPlane& face : faces()) consider(face.value(p), face.normal);
  return {normal, p - best * normal};
}

ConvexPart extrusion(const Obstacle& o) {
  ConvexPart whole;
  whole.bottom = o.bottom;
  whole.top = o.top;
  if (o.shape == ObstacleShape::Cylinder) {
    whole.disc = true;
    whole.centre = o.center.head<2>();
    whole.radius = o.radius;
  } else {
    whole.vertices = o.vertices;
    for (Vec2& v : whole.vertices) v += o.center.head<2>();
  }
  return whole;
}

std::vector<ConvexPart> convexParts(const Obstacle& o) {
  if (o.shape == ObstacleShape::Box) {
    const Eigen::Rotation2Dd R(o.yaw);
    const Vec2 h = 0.5 * o.size.head<2>();
    ConvexPart part;
    for (const Vec2& corner : {Vec2(h.x(), h.y()), Vec2(-h.x(), h.y()), Vec2(-h.x(), -h.y()), Vec2(h.x(), -h.y())})
      part.vertices.push_back(o.center.head<2>() + R * corner);
    part.external.assign(4, 1);
    part.bottom = -(o.center.z() + 0.5 * o.size.z());
    part.top = -(o.center.z() - 0.5 * o.size.z());
    return {part};
  }
  if (o.shape == ObstacleShape::Prism) {
    std::vector<Vec2> footprint = o.vertices;
    for (Vec2& v : footprint) v += o.center.head<2>();
    return convexPieces(footprint, o.bottom, o.top);
  }
  if (o.shape == ObstacleShape::Cylinder) {
    ConvexPart part;
    part.disc = true;
    part.centre = o.center.head<2>();
    part.radius = o.radius;
    part.bottom = o.bottom;
    part.top = o.top;
    return {part};
  }
  return {};  // a sphere is a quadric
}

FenceConstraints fenceConstraints(const std::vector<Vec2>& polygon) {
  FenceConstraints out;
  std::vector<Vec2> P = polygon;
  if (signedArea(P) < 0.0) std::reverse(P.begin(), P.end());
  const std::vector<Vec2> hull = convexHull(P);
  const size_t n = P.size(), h = hull.size();
  for (size_t k = 0; k < h; ++k) {
    const Vec2& a = hull[k];
    const Vec2 inward = -outwardNormal(a, hull[(k + 1) % h], true);
    out.planes.push_back({Vec3(inward.x(), inward.y(), 0.0), Vec3(a.x(), a.y(), 0.0)});
  }
  // A pocket: the fence's chain between two consecutive hull corners that are not neighbours,
  // closed by the hull edge (internal: the hull's plane keeps the vehicle on its side).
  std::vector<size_t> at(h);
  for (size_t k = 0; k < h; ++k) at[k] = static_cast<size_t>(std::find(P.begin(), P.end(), hull[k]) - P.begin());
  for (size_t k = 0; k < h; ++k) {
    const size_t i = at[k], j = at[(k + 1) % h];
    if ((i + 1) % n == j) continue;
    std::vector<Vec2> pocket;
    for (size_t m = i;; m = (m + 1) % n) {
      pocket.push_back(P[m]);
      if (m == j) break;
    }
    const double extent = polygonExtent(pocket);
    if (std::abs(signedArea(pocket)) <= 1e-9 * extent * extent) continue;  // corners on the hull edge
    std::vector<char> external(pocket.size(), 1);
    external.back() = 0;
    for (ConvexPart& part : convexPieces(pocket, -kInf, kInf, external)) out.pockets.push_back(std::move(part));
  }
  return out;
}

}  // namespace mpc
