#include "ur5_suction_control/ik_solver.h"
#include <Eigen/LU>
#include <algorithm>
#include <cmath>

namespace ur5sc {

namespace {
Eigen::Matrix<double, 6, 1> poseError(const Pose& cur, const Pose& target) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = target.translation() - cur.translation();
  const Eigen::AngleAxisd aa(target.linear() * cur.linear().transpose());
  e.tail<3>() = aa.axis() * aa.angle();
  return e;
}
}  // namespace

IkSolver::IkSolver(std::shared_ptr<const RobotModel> model, const IkConfig& cfg,
                   const DhParams& dh)
    : model_(std::move(model)), cfg_(cfg), dh_(dh), rng_(cfg.seed) {
  // Fixed DH tool0 -> tip transform from q = 0, then check the URDF matches the DH model
  // at a few joint vectors (the closed-form seeds are exact only then; KDL refinement
  // still converges from them for a slightly different, calibrated, URDF).
  const JointVector z = JointVector::Zero();
  flange_to_tip_ = dhForward(dh_, z).inverse() * model_->fk(z);
  dh_consistent_ = true;
  std::mt19937 r(7);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int k = 0; k < 5; ++k) {
    JointVector q;
    for (int i = 0; i < kDof; ++i) q[i] = u(r);
    const Pose a = model_->fk(q), b = dhForward(dh_, q) * flange_to_tip_;
    if ((a.translation() - b.translation()).norm() > 1e-9 ||
        (a.linear() - b.linear()).norm() > 1e-9)
      dh_consistent_ = false;
  }
}

void IkSolver::error(const JointVector& q, const Pose& target, double& pos,
                     double& rot) const {
  const Pose cur = model_->fk(q);
  pos = (cur.translation() - target.translation()).norm();
  rot = Eigen::AngleAxisd(target.linear() * cur.linear().transpose()).angle();
}

bool IkSolver::refine(const Pose& target, JointVector& q, int iterations,
                      double damping) const {
  for (int it = 0; it <= iterations; ++it) {
    const Eigen::Matrix<double, 6, 1> e = poseError(model_->fk(q), target);
    if (e.head<3>().norm() < cfg_.position_tolerance * 0.01 &&
        e.tail<3>().norm() < cfg_.orientation_tolerance * 0.01)
      return true;
    if (it == iterations) break;
    const Eigen::Matrix<double, 6, 6> J = model_->jacobian(q);
    JointVector dq;
    if (damping <= 0.0) {
      dq = J.partialPivLu().solve(e);
    } else {
      const Eigen::Matrix<double, 6, 6> A =
          J * J.transpose() + damping * damping * Eigen::Matrix<double, 6, 6>::Identity();
      dq = J.transpose() * A.ldlt().solve(e);
    }
    if (!dq.allFinite()) return false;
    const double m = dq.cwiseAbs().maxCoeff();
    if (m > 0.5) dq *= 0.5 / m;
    q += dq;
  }
  double pe, re;
  error(q, target, pe, re);
  return pe < cfg_.position_tolerance && re < cfg_.orientation_tolerance;
}

bool IkSolver::wrapToLimits(JointVector& q, const JointVector& current) const {
  const JointVector& lo = model_->lower();
  const JointVector& hi = model_->upper();
  for (int i = 0; i < kDof; ++i) {
    double best = 0.0, bestd = 1e300;
    bool found = false;
    for (int k = -3; k <= 3; ++k) {
      const double v = q[i] + 2 * M_PI * k;
      if (v < lo[i] - 1e-12 || v > hi[i] + 1e-12) continue;
      const double d = std::fabs(v - current[i]);
      if (d < bestd) {
        bestd = d;
        best = std::min(std::max(v, lo[i]), hi[i]);
        found = true;
      }
    }
    if (!found) return false;
    q[i] = best;
  }
  return true;
}

bool IkSolver::accept(const Pose& target, JointVector& q, const JointVector& current) const {
  if (!q.allFinite()) return false;
  double pe, re;
  error(q, target, pe, re);
  if (pe > cfg_.position_tolerance * 0.01 || re > cfg_.orientation_tolerance * 0.01) {
    if (!refine(target, q, cfg_.refine_iterations, 0.0)) return false;
  }
  if (!wrapToLimits(q, current)) return false;
  error(q, target, pe, re);  // verify the final answer by FK
  return pe < cfg_.position_tolerance && re < cfg_.orientation_tolerance;
}

std::vector<JointVector> IkSolver::solveAll(const Pose& target, const JointVector& current) {
  std::vector<JointVector> sols;
  auto add = [&](const JointVector& q) {
    for (const auto& s : sols)
      if ((s - q).cwiseAbs().maxCoeff() < 1e-6) return;
    sols.push_back(q);
  };
  std::array<JointVector, 8> seeds;
  const Pose T06 = target * flange_to_tip_.inverse();
  const int n = dhInverse(dh_, T06, current[5], seeds);
  for (int k = 0; k < n; ++k) {
    JointVector q = seeds[k];
    if (accept(target, q, current)) add(q);
  }
  auto byDistance = [&](const JointVector& a, const JointVector& b) {
    return (a - current).squaredNorm() < (b - current).squaredNorm();
  };
  std::sort(sols.begin(), sols.end(), byDistance);
  return sols;
}

IkResult IkSolver::solve(const Pose& target, const JointVector& current) {
  IkResult r;
  if (!target.matrix().allFinite()) {
    r.cause = Cause::kInvalidInput;
    r.detail = "IK target is not finite";
    return r;
  }
  std::vector<JointVector> sols = solveAll(target, current);
  if (sols.empty()) {
    // Fallback: KDL Newton from the current joints, then random restarts in the limits.
    r.used_restarts = true;
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int k = 0; k <= cfg_.random_restarts && sols.empty(); ++k) {
      JointVector q = current;
      if (k > 0)
        for (int i = 0; i < kDof; ++i)
          q[i] = model_->lower()[i] + u(rng_) * (model_->upper()[i] - model_->lower()[i]);
      if (refine(target, q, cfg_.restart_iterations, 1e-3) && accept(target, q, current))
        sols.push_back(q);
    }
  }
  r.num_solutions = static_cast<int>(sols.size());
  if (sols.empty()) {
    r.cause = Cause::kUnreachable;
    const Eigen::Vector3d p = target.translation();
    r.detail = "no IK solution within joint limits for TCP at (" + std::to_string(p.x()) +
               ", " + std::to_string(p.y()) + ", " + std::to_string(p.z()) + ")";
    return r;
  }
  r.ok = true;
  r.q = sols.front();
  error(r.q, target, r.position_error, r.orientation_error);
  return r;
}

}  // namespace ur5sc
