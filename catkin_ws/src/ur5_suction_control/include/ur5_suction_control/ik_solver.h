// Inverse kinematics that a cell can rely on: closed-form UR seeds from the DH model,
// refined by KDL-based Newton iterations on the URDF chain, random-restart KDL Newton as
// a fallback, every answer verified by KDL FK, the answer nearest the current joints.
#pragma once
#include <memory>
#include <random>
#include "ur5_suction_control/causes.h"
#include "ur5_suction_control/robot_model.h"
#include "ur5_suction_control/ur_dh.h"

namespace ur5sc {

struct IkConfig {
  double position_tolerance = 1e-7;     // m
  double orientation_tolerance = 1e-7;  // rad
  int refine_iterations = 20;
  int random_restarts = 30;
  int restart_iterations = 60;
  unsigned seed = 42;
};

struct IkResult {
  bool ok = false;
  JointVector q = JointVector::Zero();
  Cause cause = Cause::kNone;  // or kInvalidInput, kUnreachable
  std::string detail;
  double position_error = 0.0;     // m, by FK
  double orientation_error = 0.0;  // rad, by FK
  int num_solutions = 0;           // distinct verified solutions found
  bool used_restarts = false;
};

class IkSolver {
 public:
  IkSolver(std::shared_ptr<const RobotModel> model, const IkConfig& cfg,
           const DhParams& dh = DhParams());
  // Nearest verified solution to `current` (sum of squared joint differences).
  IkResult solve(const Pose& target, const JointVector& current);
  // All distinct verified solutions, each joint wrapped by 2 pi to be nearest `current`
  // within limits, sorted by distance to `current`.
  std::vector<JointVector> solveAll(const Pose& target, const JointVector& current);
  // Pose error (position m, orientation rad) of q w.r.t. target, by FK.
  void error(const JointVector& q, const Pose& target, double& pos, double& rot) const;
  // KDL Newton: Jacobian-based refinement from q (in place). True when converged.
  bool refine(const Pose& target, JointVector& q, int iterations, double damping) const;
  bool dhConsistent() const { return dh_consistent_; }
  const RobotModel& model() const { return *model_; }

 private:
  bool wrapToLimits(JointVector& q, const JointVector& current) const;
  bool accept(const Pose& target, JointVector& q, const JointVector& current) const;

  std::shared_ptr<const RobotModel> model_;
  IkConfig cfg_;
  DhParams dh_;
  Pose flange_to_tip_;   // DH tool0 -> chain tip (fixed)
  bool dh_consistent_ = false;
  std::mt19937 rng_;
};

}  // namespace ur5sc
