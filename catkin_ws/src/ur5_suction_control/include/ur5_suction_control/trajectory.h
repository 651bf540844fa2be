// Time-parameterised joint trajectories within velocity/acceleration limits, and
// Cartesian straight lines by dense IK with continuity checks.
#pragma once
#include "ur5_suction_control/types.h"

namespace ur5sc {

class IkSolver;
class RobotModel;
struct SingularityConfig;

struct Trajectory {
  std::string name;            // step name (pre_grasp, approach, ...)
  bool cartesian = false;      // a straight TCP line (movel) or a joint move (movej)
  std::vector<double> t;       // s from start, t[0] = 0
  std::vector<JointVector> q, qd, qdd;
  std::vector<JointVector> path;  // the geometric joint polyline it was made from
  // Peak speed / acceleration of the leading axis (rad/s, rad/s^2) for joint moves, or
  // of the TCP (m/s, m/s^2) for Cartesian lines: the a= / v= of URScript movej / movel.
  double move_speed = 0.0, move_accel = 0.0;
  double duration() const { return t.empty() ? 0.0 : t.back(); }
  bool empty() const { return t.empty(); }
};

struct TrajectoryLimits {
  JointVector max_velocity = JointVector::Constant(1.5);
  JointVector max_acceleration = JointVector::Constant(3.0);
  double max_tcp_speed = 0.25;         // m/s on Cartesian lines
  double max_tcp_acceleration = 1.0;   // m/s^2 on Cartesian lines
  double sample_time = 0.008;
};

// Trapezoidal profile of the path parameter s in [0, 1] along the joint polyline `path`
// (knots at uniform s), with |qd_j| <= vmax_j and |qdd_j| <= amax_j verified on the
// sampled result (finite differences); `cartesian_length` > 0 also bounds the TCP speed.
Trajectory timeParameterize(const std::vector<JointVector>& path, const TrajectoryLimits& lim,
                            double cartesian_length = 0.0, double cartesian_speed = 0.0);

// Sampled max |qd| / vmax and max |qdd| / amax from finite differences of positions.
void trajectoryLimitRatios(const Trajectory& traj, const TrajectoryLimits& lim,
                           double& vel_ratio, double& acc_ratio);

// Straight TCP line from fk(q_start) to `goal` (positions linearly, orientation by slerp),
// samples every `step` m (and 0.02 rad), IK seeded by the previous sample and nearest to
// it; fails "discontinuity" if any joint moves more than max_joint_step between samples,
// "unreachable" if a sample has no solution, "singular" if a sample is singular.
Status planLine(IkSolver& ik, const JointVector& q_start, const Pose& goal, double step,
                double max_joint_step, const SingularityConfig* sing,
                std::vector<JointVector>& path_out, double& length_out);

}  // namespace ur5sc
