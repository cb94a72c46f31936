#pragma once
// What the controllers flew on, drawn beside the truth (docs/operator-estimation.md): the state
// estimate as a translucent ghost of the vehicle (the same model node, tinted) with its 95 %
// position ellipsoid, and every obstacle grown by the margin the controller kept from it that
// sample as a faint shell. Fed a sample at a time (live and replay alike); it moves transforms
// only, so a frame costs the same whatever the run.
#include <vector>

#include <osg/Group>
#include <osg/MatrixTransform>
#include <osg/ref_ptr>

#include "core/plant/obstacle.hpp"
#include "core/plant/vehicle.hpp"

namespace mpcui {

class EstimateLayer {
 public:
  // `vehicleModel`: the vehicle's model node (shared, not copied: the ghost is the same model).
  explicit EstimateLayer(osg::Node* vehicleModel);

  osg::Group* root() const { return root_.get(); }

  // The estimate and its [position; velocity] covariance (paper frame). The ghost is hidden while
  // the estimate is the truth (ideal sensors), the ellipsoid while the covariance is zero (ideal
  // sensors, or a run read from a file, which does not carry it).
  void setEstimate(const mpc::VehicleState& truth, const mpc::VehicleState& estimate,
                   const Eigen::Matrix<double, 6, 6>& covariance);
  // The obstacles as the view draws them: infinite cylinders from paper z `zTop` to `zBottom`.
  void setObstacles(const std::vector<mpc::Obstacle>& obstacles, double zTop, double zBottom);
  // Moving obstacles' shells follow them (mpc::Obstacle::at).
  void setTime(double t);
  // Metres the controller keeps from every obstacle's surface (the safety margin plus the chance
  // margin of the sample); the shells are hidden under a millimetre.
  void setMargin(double margin, const mpc::Vec3& near);

  // The semi-axes (columns, paper frame) of the 95 % confidence ellipsoid of a 3-D Gaussian of
  // covariance `positionCovariance`: eigenvectors times sqrt(chi-square(3 dof) 95 % quantile *
  // eigenvalue).
  static mpc::Mat3 ellipsoidAxes(const mpc::Mat3& positionCovariance);
  static constexpr double kChiSquare3Dof95 = 7.815;

  // A footprint grown outwards by `margin` (paper x, y; either orientation): its Minkowski sum with
  // a disc of the margin, which is what the controller keeps clear (a signed distance >= margin).
  // Each edge moved out by the margin; at a convex corner the sum's arc, drawn by tangent
  // segments of at most kMaxArcStep (so the outline is never inside the arc, and at most 0.9 %
  // of the margin beyond it); a reflex corner moves into its notch along the bisector (exact while
  // the notch is wider than twice the margin, as it is for margins of centimetres).
  static constexpr double kMaxArcStep = 0.2617993877991494;  // 15 degrees
  static std::vector<Eigen::Vector2d> grownFootprint(const std::vector<Eigen::Vector2d>& footprint, double margin);

  // At most this many shells, the obstacles nearest the vehicle: a shell is a draw call.
  static constexpr size_t kMaxShells = 64;

  const osg::MatrixTransform* ghost() const { return ghost_.get(); }
  const osg::MatrixTransform* ellipsoid() const { return ellipsoid_.get(); }
  // The shells drawn (children of a group; none while hidden).
  const osg::Group* shells() const { return shells_.get(); }
  size_t shellCount() const { return shown_.size(); }
  double margin() const { return margin_; }

 private:
  void chooseShells(const mpc::Vec3& near);
  void placeShells();
  // Obstacle i's prism shell at margin m: its grown footprint between its ends grown by m.
  osg::ref_ptr<osg::Geode> prismShell(const mpc::Obstacle& o, double m) const;

  osg::ref_ptr<osg::Group> root_, shells_;
  osg::ref_ptr<osg::MatrixTransform> ghost_, ellipsoid_;
  osg::ref_ptr<osg::Geode> sphere_, cylinder_, box_;
  std::vector<mpc::Obstacle> obstacles_;
  std::vector<size_t> shown_;  // obstacle indices with a shell
  std::vector<osg::ref_ptr<osg::MatrixTransform>> nodes_;
  std::vector<double> builtMargin_;  // per shell: the margin a prism's was built at (NaN: none yet)
  double zTop_ = 0.0, zBottom_ = 0.0, t_ = 0.0, margin_ = 0.0;
  mpc::Vec3 chosenNear_ = mpc::Vec3::Constant(1e300);
  bool chosen_ = false;
};

}  // namespace mpcui
