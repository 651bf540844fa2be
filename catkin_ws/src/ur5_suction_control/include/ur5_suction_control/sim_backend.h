// Simulated UR5 + venturi: integrates trajectories in simulated time, asks a seal oracle
// (bag_sim's check_grasp through the ROS wrapper) when the vacuum turns on, and models
// the vacuum pressure as a first-order response to the oracle's answer.
#pragma once
#include <functional>
#include "ur5_suction_control/backend.h"
#include "ur5_suction_control/seal_observer.h"

namespace ur5sc {

struct OracleAnswer {
  bool ok = false;            // false: the oracle could not be asked
  bool timed_out = false;     // not asked or not answered within the caller's deadline
  std::string error;
  bool sealed = false;
  double vacuum_pressure = 0.0;
  bool success = false;
  Cause cause = Cause::kNone;
  std::string detail;
  double seal_lost_after = -1.0;
};
using OracleFn = std::function<OracleAnswer(const VacuumContext&)>;

struct SimState {
  double t;  // simulated seconds
  JointVector q, qd;
  double pressure;
  bool vacuum_on;
};
using SimStateCallback = std::function<void(const SimState&)>;

struct SimConfig {
  double dt = 0.008;
  double rise_tau = 0.08;
  double decay_tau = 0.05;
};

// The oracle's side of a pick (SealObserver) belongs to the simulated world, here.
class SimBackend : public Backend, public SealObserver {
 public:
  SimBackend(const SimConfig& cfg, const JointVector& q0, OracleFn oracle,
             SimStateCallback on_state = nullptr);
  JointVector jointPositions() override { return q_; }
  Status execute(const Trajectory& traj, const ExecOptions& opts) override;
  Status setVacuum(bool on) override;
  double vacuumPressure() override { return pressure_; }
  void wait(double seconds) override;
  double now() override { return t_; }
  double pollPeriod() const override { return cfg_.dt; }
  std::string diagnosis() override;
  void contactMade(const VacuumContext& ctx) override { contact_ = ctx; }
  void liftStarts() override;
  Cause sealVerdictCause() const override { return answer_.ok ? answer_.cause : Cause::kNone; }
  void setJoints(const JointVector& q) { q_ = q; qd_.setZero(); }
  bool vacuumOn() const { return vacuum_on_; }

 private:
  void advance(double dt);  // time + pressure model, then the state callback
  SimConfig cfg_;
  JointVector q_, qd_;
  OracleFn oracle_;
  SimStateCallback on_state_;
  double t_ = 0.0, pressure_ = 0.0;
  bool vacuum_on_ = false;
  bool have_answer_ = false;
  OracleAnswer answer_;
  VacuumContext contact_;      // the last contact made: what the oracle is asked about
  double lift_start_ = -1.0;   // sim time the lift started, -1 before
  double lost_after_ = -1.0;   // seconds after lift start the seal breaks, -1 never
};

}  // namespace ur5sc
