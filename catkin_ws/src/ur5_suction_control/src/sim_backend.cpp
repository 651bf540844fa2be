#include "ur5_suction_control/sim_backend.h"
#include <cmath>

namespace ur5sc {

SimBackend::SimBackend(const SimConfig& cfg, const JointVector& q0, OracleFn oracle,
                       SimStateCallback on_state)
    : cfg_(cfg), q_(q0), qd_(JointVector::Zero()), oracle_(std::move(oracle)),
      on_state_(std::move(on_state)) {}

void SimBackend::advance(double dt) {
  t_ += dt;
  bool hold = vacuum_on_ && have_answer_ && answer_.sealed;
  if (hold && lost_after_ >= 0.0 && lift_start_ >= 0.0 && t_ >= lift_start_ + lost_after_)
    hold = false;
  const double target = hold ? answer_.vacuum_pressure : 0.0;
  const double tau = target > pressure_ ? cfg_.rise_tau : cfg_.decay_tau;
  pressure_ = target + (pressure_ - target) * std::exp(-dt / tau);
  if (on_state_) on_state_(SimState{t_, q_, qd_, pressure_, vacuum_on_});
}

Status SimBackend::execute(const Trajectory& traj, const ExecOptions& opts) {
  if (traj.empty()) return Status::Fail(Cause::kBackendError, "empty trajectory");
  for (size_t i = 1; i < traj.t.size(); ++i) {
    q_ = traj.q[i];
    qd_ = traj.qd[i];
    advance(traj.t[i] - traj.t[i - 1]);
    if (opts.monitor_vacuum && pressure_ < opts.min_pressure) {
      // Stop: the sim arm halts at the current sample (UR protective stop, stopj).
      qd_.setZero();
      if (on_state_) on_state_(SimState{t_, q_, qd_, pressure_, vacuum_on_});
      return Status::Fail(Cause::kSealLost, "vacuum pressure " + std::to_string(pressure_) +
                                           " Pa fell below " + std::to_string(opts.min_pressure) +
                                           " Pa during '" + traj.name + "' at t = " +
                                           std::to_string(traj.t[i]) + " s; arm stopped");
    }
  }
  qd_.setZero();
  return Status::Ok();
}

void SimBackend::liftStarts() {
  if (lift_start_ < 0.0) lift_start_ = t_;
}

Status SimBackend::setVacuum(bool on) {
  if (on && !vacuum_on_) {
    const VacuumContext ctx = contact_;
    answer_ = oracle_ ? oracle_(ctx) : OracleAnswer();
    if (!answer_.ok) {
      have_answer_ = false;
      if (answer_.timed_out) return Status::Fail(Cause::kOracleTimeout, "seal oracle: " + answer_.error);
      return Status::Fail(Cause::kBackendError, "seal oracle unavailable: " + answer_.error);
    }
    have_answer_ = true;
    lift_start_ = -1.0;
    if (answer_.seal_lost_after >= 0.0)
      lost_after_ = answer_.seal_lost_after;
    else
      lost_after_ = answer_.success ? -1.0 : 0.5 * ctx.transport_time;  // lost somewhere
  }
  if (!on) {
    have_answer_ = false;
    lift_start_ = -1.0;
  }
  vacuum_on_ = on;
  if (on_state_) on_state_(SimState{t_, q_, qd_, pressure_, vacuum_on_});
  return Status::Ok();
}

void SimBackend::wait(double seconds) {
  double left = seconds;
  while (left > 1e-12) {
    const double dt = std::min(cfg_.dt, left);
    advance(dt);
    left -= dt;
  }
}

std::string SimBackend::diagnosis() {
  if (!answer_.ok) return "";
  return "oracle: sealed=" + std::string(answer_.sealed ? "true" : "false") +
         " success=" + (answer_.success ? "true" : "false") + " cause=" + causeName(answer_.cause) +
         " seal_lost_after=" + std::to_string(answer_.seal_lost_after) +
         (answer_.detail.empty() ? "" : " (" + answer_.detail + ")");
}

}  // namespace ur5sc
