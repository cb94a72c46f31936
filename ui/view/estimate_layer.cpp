#include "estimate_layer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>
#include <osg/Material>
#include <osg/Shape>
#include <osg/ShapeDrawable>

#include "core/plant/shapes.hpp"
#include "ui/display_frame.hpp"
#include "ui/view/scene_content.hpp"
#include "ui/view/scene_style.hpp"

namespace mpcui {

namespace {

// Lit with one flat colour whatever the model's own colours (its ShapeDrawables' colours are
// ignored with the material's colour mode off), blended, writing no depth.
void tinted(osg::StateSet* ss, const osg::Vec4& colour) {
  translucent(ss);
  auto* material = new osg::Material;
  material->setColorMode(osg::Material::OFF);
  material->setDiffuse(osg::Material::FRONT_AND_BACK, colour);
  material->setAmbient(osg::Material::FRONT_AND_BACK, colour * 0.6f);
  material->setAlpha(osg::Material::FRONT_AND_BACK, colour.a());
  ss->setAttributeAndModes(material, osg::StateAttribute::ON | osg::StateAttribute::OVERRIDE);
  ss->setMode(GL_NORMALIZE, osg::StateAttribute::ON);  // scaled, and non-uniformly
}

osg::ref_ptr<osg::Geode> unitShape(osg::Shape* shape) { return shapeGeode(shape, osg::Vec4(1, 1, 1, 1), 0.6f); }

const osg::Vec4 kGhost(0.35f, 0.85f, 1.0f, 0.45f);
const osg::Vec4 kEllipsoid(0.35f, 0.85f, 1.0f, 0.18f);
const osg::Vec4 kShell(1.0f, 0.95f, 0.7f, 0.10f);

}  // namespace

EstimateLayer::EstimateLayer(osg::Node* vehicleModel) {
  root_ = new osg::Group;
  root_->setNodeMask(kMaskDraw);  // never picked: a click goes through to what it covers
  ghost_ = new osg::MatrixTransform;
  ghost_->addChild(vehicleModel);
  tinted(ghost_->getOrCreateStateSet(), kGhost);
  ghost_->setNodeMask(0);
  root_->addChild(ghost_);

  ellipsoid_ = new osg::MatrixTransform;
  ellipsoid_->addChild(unitShape(new osg::Sphere(osg::Vec3(), 1.0f)));
  tinted(ellipsoid_->getOrCreateStateSet(), kEllipsoid);
  ellipsoid_->setNodeMask(0);
  root_->addChild(ellipsoid_);

  shells_ = new osg::Group;
  tinted(shells_->getOrCreateStateSet(), kShell);
  shells_->setNodeMask(0);
  root_->addChild(shells_);
  sphere_ = unitShape(new osg::Sphere(osg::Vec3(), 1.0f));
  cylinder_ = unitShape(new osg::Cylinder(osg::Vec3(), 1.0f, 1.0f));
  box_ = unitShape(new osg::Box(osg::Vec3(), 1.0f));
}

mpc::Mat3 EstimateLayer::ellipsoidAxes(const mpc::Mat3& positionCovariance) {
  const Eigen::SelfAdjointEigenSolver<mpc::Mat3> eigen(0.5 * (positionCovariance + positionCovariance.transpose()));
  // Rounding can leave a tiny negative eigenvalue of a semi-definite covariance: a flat axis.
  const mpc::Vec3 lengths = (eigen.eigenvalues().cwiseMax(0.0) * kChiSquare3Dof95).cwiseSqrt();
  return eigen.eigenvectors() * lengths.asDiagonal();
}

void EstimateLayer::setEstimate(const mpc::VehicleState& truth, const mpc::VehicleState& estimate,
                                const Eigen::Matrix<double, 6, 6>& covariance) {
  // A file written before the estimator reads back an estimate of exactly zero: none to draw.
  const bool unrecorded = estimate.position.isZero(0.0) && estimate.velocity.isZero(0.0) && !truth.position.isZero(0.0);
  const bool same = unrecorded || (estimate.position == truth.position && estimate.attitude == truth.attitude);
  ghost_->setNodeMask(same ? 0 : kMaskDraw);
  if (!same) ghost_->setMatrix(bodyPoseToDisplay(estimate.attitude, estimate.position));
  const mpc::Mat3 position = covariance.topLeftCorner<3, 3>();
  const bool flat = !position.allFinite() || position.diagonal().maxCoeff() <= 0.0;
  ellipsoid_->setNodeMask(flat ? 0 : kMaskDraw);
  if (!flat) ellipsoid_->setMatrix(bodyPoseToDisplay(ellipsoidAxes(position), estimate.position));
}

void EstimateLayer::setObstacles(const std::vector<mpc::Obstacle>& obstacles, double zTop, double zBottom) {
  obstacles_ = obstacles;
  zTop_ = zTop;
  zBottom_ = zBottom;
  chosen_ = false;
  if (margin_ > 0.0) setMargin(margin_, chosenNear_);
}

void EstimateLayer::setTime(double t) {
  if (t == t_) return;
  t_ = t;
  if (shells_->getNodeMask() != 0) placeShells();
}

void EstimateLayer::setMargin(double margin, const mpc::Vec3& near) {
  const double m = std::isfinite(margin) ? std::max(0.0, margin) : 0.0;
  const bool show = m >= 1e-3 && !obstacles_.empty();
  shells_->setNodeMask(show ? kMaskDraw : 0);
  margin_ = m;
  if (!show) return;
  // The nearest obstacles change slowly: chosen again after half a metre of flight.
  if (!chosen_ || (near - chosenNear_).norm() > 0.5) chooseShells(near);
  placeShells();
}

void EstimateLayer::chooseShells(const mpc::Vec3& near) {
  chosen_ = true;
  chosenNear_ = near;
  std::vector<std::pair<double, size_t>> order;
  order.reserve(obstacles_.size());
  for (size_t i = 0; i < obstacles_.size(); ++i) order.emplace_back(obstacles_[i].at(t_).signedDistance(near), i);
  const size_t n = std::min(order.size(), kMaxShells);
  std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(n), order.end());
  shown_.clear();
  for (size_t k = 0; k < n; ++k) shown_.push_back(order[k].second);
  shells_->removeChildren(0, shells_->getNumChildren());
  nodes_.clear();
  builtMargin_.assign(shown_.size(), std::numeric_limits<double>::quiet_NaN());
  for (size_t i : shown_) {
    osg::ref_ptr<osg::MatrixTransform> node = new osg::MatrixTransform;
    const mpc::ObstacleShape shape = obstacles_[i].shape;
    if (shape != mpc::ObstacleShape::Prism)  // a prism's is built by placeShells, at its margin
      node->addChild(shape == mpc::ObstacleShape::Sphere     ? sphere_.get()
                     : shape == mpc::ObstacleShape::Cylinder ? cylinder_.get()
                                                             : box_.get());
    shells_->addChild(node);
    nodes_.push_back(node);
  }
}

void EstimateLayer::placeShells() {
  const double m = margin_;
  for (size_t k = 0; k < shown_.size(); ++k) {
    const mpc::Obstacle o = obstacles_[shown_[k]].at(t_);
    mpc::Mat3 shape = mpc::Mat3::Identity();
    mpc::Vec3 centre = o.center;
    if (o.shape == mpc::ObstacleShape::Prism) {
      // Rebuilt only when the margin moved by more than a few millimetres: a footprint is not a
      // scaled unit shape, and the chance margin changes every sample by a little.
      // Never below it: a shell inside the margin would show room the controller does not give.
      if (!(m <= builtMargin_[k] && builtMargin_[k] - m <= 5e-3)) {
        nodes_[k]->removeChildren(0, nodes_[k]->getNumChildren());
        nodes_[k]->addChild(prismShell(obstacles_[shown_[k]], m));
        builtMargin_[k] = m;
      }
      // Built at its t = 0 place: moved with it.
      nodes_[k]->setMatrix(osg::Matrixd::translate(toDisplay(o.center) - toDisplay(obstacles_[shown_[k]].center)));
      continue;
    }
    if (o.shape == mpc::ObstacleShape::Sphere) {
      shape *= o.radius + m;
    } else if (o.shape == mpc::ObstacleShape::Cylinder) {
      // Paper z (down) of its ends: its own, grown by the margin, or the view's drawn span.
      const double top = std::isfinite(o.top) ? zFromAltitude(o.top) - m : zTop_;
      const double bottom = std::isfinite(o.bottom) ? zFromAltitude(o.bottom) + m : zBottom_;
      shape = mpc::Vec3(o.radius + m, o.radius + m, std::max(1e-3, bottom - top)).asDiagonal();
      centre.z() = 0.5 * (top + bottom);
    } else {
      shape = Eigen::AngleAxisd(o.yaw, mpc::Vec3::UnitZ()).toRotationMatrix() *
              (o.size + mpc::Vec3::Constant(2.0 * m)).asDiagonal();
    }
    nodes_[k]->setMatrix(bodyPoseToDisplay(shape, centre));
  }
}

std::vector<Eigen::Vector2d> EstimateLayer::grownFootprint(const std::vector<Eigen::Vector2d>& footprint, double margin) {
  const std::vector<Eigen::Vector2d>& p = footprint;
  const double turn = mpc::signedArea(p) < 0.0 ? -1.0 : 1.0;  // clockwise: the outside is on the left
  const size_t n = p.size();
  const auto outward = [&](size_t i) {  // of edge i -> i + 1
    const Eigen::Vector2d d = (p[(i + 1) % n] - p[i]).normalized();
    return Eigen::Vector2d(turn * d.y(), -turn * d.x());
  };
  const auto rotated = [&](const Eigen::Vector2d& v, double angle) {
    const double c = std::cos(turn * angle), s = std::sin(turn * angle);
    return Eigen::Vector2d(c * v.x() - s * v.y(), s * v.x() + c * v.y());
  };
  std::vector<Eigen::Vector2d> out;
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d a = outward((i + n - 1) % n), b = outward(i);
    const double sine = turn * (a.x() * b.y() - a.y() * b.x());
    const double angle = std::atan2(sine, a.dot(b));  // how far the outward normal turns here
    if (angle <= 0.0) {
      // A reflex corner (or none): the two moved edges meet on the bisector, inside the notch.
      out.push_back(p[i] + margin * (a + b) / std::max(1.0 + a.dot(b), 1e-6));
      continue;
    }
    // A convex corner: the Minkowski sum's arc of the margin about it, drawn by tangents (steps of
    // at most kMaxArcStep), so that every point of the outline is at least the margin out and at
    // most margin / cos(step / 2) (0.9 % more at 15 degrees).
    const int steps = std::max(1, static_cast<int>(std::ceil(angle / kMaxArcStep - 1e-9)));
    const double step = angle / steps;
    out.push_back(p[i] + margin * a);
    for (int j = 0; j < steps; ++j) out.push_back(p[i] + margin / std::cos(0.5 * step) * rotated(a, (j + 0.5) * step));
    out.push_back(p[i] + margin * b);
  }
  return out;
}

osg::ref_ptr<osg::Geode> EstimateLayer::prismShell(const mpc::Obstacle& o, double m) const {
  std::vector<osg::Vec2d> outline;  // display x, y
  for (const Eigen::Vector2d& v : grownFootprint(o.vertices, m)) {
    const osg::Vec3d d = toDisplay(mpc::Vec3(o.center.x() + v.x(), o.center.y() + v.y(), 0.0));
    outline.emplace_back(d.x(), d.y());
  }
  // Display heights (altitudes): its ends grown by the margin, or the view's drawn span.
  const double low = std::isfinite(o.bottom) ? o.bottom - m : altitudeFromZ(zBottom_);
  const double high = std::isfinite(o.top) ? o.top + m : altitudeFromZ(zTop_);
  osg::ref_ptr<osg::Geode> geode = new osg::Geode;
  geode->addDrawable(extrusion(outline, low, std::max(high, low + 1e-3), osg::Vec4(1, 1, 1, 1)));
  return geode;
}

}  // namespace mpcui
