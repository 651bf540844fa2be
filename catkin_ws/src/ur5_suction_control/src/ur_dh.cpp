#include "ur5_suction_control/ur_dh.h"
#include <cmath>

namespace ur5sc {

Eigen::Isometry3d dhTransform(const DhParams& p, int i, double q) {
  const double ct = std::cos(q), st = std::sin(q);
  const double ca = std::cos(p.alpha[i]), sa = std::sin(p.alpha[i]);
  Eigen::Matrix4d m;
  m << ct, -st * ca, st * sa, p.a[i] * ct,
       st, ct * ca, -ct * sa, p.a[i] * st,
       0, sa, ca, p.d[i],
       0, 0, 0, 1;
  Eigen::Isometry3d T;
  T.matrix() = m;
  return T;
}

Eigen::Isometry3d dhForward(const DhParams& p, const JointVector& q) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 6; ++i) T = T * dhTransform(p, i, q[i]);
  return T;
}

namespace {
// acos/asin argument, allowing tiny numerical overshoot at the reach boundary.
bool clampUnit(double& x) {
  if (x > 1.0) {
    if (x > 1.0 + 1e-9) return false;
    x = 1.0;
  } else if (x < -1.0) {
    if (x < -1.0 - 1e-9) return false;
    x = -1.0;
  }
  return true;
}
double wrapPi(double a) { return std::atan2(std::sin(a), std::cos(a)); }
}  // namespace

// Derivation (standard DH, UR geometry with joints 2-4 parallel):
//  * wrist point p05 = p06 - d6 z6 satisfies p05 . z1 = d4 with z1 = (s1, -c1, 0)
//    -> rho sin(q1 - psi) = d4 (two shoulder solutions);
//  * z6 . z1 = cos q5 and p06 . z1 = d4 + d6 cos q5 (two wrist solutions);
//  * the third row of R16 is (s5 c6, -s5 s6, c5) -> q6;
//  * T14 = T01^-1 T06 (T45 T56)^-1 is a planar 2-link problem in frame 1 (two elbows);
//    R14 = Rz(q2+q3+q4) Rx(pi/2) -> q4.
int dhInverse(const DhParams& p, const Eigen::Isometry3d& T06, double q6_hint,
              std::array<JointVector, 8>& out) {
  const Eigen::Matrix3d R = T06.linear();
  const Eigen::Vector3d p06 = T06.translation();
  const Eigen::Vector3d p05 = p06 - p.d[5] * R.col(2);
  const double rho = std::hypot(p05.x(), p05.y());
  if (rho < 1e-12) return 0;  // wrist centre on the joint-1 axis: q1 undetermined
  double s = p.d[3] / rho;
  if (!clampUnit(s)) return 0;
  const double psi = std::atan2(p05.y(), p05.x());
  const double q1s[2] = {wrapPi(psi + std::asin(s)), wrapPi(psi + M_PI - std::asin(s))};
  int n = 0;
  for (double q1 : q1s) {
    const double s1 = std::sin(q1), c1 = std::cos(q1);
    double c5 = (p06.x() * s1 - p06.y() * c1 - p.d[3]) / p.d[5];
    if (!clampUnit(c5)) continue;
    const double a5 = std::acos(c5);
    for (double q5 : {a5, -a5}) {
      const double s5 = std::sin(q5);
      double q6;
      if (std::fabs(s5) < 1e-10) {
        q6 = q6_hint;
      } else {
        const double zx = s1 * R(0, 0) - c1 * R(1, 0);  // z1 . x6
        const double zy = s1 * R(0, 1) - c1 * R(1, 1);  // z1 . y6
        q6 = std::atan2(-zy / s5, zx / s5);
      }
      const Eigen::Isometry3d T01 = dhTransform(p, 0, q1);
      const Eigen::Isometry3d T45 = dhTransform(p, 4, q5);
      const Eigen::Isometry3d T56 = dhTransform(p, 5, q6);
      const Eigen::Isometry3d T14 = T01.inverse() * T06 * (T45 * T56).inverse();
      const double x = T14.translation().x(), y = T14.translation().y();
      double c3 = (x * x + y * y - p.a[1] * p.a[1] - p.a[2] * p.a[2]) / (2 * p.a[1] * p.a[2]);
      if (!clampUnit(c3)) continue;
      const double a3 = std::acos(c3);
      for (double q3 : {a3, -a3}) {
        const double q2 = std::atan2(y, x) -
                          std::atan2(p.a[2] * std::sin(q3), p.a[1] + p.a[2] * std::cos(q3));
        const double phi = std::atan2(T14.linear()(1, 0), T14.linear()(0, 0));
        const double q4 = phi - q2 - q3;
        JointVector q;
        q << q1, wrapPi(q2), q3, wrapPi(q4), q5, wrapPi(q6);
        out[n++] = q;
      }
    }
  }
  return n;
}

}  // namespace ur5sc
