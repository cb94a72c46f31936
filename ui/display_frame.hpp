#pragma once
// The one place where the paper's frame meets the screen. Everything in ui/ that turns a core
// coordinate into a scene-graph coordinate (or back) goes through these functions.
//
// Paper (core) frame: e1 = x, e2 = y, e3 = z pointing DOWN, right-handed (NED-like). Scenario
// files, the core, the side panel's x/y/z fields and CSV exports all use it unchanged.
//
// Display (OSG) frame: X, Y, Z with Z UP on screen, right-handed, as OSG's manipulators expect.
//
//   display = M * paper,  M = diag(1, -1, -1)   (a half turn about x; det M = +1)
//
// so paper x stays display X, paper y becomes display -Y and paper "down" (+z) is drawn down.
// A half turn keeps handedness, so no mirrored geometry or flipped triangle winding. Seen from
// above (the Top view) x points right and y points down the screen, exactly as a z-down frame
// looks from above. The UI calls -z the ALTITUDE: the paper's z = 2 is altitude -2 m.
#include <osg/Matrixd>
#include <osg/Vec3d>

#include "core/plant/so3.hpp"

namespace mpcui {

inline osg::Vec3d toDisplay(const mpc::Vec3& p) { return osg::Vec3d(p.x(), -p.y(), -p.z()); }
inline mpc::Vec3 fromDisplay(const osg::Vec3d& d) { return mpc::Vec3(d.x(), -d.y(), -d.z()); }

inline double altitudeFromZ(double z) { return -z; }
inline double zFromAltitude(double altitude) { return -altitude; }

// Scene-graph matrix (OSG row-vector convention) placing a model built in the paper's BODY axes
// (x forward, y right, z down) at attitude R (body -> inertial) and position xi:
// display point = M (R b + xi).
osg::Matrixd bodyPoseToDisplay(const mpc::Mat3& R, const mpc::Vec3& xi);
// Inverse of the above for a pure rotation + translation matrix; used by tests and the HUD.
void displayToBodyPose(const osg::Matrixd& m, mpc::Mat3* R, mpc::Vec3* xi);

}  // namespace mpcui
