#pragma once
// The scene graph of the planner view and the code that builds and updates it. Owned and touched
// only by the GUI thread (SceneView); it takes core data, maps it with display_frame.hpp, and
// never reads the simulation itself.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <osg/Camera>
#include <osg/Geometry>
#include <osg/Group>
#include <osg/MatrixTransform>
#include <osg/ref_ptr>
#include <osgText/Text>

#include "core/plant/environment.hpp"
#include "core/plant/obstacle.hpp"
#include "core/control/reference.hpp"
#include "core/io/scenario.hpp"
#include "core/plant/vehicle.hpp"

namespace mpcui {

class EnvelopeLayer;
class EstimateLayer;
class MotionLayer;
class ObstacleLayer;
class SketchLayer;

// Node masks: the camera draws everything; the pick visitor only enters kMaskPick nodes.
constexpr unsigned kMaskDraw = 0x1;
constexpr unsigned kMaskPick = 0x2;

// Colours (RGBA, 0..1), shared with the tests that look for them in the rendered image.
namespace colours {
osg::Vec4 background();
osg::Vec4 path();
osg::Vec4 handle();
osg::Vec4 handleSelected();
osg::Vec4 obstacle(int index);  // a palette that avoids the path's, trail's and plan's hues
osg::Vec4 selection();
osg::Vec4 trail();
osg::Vec4 trailInside();
osg::Vec4 prediction();
osg::Vec4 detection();
}  // namespace colours

struct TrailPoint {
  mpc::Vec3 position;
  bool inside = false;  // flown inside an obstacle
};

// A kept run drawn beside the live one (comparison).
struct OverlayPath {
  osg::Vec4 colour;
  std::vector<mpc::Vec3> points;
  std::vector<bool> inside;         // per point (or empty): inside an obstacle, drawn red like the live trail
  std::optional<mpc::Vec3> marker;  // where that run was at the replay cursor's time
};

struct PickTarget {
  // Velocity: obstacle `index`'s arrow handle; Corner: corner `corner` of prism `index`; Fence:
  // inclusion fence `index` (its wall or outline); FenceCorner: corner `corner` of fence `index`.
  enum class Kind { None, Waypoint, Obstacle, Velocity, Corner, Fence, FenceCorner };
  Kind kind = Kind::None;
  int index = -1;
  int corner = -1;
  bool isCorner() const { return kind == Kind::Corner || kind == Kind::FenceCorner; }
};

class SceneContent {
 public:
  SceneContent();
  ~SceneContent();

  osg::Group* root() const { return root_.get(); }

  // Ground grid at the edit plane (paper z); covers `lo`..`hi` in x and y plus a margin.
  void setGrid(double planeZ, const mpc::Vec3& lo, const mpc::Vec3& hi);
  double gridPlaneZ() const { return gridPlaneZ_; }
  void setReference(const mpc::ReferenceSpec& reference, int selectedWaypoint);
  void setObstacles(const std::vector<mpc::Obstacle>& obstacles, int selected, const std::vector<bool>& detected);
  // The mean wind's arrow (with its label) at the start of the path, when there is wind.
  void setWind(const mpc::WindParams& wind);
  // Draws moving obstacles and their arrows where they are at time t of the run shown (live or
  // replayed); 0 while editing or after a reset. Moves transforms only (obstacle_layer.hpp).
  void setObstacleTime(double t);
  // Velocity arrows and their handles (motion_layer.hpp).
  const MotionLayer& motion() const { return *motion_; }
  // The last Monte Carlo study's paths (envelope_layer.hpp).
  EnvelopeLayer& envelope() { return *envelope_; }
  const EnvelopeLayer& envelope() const { return *envelope_; }
  // The estimate's ghost, ellipsoid and the obstacles' margin shells (estimate_layer.hpp).
  EstimateLayer& estimate() { return *estimate_; }
  const EstimateLayer& estimate() const { return *estimate_; }
  // The polygon tools' footprint being drawn and the selected prism's corners (sketch_layer.hpp).
  SketchLayer& sketch() { return *sketch_; }
  const SketchLayer& sketch() const { return *sketch_; }
  float devicePixelRatio() const { return static_cast<float>(dpr_); }
  // Paper z of the top of the drawn cylinders (smaller is higher).
  double drawnTop() const;
  // Inclusion geofences, drawn as translucent walls from the ground (altitude, +-inf: none) to
  // the ceiling (fence_layer.hpp).
  // Fence `selected` (-1: none) is outlined in the selection's colour.
  void setBoundaries(const std::vector<mpc::Boundary>& boundaries, double ground, double ceiling, int selected);
  // The fences as drawn: their walls span paper z fenceHighZ() (top) to fenceLowZ() (foot).
  const std::vector<mpc::Boundary>& fences() const { return fenceData_; }
  double fenceLowZ() const { return fenceLowZ_; }
  double fenceHighZ() const { return fenceHighZ_; }
  static constexpr double kFenceAbove = 4.0;  // m: the walls' top above the content without a ceiling
  void setVehicle(const mpc::VehicleState& state);
  void setTrail(const std::vector<TrailPoint>& points, const std::optional<mpc::Vec3>& current);
  void setPrediction(const mpc::Vec3& from, const std::vector<mpc::Vec3>& path);
  void setDetectionRange(double range, const mpc::Vec3& center);
  void setOverlays(const std::vector<OverlayPath>& overlays);
  osg::Group* overlaysNode() const { return overlays_.get(); }
  // The selected obstacle's drop line to the edit plane and its shadow there (empty without one).
  osg::Group* selectionDropNode() const { return selectionDrop_.get(); }
  // Label sizes are in device pixels: scaled by this (HiDPI).
  void setDevicePixelRatio(double devicePixelRatio);

  // Keeps waypoint handles about `radiusPx` device pixels wide whatever the zoom, so that they
  // stay grabbable, and the vehicle at least five of them; called before every frame with the
  // main camera.
  void updateHandleScale(const osg::Camera& camera, double radiusPx);

  osg::MatrixTransform* vehicleNode() const { return vehicle_.get(); }
  osg::Geometry* predictionGeometry() const { return prediction_.get(); }
  // The handle of waypoint i, or of obstacle i (for tests and picking).
  osg::Node* waypointNode(int i) const;
  osg::Node* obstacleNode(int i) const;

  // The obstacle a ray between two display-frame points meets first as drawn, or -1.
  int pickObstacle(const osg::Vec3d& from, const osg::Vec3d& to) const;
  // What a node path from an intersector belongs to.
  static PickTarget targetOf(const osg::NodePath& path);

 private:
  void buildAxes();
  void buildVehicle();
  void rebuildObstacleGeometry();
  void rebuildSelectionDrop();
  void rebuildMotion();
  // Device pixels for a size given in logical pixels (line widths, point sizes).
  float px(double logical) const { return static_cast<float>(logical * dpr_); }

  osg::ref_ptr<osg::Group> root_;
  osg::ref_ptr<osg::Group> grid_;
  osg::ref_ptr<osg::Group> axes_;
  osg::ref_ptr<osg::Group> reference_;
  std::unique_ptr<ObstacleLayer> obstacles_;
  std::unique_ptr<MotionLayer> motion_;
  std::unique_ptr<EnvelopeLayer> envelope_;
  std::unique_ptr<EstimateLayer> estimate_;
  std::unique_ptr<SketchLayer> sketch_;
  mpc::WindParams wind_;
  osg::ref_ptr<osg::Group> boundaries_;
  osg::ref_ptr<osg::MatrixTransform> vehicle_;
  osg::ref_ptr<osg::MatrixTransform> vehicleSize_;  // the model's on-screen minimum size
  osg::ref_ptr<osg::Geometry> vehicleMarker_;
  osg::ref_ptr<osg::Geometry> trail_;
  osg::ref_ptr<osg::Geometry> prediction_;
  osg::ref_ptr<osg::MatrixTransform> detection_;
  osg::ref_ptr<osg::Group> overlays_;
  osg::ref_ptr<osg::Group> selectionDrop_;
  std::vector<OverlayPath> overlayData_;
  std::vector<osg::ref_ptr<osg::MatrixTransform>> handles_;
  std::vector<mpc::Vec3> handlePositions_;

  double gridPlaneZ_ = 2.0;
  mpc::Vec3 contentLo_ = mpc::Vec3::Zero(), contentHi_ = mpc::Vec3::Zero();
  std::vector<mpc::Obstacle> obstacleData_;
  int selectedObstacle_ = -1;
  std::vector<bool> detected_;
  std::vector<mpc::Boundary> fenceData_;
  double fenceLowZ_ = 0.0, fenceHighZ_ = 0.0;
  double dpr_ = 1.0;
};

}  // namespace mpcui
