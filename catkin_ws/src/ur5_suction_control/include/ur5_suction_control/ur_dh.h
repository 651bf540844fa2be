// Closed-form UR kinematics from the standard DH model (Denavit-Hartenberg, the
// convention of Universal Robots' published parameters): forward kinematics to tool0 and
// the up-to-8 analytic inverse solutions used as seeds for the KDL refinement.
#pragma once
#include <array>
#include "ur5_suction_control/types.h"

namespace ur5sc {

struct DhParams {
  // UR5 CB3 official values (m, rad).
  std::array<double, 6> d{{0.089159, 0.0, 0.0, 0.10915, 0.09465, 0.0823}};
  std::array<double, 6> a{{0.0, -0.42500, -0.39225, 0.0, 0.0, 0.0}};
  std::array<double, 6> alpha{{M_PI / 2, 0.0, 0.0, M_PI / 2, -M_PI / 2, 0.0}};
};

// T_i = Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i).
Eigen::Isometry3d dhTransform(const DhParams& p, int i, double q);
// base -> tool0 (DH frame 6).
Eigen::Isometry3d dhForward(const DhParams& p, const JointVector& q);
// All closed-form solutions (angles in (-pi, pi]) for tool0 pose T06. q6_hint is used
// for q6 when the wrist is singular (sin q5 ~ 0). Returns the number written to out.
int dhInverse(const DhParams& p, const Eigen::Isometry3d& T06, double q6_hint,
              std::array<JointVector, 8>& out);

}  // namespace ur5sc
