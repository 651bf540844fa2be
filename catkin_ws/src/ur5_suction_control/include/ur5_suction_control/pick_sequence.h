// The pick sequence: pre-grasp above the bag along the normal -> approach -> push past
// the surface -> vacuum on -> wait for the seal -> lift along the normal -> place ->
// release -> home. Everything is planned and checked (IK, singularity, collision,
// safety envelope, limits) before the first motion; each step fails with a named cause.
#pragma once
#include <functional>
#include <memory>
#include "ur5_suction_control/backend.h"
#include "ur5_suction_control/checks.h"
#include "ur5_suction_control/config.h"
#include "ur5_suction_control/ik_solver.h"
#include "ur5_suction_control/seal_observer.h"
#include "ur5_suction_control/vacuum_switch.h"

namespace ur5sc {

struct PickPlan {
  Pose grasp, pregrasp, pushed, lifted, place;
  Eigen::Vector3d approach;  // tool +z, into the surface
  Trajectory to_pregrasp, approach_line, retreat_line, lift_line, to_place, to_home;
  // The carry the hold check chose (chooseCarry): its samples, speed scale (0 = none chosen)
  // and verdict.
  CarryProfile carry;
  double carry_speed_scale = 0.0;
  HoldVerdict hold;
};

// One grasp candidate tried within a pick: planned only (a planning failure) or executed
// up to its end (contact, seal, ...). Times in backend seconds since the pick started.
struct AttemptRecord {
  int grasp_index = -1;
  std::string step;   // failed step ("" = this attempt picked the bag)
  Cause cause = Cause::kNone;  // kNone on success
  std::string detail;
  Cause oracle_cause = Cause::kNone;  // the backend's seal verdict cause after contact
  bool contact = false;          // the vacuum was switched on against the bag
  double vacuum_pressure = 0.0;  // Pa at the end of the seal wait
  double start_time = 0.0, end_time = 0.0;
};

struct PickOutcome {
  bool success = false;
  Cause cause = Cause::kNone;
  std::string detail, failed_step;
  Cause oracle_cause = Cause::kNone;  // the backend's seal verdict cause at the failure
  int attempts = 0;
  int grasp_index = -1;      // which of the given grasps was used
  double cycle_time = 0.0;   // backend seconds (simulated seconds for sim)
  bool moved = false;        // any motion was commanded
  int seal_attempts = 0;     // contacts made (vacuum switched on)
  std::vector<AttemptRecord> records;  // every candidate tried, in order
  // The carry's hold check (carry_hold.h) of the grasp used, or of the last one refused.
  double carry_speed_scale = 0.0;  // 0: no carry chosen
  double bag_mass_used = 0.0;      // kg the check was evaluated for
  bool bag_mass_worst_case = false;  // no mass given: hold.max_bag_mass
  double hold_margin = 0.0;
};

class PickRun;

class PickSequencer {
 public:
  PickSequencer(std::shared_ptr<const RobotModel> model, const ControllerConfig& cfg);
  PickSequencer(const PickSequencer&) = delete;  // the vacuum switch tells this one's on_vacuum
  // Plans every motion of a pick from q_current; fails with the named cause and step.
  Status plan(const Pose& grasp, const JointVector& q_current, PickPlan& out,
              std::string& failed_step);
  // Tries the grasps in order until one plans, then executes it on the backend. When its
  // seal fails (no_seal / timeout) and fewer than max_seal_attempts contacts were made,
  // the arm retreats and the remaining grasps are tried the same way.
  // max_seal_attempts <= 0: the config's pick.max_seal_attempts. bag_mass: kg of the bag
  // (0 = not estimated: the carry is chosen for hold.max_bag_mass; negative or not finite:
  // invalid_input, nothing moves).
  PickOutcome run(const std::vector<Pose>& grasps, Backend& backend, int max_seal_attempts = 0,
                  double bag_mass = 0.0);
  // The fastest carry of hold.speed_scales whose lift + place pass the hold check for a bag of
  // `mass` kg: replans p's lift and place (and home) with the scaled limits. carry_shear when
  // none passes (p.hold: the slowest scale's verdict).
  Status chooseCarry(PickPlan& p, double mass);
  // The one place max_seal_attempts is resolved: a request's value > 0, else the config's
  // (the YAML key, overridden once at start-up by the node's ~max_seal_attempts).
  int contactsAllowed(int requested) const;
  // Called with each trajectory just before it is executed (for publishing).
  std::function<void(const Trajectory&)> on_trajectory;
  // Called with each vacuum command just after the backend was sent it (for publishing
  // the suction command); only the sequencer's VacuumSwitch calls it.
  std::function<void(bool)> on_vacuum;
  // The operator put down the bag of a failed carry (or the vacuum is in doubt): off,
  // which frees the next pick. vacuum_fault when the backend refuses.
  Status releaseVacuum(Backend& backend);
  const VacuumSwitch& vacuum() const { return vacuum_; }
  IkSolver& ik() { return ik_; }
  const ControllerConfig& config() const { return cfg_; }
  const CollisionChecker& collision() const { return collision_; }
  const SafetyEnvelope& safety() const { return safety_; }

 private:
  friend class PickRun;  // the states of one pick execute through exec() and the state gate
  Status planPlaceAndHome(PickPlan& p, std::string& step);
  Pose cupTurnedToWrist(const Pose& grasp, const JointVector& from);
  Status planJointMove(const std::string& name, const JointVector& from, const Pose& target,
                       Trajectory& out, JointVector& q_end);
  Status planJointMoveTo(const std::string& name, const JointVector& from,
                         const JointVector& to, Trajectory& out);
  // Where a line runs at pick.approach_speed over the last pick.contact_slow_distance +
  // push_depth before (or after) the contact.
  enum class NearBag { kNone, kAtEnd, kAtStart };
  Status planCartesian(const std::string& name, const JointVector& from, const Pose& target,
                       NearBag near, Trajectory& out);
  Status finish(const std::string& name, Trajectory& tr);  // collision + envelope checks
  Status replanCarry(PickPlan& p, double speed_scale);  // lift + place at the scale, home at full speed
  // `lifts`: the motion lifts the grasped object (a simulated world's seal clock starts).
  Status exec(Backend& b, const Trajectory& tr, ExecOptions opts, bool lifts = false);
  Status currentState(Backend& b, JointVector& q) const;  // the state gate
  Status vacuumGate(const Trajectory& tr, const ExecOptions& opts) const;
  Status vacuumReady(Backend& b);  // before a pick: off, or why no pick may start
  void stopCarrying(Backend& b, Status& s);

  std::shared_ptr<const RobotModel> model_;
  ControllerConfig cfg_;
  IkSolver ik_;
  CollisionChecker collision_;
  SafetyEnvelope safety_;
  VacuumSwitch vacuum_{on_vacuum};
  // During run(): the backend's simulated world when it has one (a SimBackend), else null.
  SealObserver* world_ = nullptr;
};

}  // namespace ur5sc
