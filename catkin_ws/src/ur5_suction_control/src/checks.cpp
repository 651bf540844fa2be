#include "ur5_suction_control/checks.h"
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstdio>

namespace ur5sc {

namespace {
std::string fmt(const char* f, double a, double b) {
  char buf[200];
  std::snprintf(buf, sizeof(buf), f, a, b);
  return buf;
}
double pointBoxDistance(const Eigen::Vector3d& p, const Box& b) {
  const Eigen::Vector3d d =
      ((p - b.center).cwiseAbs() - 0.5 * b.size).cwiseMax(Eigen::Vector3d::Zero());
  return d.norm();
}
}  // namespace

SingularityMeasures singularityMeasures(const RobotModel& model, const JointVector& q,
                                        const DhParams& dh) {
  SingularityMeasures m;
  m.abs_sin_q5 = std::fabs(std::sin(q[4]));
  m.abs_sin_q3 = std::fabs(std::sin(q[2]));
  const Eigen::Isometry3d T06 = dhForward(dh, q);
  const Eigen::Vector3d p05 = T06.translation() - dh.d[5] * T06.linear().col(2);
  const double rho2 = p05.x() * p05.x() + p05.y() * p05.y();
  // Distance of the wrist point from the joint-1 axis inside the arm plane (the shoulder
  // offset d4 removed): 0 exactly at the shoulder singularity.
  m.wrist_center_radius = std::sqrt(std::max(rho2 - dh.d[3] * dh.d[3], 0.0));
  const Eigen::Matrix<double, 6, 6> J = model.jacobian(q);
  m.manipulability = std::sqrt(std::max((J * J.transpose()).determinant(), 0.0));
  return m;
}

Status checkSingularity(const RobotModel& model, const JointVector& q,
                        const SingularityConfig& cfg, const DhParams& dh) {
  const SingularityMeasures m = singularityMeasures(model, q, dh);
  if (m.abs_sin_q5 < cfg.min_abs_sin_q5)
    return Status::Fail(Cause::kSingular, fmt("wrist singularity: |sin q5| = %.4f < %.4f",
                                        m.abs_sin_q5, cfg.min_abs_sin_q5));
  if (m.abs_sin_q3 < cfg.min_abs_sin_q3)
    return Status::Fail(Cause::kSingular, fmt("elbow singularity: |sin q3| = %.4f < %.4f",
                                        m.abs_sin_q3, cfg.min_abs_sin_q3));
  if (m.wrist_center_radius < cfg.min_wrist_center_radius)
    return Status::Fail(Cause::kSingular,
                        fmt("shoulder singularity: wrist centre %.4f m from the joint-1 "
                            "axis < %.4f m",
                            m.wrist_center_radius, cfg.min_wrist_center_radius));
  if (m.manipulability < cfg.min_manipulability)
    return Status::Fail(Cause::kSingular, fmt("manipulability %.2e < %.2e", m.manipulability,
                                        cfg.min_manipulability));
  return Status::Ok();
}

double segmentBoxDistance(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Box& box) {
  // Distance to a convex set is convex along the segment: golden-section search on t.
  auto f = [&](double t) { return pointBoxDistance(a + t * (b - a), box); };
  if ((b - a).squaredNorm() < 1e-18) return f(0.0);
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double lo = 0.0, hi = 1.0;
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
  double f1 = f(x1), f2 = f(x2);
  for (int i = 0; i < 60 && hi - lo > 1e-10; ++i) {
    if (f1 <= f2) {
      hi = x2; x2 = x1; f2 = f1; x1 = hi - g * (hi - lo); f1 = f(x1);
    } else {
      lo = x1; x1 = x2; f1 = f2; x2 = lo + g * (hi - lo); f2 = f(x2);
    }
    if (std::min(f1, f2) == 0.0) return 0.0;
  }
  return std::min({f(0.0), f(1.0), f1, f2});
}

CollisionChecker::CollisionChecker(std::shared_ptr<const RobotModel> model,
                                   const CollisionConfig& cfg)
    : model_(std::move(model)), cfg_(cfg) {
  for (const auto& c : model_->capsules())
    table_exempt_.push_back(std::find(cfg_.table_exempt_links.begin(),
                                      cfg_.table_exempt_links.end(),
                                      c.link) != cfg_.table_exempt_links.end());
}

Status CollisionChecker::check(const JointVector& q) const {
  const std::vector<Pose> frames = model_->linkFrames(q);
  const auto& caps = model_->capsules();
  for (size_t i = 0; i < caps.size(); ++i) {
    const Capsule& c = caps[i];
    const Pose& F = frames[c.frame_index];
    const Eigen::Vector3d a = F * c.p0, b = F * c.p1;
    const double r = c.radius + cfg_.margin;
    if (!table_exempt_[i]) {
      const double zmin = std::min(a.z(), b.z()) - c.radius;
      if (zmin < cfg_.table_z + cfg_.margin)
        return Status::Fail(Cause::kCollision,
                            "link " + c.link + " reaches the table plane (lowest point z = " +
                                std::to_string(zmin) + " m, margin " +
                                std::to_string(cfg_.margin) + " m)");
    }
    for (const Box& box : cfg_.boxes) {
      const double d = segmentBoxDistance(a, b, box);
      if (d < r)
        return Status::Fail(Cause::kCollision, "link " + c.link + " hits box '" + box.name +
                                             "' (clearance " + std::to_string(d - c.radius) +
                                             " m < margin " + std::to_string(cfg_.margin) +
                                             " m)");
    }
  }
  return Status::Ok();
}

Status CollisionChecker::checkPath(const std::vector<JointVector>& path) const {
  if (path.empty()) return Status::Ok();
  Status s = check(path.front());
  if (!s.ok) return s;
  for (size_t k = 1; k < path.size(); ++k) {
    const JointVector d = path[k] - path[k - 1];
    const int n = std::max(1, static_cast<int>(std::ceil(d.cwiseAbs().maxCoeff() /
                                                         cfg_.path_joint_step)));
    for (int i = 1; i <= n; ++i) {
      s = check(path[k - 1] + d * (static_cast<double>(i) / n));
      if (!s.ok) return s;
    }
  }
  return Status::Ok();
}

SafetyEnvelope::SafetyEnvelope(std::shared_ptr<const RobotModel> model, const SafetyConfig& cfg,
                               const JointVector& max_velocity)
    : model_(std::move(model)), cfg_(cfg), vmax_(max_velocity) {}

Status SafetyEnvelope::checkTarget(const Pose& tcp) const {
  const Eigen::Vector3d p = tcp.translation();
  if (!tcp.matrix().allFinite()) return Status::Fail(Cause::kInvalidInput, "target is not finite");
  if (p.z() < cfg_.table_z + cfg_.min_tcp_height)
    return Status::Fail(Cause::kBelowTable, "TCP target z = " + std::to_string(p.z()) +
                                           " m is below the table plane + min height (" +
                                           std::to_string(cfg_.table_z + cfg_.min_tcp_height) +
                                           " m)");
  for (int i = 0; i < 3; ++i)
    if (p[i] < cfg_.workspace_min[i] || p[i] > cfg_.workspace_max[i])
      return Status::Fail(Cause::kOutsideWorkspace,
                          "TCP target (" + std::to_string(p.x()) + ", " + std::to_string(p.y()) +
                              ", " + std::to_string(p.z()) +
                              ") is outside the configured workspace box");
  return Status::Ok();
}

Status SafetyEnvelope::checkTrajectory(const Trajectory& traj) const {
  const size_t n = traj.t.size();
  if (n == 0 || traj.q.size() != n) return Status::Fail(Cause::kInvalidInput, "empty trajectory");
  for (size_t i = 0; i < n; ++i) {
    if (!traj.q[i].allFinite()) return Status::Fail(Cause::kInvalidInput, "non-finite joints");
    if (!model_->withinLimits(traj.q[i], 1e-9))
      return Status::Fail(Cause::kUnreachable, "trajectory sample outside the joint limits");
    Status s = checkTarget(model_->fk(traj.q[i]));
    if (!s.ok) {
      s.detail = "trajectory '" + traj.name + "' sample " + std::to_string(i) + ": " + s.detail;
      return s;
    }
    if (i > 0) {
      const double dt = traj.t[i] - traj.t[i - 1];
      if (!(dt > 0)) return Status::Fail(Cause::kInvalidInput, "trajectory time not increasing");
      const JointVector v = (traj.q[i] - traj.q[i - 1]) / dt;
      for (int j = 0; j < kDof; ++j)
        if (std::fabs(v[j]) > vmax_[j] * (1 + 1e-6) + 1e-9)
          return Status::Fail(Cause::kSpeedLimit, "trajectory '" + traj.name + "' joint " +
                                                 std::to_string(j + 1) + " at " +
                                                 std::to_string(std::fabs(v[j])) +
                                                 " rad/s exceeds " + std::to_string(vmax_[j]));
    }
  }
  return Status::Ok();
}

Status checkApproachDirection(const Eigen::Vector3d& approach, double max_tilt) {
  const double n = approach.norm();
  if (!std::isfinite(n) || n < 1e-9) return Status::Fail(Cause::kInvalidInput, "approach direction is not a vector");
  const double tilt = std::acos(std::clamp(-approach.z() / n, -1.0, 1.0));
  if (tilt <= max_tilt) return Status::Ok();
  return Status::Fail(Cause::kApproachNotDownward,
                      "cup axis " + std::to_string(tilt * 180.0 / M_PI) + " deg from straight down (limit " +
                          std::to_string(max_tilt * 180.0 / M_PI) + " deg)");
}

Status checkJointState(const StateSample& s, const RobotModel& model, double max_age) {
  if (!s.plausible) return Status::Fail(Cause::kImplausibleState, "robot state rejected: " + s.why);
  if (!(s.age <= max_age))
    return Status::Fail(Cause::kStaleState, "robot state is " + std::to_string(s.age) + " s old (limit " +
                                           std::to_string(max_age) + " s)" + (s.why.empty() ? "" : ": " + s.why));
  if (!s.q.allFinite()) return Status::Fail(Cause::kImplausibleState, "robot state has non-finite joints");
  if (!model.withinLimits(s.q, 1e-6))
    return Status::Fail(Cause::kImplausibleState, "robot state " + formatJoints(s.q) + " outside the joint limits");
  return Status::Ok();
}

}  // namespace ur5sc
