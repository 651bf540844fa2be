#include "ur5_suction_control/trajectory.h"
#include <algorithm>
#include <cmath>
#include "ur5_suction_control/checks.h"
#include "ur5_suction_control/ik_solver.h"

namespace ur5sc {

namespace {
struct Profile {  // trapezoid of s in [0,1]
  double V, A, ta, T;
  void make(double v, double a) {
    V = v; A = a;
    if (V * V / A >= 1.0) {  // triangular
      ta = std::sqrt(1.0 / A); V = A * ta; T = 2 * ta;
    } else {
      ta = V / A; T = 1.0 / V + V / A;
    }
  }
  void eval(double t, double& s, double& sd, double& sdd) const {
    if (t <= 0) { s = 0; sd = 0; sdd = A; return; }
    if (t >= T) { s = 1; sd = 0; sdd = 0; return; }
    if (t < ta) { s = 0.5 * A * t * t; sd = A * t; sdd = A; return; }
    if (t > T - ta) { const double r = T - t; s = 1.0 - 0.5 * A * r * r; sd = A * r; sdd = -A; return; }
    s = 0.5 * A * ta * ta + V * (t - ta); sd = V; sdd = 0;
  }
};
}  // namespace

void trajectoryLimitRatios(const Trajectory& traj, const TrajectoryLimits& lim,
                           double& vel_ratio, double& acc_ratio) {
  vel_ratio = acc_ratio = 0.0;
  const size_t n = traj.t.size();
  std::vector<JointVector> v(n > 0 ? n - 1 : 0);
  for (size_t i = 1; i < n; ++i) {
    v[i - 1] = (traj.q[i] - traj.q[i - 1]) / (traj.t[i] - traj.t[i - 1]);
    vel_ratio = std::max(vel_ratio, v[i - 1].cwiseAbs().cwiseQuotient(lim.max_velocity).maxCoeff());
  }
  // Accelerations from the velocities of neighbouring intervals; the first and last
  // intervals start from / end at rest.
  JointVector prev = JointVector::Zero();
  double tprev = 0.0;
  for (size_t i = 0; i + 1 < n; ++i) {
    const double tm = 0.5 * (traj.t[i] + traj.t[i + 1]);
    const double dt = (i == 0) ? (traj.t[1] - traj.t[0]) : (tm - tprev);
    acc_ratio = std::max(acc_ratio,
                         ((v[i] - prev) / dt).cwiseAbs().cwiseQuotient(lim.max_acceleration).maxCoeff());
    prev = v[i];
    tprev = tm;
  }
  if (n >= 2) {
    const double dt = traj.t[n - 1] - traj.t[n - 2];
    acc_ratio = std::max(acc_ratio, (prev / dt).cwiseAbs().cwiseQuotient(lim.max_acceleration).maxCoeff());
  }
}

Trajectory timeParameterize(const std::vector<JointVector>& path_in, const TrajectoryLimits& lim,
                            double cartesian_length, double cartesian_speed) {
  Trajectory tr;
  std::vector<JointVector> path = path_in;
  if (path.size() == 1) path.push_back(path.front());
  tr.path = path;
  const int N = static_cast<int>(path.size());
  double V = 1e9, A = 1e9;
  for (int k = 0; k + 1 < N; ++k) {
    const JointVector dqds = (path[k + 1] - path[k]) * (N - 1);
    for (int j = 0; j < kDof; ++j) {
      const double d = std::fabs(dqds[j]);
      if (d < 1e-12) continue;
      V = std::min(V, lim.max_velocity[j] / d);
      A = std::min(A, lim.max_acceleration[j] / d);
    }
  }
  if (cartesian_length > 1e-12) {
    const double vc = cartesian_speed > 0 ? std::min(cartesian_speed, lim.max_tcp_speed)
                                          : lim.max_tcp_speed;
    V = std::min(V, vc / cartesian_length);
    A = std::min(A, lim.max_tcp_acceleration / cartesian_length);
  }
  if (V >= 1e9) {  // no motion: a single resting sample pair
    tr.t = {0.0, lim.sample_time};
    tr.q = {path.front(), path.front()};
    tr.qd = tr.qdd = {JointVector::Zero(), JointVector::Zero()};
    return tr;
  }
  auto qAt = [&](double s, JointVector& q, JointVector& dqds) {
    const double x = std::min(std::max(s, 0.0), 1.0) * (N - 1);
    const int k = std::min(static_cast<int>(std::floor(x)), N - 2);
    const double u = x - k;
    q = path[k] + u * (path[k + 1] - path[k]);
    dqds = (path[k + 1] - path[k]) * (N - 1);
  };
  for (int iter = 0; iter < 30; ++iter) {
    Profile P;
    P.make(V, A);
    const int n = std::max(1, static_cast<int>(std::ceil(P.T / lim.sample_time)));
    tr.t.assign(n + 1, 0.0);
    tr.q.assign(n + 1, JointVector::Zero());
    tr.qd.assign(n + 1, JointVector::Zero());
    tr.qdd.assign(n + 1, JointVector::Zero());
    for (int i = 0; i <= n; ++i) {
      const double t = P.T * i / n;
      double s, sd, sdd;
      P.eval(t, s, sd, sdd);
      if (i == n) { s = 1.0; sd = 0.0; sdd = 0.0; }
      JointVector q, dqds;
      qAt(s, q, dqds);
      tr.t[i] = t;
      tr.q[i] = q;
      tr.qd[i] = dqds * sd;
      tr.qdd[i] = dqds * sdd;
    }
    tr.q.back() = path.back();
    if (cartesian_length > 1e-12) {
      tr.move_speed = P.V * cartesian_length;
      tr.move_accel = P.A * cartesian_length;
    } else {
      double vm = 0.0, am = 0.0;
      for (int k = 0; k + 1 < N; ++k) {
        const double d = ((path[k + 1] - path[k]) * (N - 1)).cwiseAbs().maxCoeff();
        vm = std::max(vm, d * P.V);
        am = std::max(am, d * P.A);
      }
      tr.move_speed = vm;
      tr.move_accel = am;
    }
    double vr, ar;
    trajectoryLimitRatios(tr, lim, vr, ar);
    const double r = std::max(vr, ar);
    if (r <= 1.0 + 1e-9) break;
    V /= r * 1.02;
    A /= r * 1.02;
  }
  return tr;
}

Status planLine(IkSolver& ik, const JointVector& q_start, const Pose& goal, double step,
                double max_joint_step, const SingularityConfig* sing,
                std::vector<JointVector>& path_out, double& length_out) {
  const Pose start = ik.model().fk(q_start);
  const Eigen::Vector3d p0 = start.translation(), p1 = goal.translation();
  const Eigen::Quaterniond r0(start.linear()), r1(goal.linear());
  length_out = (p1 - p0).norm();
  const double ang = r0.angularDistance(r1);
  const int n = std::max(1, static_cast<int>(std::max(std::ceil(length_out / step),
                                                      std::ceil(ang / 0.02))));
  path_out.clear();
  path_out.push_back(q_start);
  JointVector prev = q_start;
  for (int k = 1; k <= n; ++k) {
    const double u = static_cast<double>(k) / n;
    const Pose P = makePose(p0 + u * (p1 - p0), r0.slerp(u, r1));
    const IkResult r = ik.solve(P, prev);
    if (!r.ok)
      return Status::Fail(Cause::kUnreachable, "line sample " + std::to_string(k) + "/" +
                                             std::to_string(n) + ": " + r.detail);
    const double jump = (r.q - prev).cwiseAbs().maxCoeff();
    if (jump > max_joint_step)
      return Status::Fail(Cause::kDiscontinuity,
                          "joint jump of " + std::to_string(jump) + " rad between line samples " +
                              std::to_string(k - 1) + " and " + std::to_string(k) +
                              " (limit " + std::to_string(max_joint_step) + ")");
    if (sing) {
      Status s = checkSingularity(ik.model(), r.q, *sing);
      if (!s.ok) {
        s.detail = "line sample " + std::to_string(k) + ": " + s.detail;
        return s;
      }
    }
    path_out.push_back(r.q);
    prev = r.q;
  }
  return Status::Ok();
}

}  // namespace ur5sc
