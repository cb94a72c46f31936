// SceneView's picking: rays from the widget's pixels through the camera, onto the edit planes
// and into the scene.
#include <algorithm>
#include <cmath>

#include <osgUtil/LineSegmentIntersector>
#include <osgViewer/Viewer>

#include "ui/display_frame.hpp"
#include "ui/model/scenario_document.hpp"
#include "ui/view/fence_layer.hpp"
#include "ui/view/motion_layer.hpp"
#include "ui/view/scene_view.hpp"
#include "ui/view/sketch_layer.hpp"

namespace mpcui {

// ---------------------------------------------------------------------------------------------
// Picking

osg::Matrixd SceneView::windowMatrix() const {
  const osg::Camera* camera = viewer_->getCamera();
  osg::Matrixd m = camera->getViewMatrix() * camera->getProjectionMatrix();
  if (camera->getViewport()) m = m * camera->getViewport()->computeWindowMatrix();
  return m;
}

// Device pixels with OSG's window convention (origin bottom-left, y up).
osg::Vec3d SceneView::devicePoint(const QPointF& pos) const {
  const double dpr = devicePixelRatioF();
  const double heightPx = viewer_->getCamera()->getViewport() ? viewer_->getCamera()->getViewport()->height()
                                                             : height() * dpr;
  return osg::Vec3d(pos.x() * dpr, heightPx - pos.y() * dpr, 0.0);
}

bool SceneView::rayAt(const QPointF& pos, osg::Vec3d* nearPoint, osg::Vec3d* farPoint) const {
  syncCameraMatrices();
  osg::Matrixd inverse;
  if (!inverse.invert(windowMatrix())) return false;
  const osg::Vec3d d = devicePoint(pos);
  *nearPoint = osg::Vec3d(d.x(), d.y(), 0.0) * inverse;
  *farPoint = osg::Vec3d(d.x(), d.y(), 1.0) * inverse;
  return true;
}

std::optional<mpc::Vec3> SceneView::pickOnHorizontalPlane(const QPointF& pos, double z) const {
  osg::Vec3d n, f;
  if (!rayAt(pos, &n, &f)) return std::nullopt;
  const double planeZ = toDisplay(mpc::Vec3(0, 0, z)).z();
  const osg::Vec3d dir = f - n;
  if (std::abs(dir.z()) < 1e-12) return std::nullopt;  // ray parallel to the plane
  const double t = (planeZ - n.z()) / dir.z();
  if (t < 0.0) return std::nullopt;  // plane behind the eye
  mpc::Vec3 p = fromDisplay(n + dir * t);
  p.z() = z;  // exact, not rounded through the matrices
  return p;
}

std::optional<mpc::Vec3> SceneView::pickOnVerticalPlane(const QPointF& pos, const mpc::Vec3& through) const {
  osg::Vec3d n, f;
  if (!rayAt(pos, &n, &f)) return std::nullopt;
  osg::Vec3d eye, center, up;
  viewer_->getCamera()->getViewMatrixAsLookAt(eye, center, up);
  osg::Vec3d normal = center - eye;
  normal.z() = 0.0;  // vertical plane facing the camera
  if (normal.length2() < 1e-12) return std::nullopt;  // looking straight down: no altitude drag
  normal.normalize();
  const osg::Vec3d p0 = toDisplay(through);
  const osg::Vec3d dir = f - n;
  const double denom = dir * normal;
  if (std::abs(denom) < 1e-12) return std::nullopt;
  const double t = ((p0 - n) * normal) / denom;
  if (t < 0.0) return std::nullopt;
  return fromDisplay(n + dir * t);
}

PickTarget SceneView::pickObject(const QPointF& pos, bool waypointsOnly) const {
  syncCameraMatrices();
  // The selected prism's or fence's corners first: small handles on its outline, meant when within reach.
  if (!waypointsOnly) {
    constexpr double kCornerGrabPx = 8.0;
    double best = kCornerGrabPx;
    PickTarget corner;
    const std::vector<mpc::Vec3>& corners = content_->sketch().corners();
    for (size_t k = 0; k < corners.size(); ++k) {
      const std::optional<QPointF> at = project(corners[k]);
      const double distance = at ? std::hypot(at->x() - pos.x(), at->y() - pos.y()) : best + 1.0;
      if (distance > best) continue;
      best = distance;
      corner = content_->sketch().cornerTarget(k);
    }
    if (corner.kind != PickTarget::Kind::None) return corner;
  }
  // Velocity handles (points of a fixed size on screen) first: within kGrabPx of one, it was
  // meant, even over its own obstacle's body. Except the knob of a still obstacle seen over that
  // obstacle (a sphere from above): there a press means the body, which is what it always meant.
  if (!waypointsOnly) {
    constexpr double kGrabPx = 9.0;
    double best = kGrabPx;
    PickTarget velocity;
    for (const MotionLayer::Handle& h : content_->motion().handles()) {
      const std::optional<QPointF> at = project(h.position);
      if (!at) continue;
      const double distance = std::hypot(at->x() - pos.x(), at->y() - pos.y());
      if (distance <= best) {
        best = distance;
        velocity = PickTarget{PickTarget::Kind::Velocity, h.obstacle};
      }
    }
    if (velocity.kind != PickTarget::Kind::None) {
      const auto i = static_cast<size_t>(velocity.index);
      const bool still = i < document_->scenario().obstacles.size() && !document_->scenario().obstacles[i].moves();
      osg::Vec3d n, f;
      if (!still || !rayAt(pos, &n, &f) || content_->pickObstacle(n, f) != velocity.index) return velocity;
    }
  }
  const osg::Vec3d d = devicePoint(pos);
  // Handles are small: if one is hit, it was meant, whatever lies in front of it.
  osgUtil::LineSegmentIntersector::Intersections hits;
  if (viewer_->computeIntersections(viewer_->getCamera(), osgUtil::Intersector::WINDOW, d.x(), d.y(), hits, kMaskPick))
    for (const auto& hit : hits)
      if (const PickTarget t = SceneContent::targetOf(hit.nodePath); t.kind == PickTarget::Kind::Waypoint) return t;
  if (waypointsOnly) return {};
  osg::Vec3d n, f;
  if (!rayAt(pos, &n, &f)) return {};
  const int obstacle = content_->pickObstacle(n, f);
  if (obstacle >= 0) return PickTarget{PickTarget::Kind::Obstacle, obstacle};
  // Fences last: their walls are see-through, what stands behind one is what a click there means.
  const int fence = pickFence(pos, fromDisplay(n), fromDisplay(f));
  return fence >= 0 ? PickTarget{PickTarget::Kind::Fence, fence} : PickTarget{};
}

int SceneView::pickFence(const QPointF& pos, const mpc::Vec3& from, const mpc::Vec3& to) const {
  const std::vector<mpc::Boundary>& fences = content_->fences();
  if (const int wall = fenceAlongRay(fences, content_->fenceLowZ(), content_->fenceHighZ(), from, to); wall >= 0)
    return wall;
  // Seen edge-on (the Top view) a wall is its outline: within a few pixels of it, at its foot or at
  // the edit plane, the fence was meant.
  constexpr double kOutlineGrabPx = 6.0;
  double best = kOutlineGrabPx;
  int hit = -1;
  const Eigen::Vector2d p(pos.x(), pos.y());
  for (size_t i = 0; i < fences.size(); ++i) {
    const std::vector<Eigen::Vector2d>& v = fences[i].vertices;
    for (size_t k = 0; k < v.size(); ++k)
      for (const double z : {content_->fenceLowZ(), editPlaneZ_}) {
        const std::optional<QPointF> a = project(mpc::Vec3(v[k].x(), v[k].y(), z));
        const std::optional<QPointF> b = project(mpc::Vec3(v[(k + 1) % v.size()].x(), v[(k + 1) % v.size()].y(), z));
        if (!a || !b) continue;
        const Eigen::Vector2d pa(a->x(), a->y()), e = Eigen::Vector2d(b->x(), b->y()) - pa;
        const double s = e.squaredNorm() > 0.0 ? std::clamp((p - pa).dot(e) / e.squaredNorm(), 0.0, 1.0) : 0.0;
        const double distance = (pa + s * e - p).norm();
        if (distance > best) continue;
        best = distance;
        hit = static_cast<int>(i);
      }
  }
  return hit;
}

std::optional<QPointF> SceneView::project(const mpc::Vec3& p) const {
  syncCameraMatrices();
  const osg::Camera* camera = viewer_->getCamera();
  const osg::Vec4d clip = osg::Vec4d(toDisplay(p), 1.0) * (camera->getViewMatrix() * camera->getProjectionMatrix());
  if (clip.w() <= 0.0) return std::nullopt;
  const osg::Vec3d w = toDisplay(p) * windowMatrix();
  const double dpr = devicePixelRatioF();
  const double heightPx = camera->getViewport() ? camera->getViewport()->height() : height() * dpr;
  return QPointF(w.x() / dpr, (heightPx - w.y()) / dpr);
}

}  // namespace mpcui
