#include "display_frame.hpp"

namespace mpcui {

osg::Matrixd bodyPoseToDisplay(const mpc::Mat3& R, const mpc::Vec3& xi) {
  mpc::Mat3 M = mpc::Mat3::Identity();
  M(1, 1) = -1.0;
  M(2, 2) = -1.0;
  const mpc::Mat3 A = M * R;
  const osg::Vec3d t = toDisplay(xi);
  // OSG multiplies row vectors from the left (v' = v * m), so its matrix is the transpose of A.
  return osg::Matrixd(A(0, 0), A(1, 0), A(2, 0), 0.0,  //
                      A(0, 1), A(1, 1), A(2, 1), 0.0,  //
                      A(0, 2), A(1, 2), A(2, 2), 0.0,  //
                      t.x(), t.y(), t.z(), 1.0);
}

void displayToBodyPose(const osg::Matrixd& m, mpc::Mat3* R, mpc::Vec3* xi) {
  mpc::Mat3 A;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) A(r, c) = m(c, r);
  mpc::Mat3 M = mpc::Mat3::Identity();
  M(1, 1) = -1.0;
  M(2, 2) = -1.0;
  if (R) *R = M * A;
  if (xi) *xi = fromDisplay(osg::Vec3d(m(3, 0), m(3, 1), m(3, 2)));
}

}  // namespace mpcui
