// The controller's own hold check of the carry (carry_hold.h) and the carry speed it picks
// for the bag it holds; the sim backend hands the carry to the seal oracle and acts on the
// oracle's seal_lost_after.
#include <gtest/gtest.h>
#include "test_common.h"
#include "ur5_suction_control/sim_backend.h"

using namespace ur5sc;
using namespace ur5sc_test;

namespace {
const Eigen::Quaterniond kToolDown(0, 1, 0, 0);  // tool +z = base -z

CarryProfile constantCarry(const Eigen::Vector3d& a, int n = 50) {
  CarryProfile c(n);
  for (int i = 0; i < n; ++i) {
    c[i].t = 0.01 * i;
    c[i].acceleration = a;
    c[i].orientation = kToolDown;
  }
  return c;
}

struct Rig {
  ControllerConfig cfg = config();
  std::shared_ptr<RobotModel> m = model();
  int oracle_calls = 0;
  VacuumContext last_ctx;
  OracleAnswer answer;
  std::unique_ptr<PickSequencer> seq;
  std::unique_ptr<SimBackend> sim;
  explicit Rig(const std::function<void(ControllerConfig&)>& edit = nullptr) {
    if (edit) edit(cfg);
    seq = std::make_unique<PickSequencer>(m, cfg);
    answer.ok = answer.sealed = answer.success = true;
    answer.vacuum_pressure = 52000.0;
    sim = std::make_unique<SimBackend>(SimConfig(), cfg.pick.home_joints, [this](const VacuumContext& c) {
      ++oracle_calls;
      last_ctx = c;
      return answer;
    });
  }
  PickOutcome pick(double mass) { return seq->run({down(0.5, 0.05, 0.05)}, *sim, 0, mass); }
  PickPlan plan() {
    PickPlan p;
    std::string step;
    EXPECT_TRUE(seq->plan(down(0.5, 0.05, 0.05), cfg.pick.home_joints, p, step).ok) << step;
    return p;
  }
};
}  // namespace

TEST(HoldCheck, StaticBagOnItsCapacityWithTheDeclaredModel) {
  HoldConfig h;  // r 25 mm, mu 0.5, S 1.5, d 20 mm
  const HoldVerdict v = checkHold(h, 30000.0, 1.0, constantCarry(Eigen::Vector3d::Zero()));
  const double capacity = 30000.0 * M_PI * 0.025 * 0.025 / 1.5;  // 39.27 N
  const double demand = 9.81 + 0.02 * 9.81 / 0.025;                // pull + tipping moment / r
  EXPECT_NEAR(v.capacity, capacity, 1e-9);
  EXPECT_NEAR(v.demand, demand, 1e-9);
  EXPECT_NEAR(v.margin, 1.0 - demand / capacity, 1e-12);
  EXPECT_TRUE(v.ok);
}

TEST(HoldCheck, LateralAccelerationShearsABagThatHoldsAtRest) {
  HoldConfig h;
  CarryProfile c = constantCarry(Eigen::Vector3d::Zero());
  for (std::size_t i = 30; i < c.size(); ++i) c[i].acceleration = Eigen::Vector3d(10.0, 0.0, 0.0);
  const HoldVerdict v = checkHold(h, 30000.0, 1.0, c);
  // 10 m/s^2 sideways: shear 10 N / mu 0.5 = 20 N on top of the 9.81 N pull and the moment
  EXPECT_FALSE(v.ok);
  EXPECT_NEAR(v.worst_time, 0.30, 1e-12);
  EXPECT_LT(v.margin, 0.0);
  // at rest the same bag holds; a lighter one holds this carry too (the demand scales with the mass)
  EXPECT_TRUE(checkHold(h, 30000.0, 1.0, constantCarry(Eigen::Vector3d::Zero())).ok);
  EXPECT_TRUE(checkHold(h, 30000.0, 0.5, c).ok);
}

TEST(HoldCheck, ScaledLimitsSlowVelocityByKAccelerationByKSquaredJerkByKCubed) {
  TrajectoryLimits l;
  const TrajectoryLimits s = scaleLimits(l, 0.5);
  EXPECT_NEAR(s.max_velocity[0], 0.5 * l.max_velocity[0], 1e-12);
  EXPECT_NEAR(s.max_acceleration[3], 0.25 * l.max_acceleration[3], 1e-12);
  EXPECT_NEAR(s.max_jerk[2], 0.125 * l.max_jerk[2], 1e-12);
  EXPECT_NEAR(s.max_tcp_speed, 0.5 * l.max_tcp_speed, 1e-12);
  EXPECT_NEAR(s.max_tcp_acceleration, 0.25 * l.max_tcp_acceleration, 1e-12);
}

TEST(HoldCheck, ConfigIsValidated) {
  HoldConfig h;
  EXPECT_NO_THROW(validateHoldConfig(h));
  h.speed_scales = {0.5, 0.8};
  EXPECT_THROW(validateHoldConfig(h), std::runtime_error);
  h = HoldConfig();
  h.safety_factor = 0.9;
  EXPECT_THROW(validateHoldConfig(h), std::runtime_error);
}

TEST(CarrySamples, LiftIsAlongTheAxisWithinTheTcpLimitAndPlaceFollows) {
  Rig r;
  const PickPlan p = r.plan();
  const CarryProfile c = sampleCarry(*r.m, p.lift_line, p.to_place);
  ASSERT_EQ(c.size(), p.lift_line.t.size() + p.to_place.t.size() - 1);
  EXPECT_EQ(c.front().t, 0.0);
  EXPECT_NEAR(c.back().t, p.lift_line.duration() + p.to_place.duration(), 1e-12);
  double peak_lift = 0.0;
  // the lift's samples before its last (where the place move starts accelerating)
  for (std::size_t i = 0; i + 1 < p.lift_line.t.size(); ++i) {
    const Eigen::Vector3d a = c[i].acceleration;
    // along the normal, up to the wobble of joint interpolation between the line's IK knots
    EXPECT_LT(std::hypot(a.x(), a.y()), 0.2 * r.cfg.limits.max_tcp_acceleration) << i;
    // the cup points down (its turn about its own axis is the planner's free choice)
    EXPECT_LT((c[i].orientation * Eigen::Vector3d::UnitZ() - Eigen::Vector3d(0, 0, -1)).norm(), 1e-6);
    peak_lift = std::max(peak_lift, a.norm());
  }
  EXPECT_GT(peak_lift, 0.5 * r.cfg.limits.max_tcp_acceleration);
  EXPECT_LT(peak_lift, 1.2 * r.cfg.limits.max_tcp_acceleration);
}

TEST(CarryChoice, HeavierBagIsCarriedSlower) {
  Rig r;
  const PickOutcome light = r.pick(0.3);
  ASSERT_TRUE(light.success) << light.detail;
  EXPECT_EQ(light.carry_speed_scale, 1.0);
  EXPECT_FALSE(light.bag_mass_worst_case);
  EXPECT_EQ(light.bag_mass_used, 0.3);
  // the mass at which the full-speed carry just fails, from the check's own demand
  PickPlan p = r.plan();
  const HoldVerdict full = checkHold(r.cfg.hold, r.cfg.pick.seal_pressure_threshold, 1.0,
                                     sampleCarry(*r.m, p.lift_line, p.to_place));
  const double heavy = 1.02 * full.capacity / full.demand;
  Rig r2([](ControllerConfig& c) { c.hold.max_bag_mass = 20.0; });  // a cell for bags that heavy
  const PickOutcome o = r2.pick(heavy);
  ASSERT_TRUE(o.success) << o.detail;
  EXPECT_LT(o.carry_speed_scale, 1.0);
  EXPECT_GE(o.hold_margin, 0.0);
  EXPECT_GT(o.cycle_time, light.cycle_time);  // slower carry, longer cycle
  EXPECT_GT(r2.last_ctx.transport_time, r.last_ctx.transport_time);  // the oracle is told the slower carry
}

TEST(CarryChoice, UnknownMassIsCarriedForTheHeaviestBag) {
  Rig r([](ControllerConfig& c) { c.hold.max_bag_mass = 4.0; });
  const PickOutcome unknown = r.pick(0.0);
  EXPECT_TRUE(unknown.bag_mass_worst_case);
  EXPECT_EQ(unknown.bag_mass_used, 4.0);
  EXPECT_EQ(unknown.cause, Cause::kCarryShear) << unknown.detail;  // 4 kg holds at no speed
  Rig r2([](ControllerConfig& c) { c.hold.max_bag_mass = 4.0; });
  const PickOutcome known = r2.pick(0.5);
  EXPECT_TRUE(known.success) << known.detail;
  EXPECT_FALSE(known.bag_mass_worst_case);
}

TEST(CarryChoice, AnEstimateHeavierThanAnyBagOfTheCellIsCarriedForTheHeaviestBag) {
  Rig r([](ControllerConfig& c) { c.hold.max_bag_mass = 0.5; });
  const PickOutcome o = r.pick(30.0);  // 30 kg holds at no speed; 0.5 kg at full speed
  EXPECT_TRUE(o.success) << o.detail;
  EXPECT_TRUE(o.bag_mass_worst_case);
  EXPECT_EQ(o.bag_mass_used, 0.5);
}

TEST(CarryChoice, NothingPassesIsRefusedWithoutMotionAndTheVacuumOff) {
  Rig r([](ControllerConfig& c) { c.hold.max_bag_mass = 20.0; });  // 5 kg is a bag of this cell
  const JointVector q0 = r.sim->jointPositions();
  const PickOutcome o = r.pick(5.0);
  EXPECT_FALSE(o.success);
  EXPECT_EQ(o.cause, Cause::kCarryShear);
  EXPECT_EQ(o.failed_step, "carry");
  EXPECT_EQ(o.carry_speed_scale, 0.0);
  EXPECT_LT(o.hold_margin, 0.0);
  EXPECT_EQ(o.seal_attempts, 0);
  EXPECT_EQ(r.oracle_calls, 0);
  EXPECT_FALSE(r.sim->vacuumOn());
  EXPECT_EQ(r.seq->vacuum().state(), VacuumState::Off);
  EXPECT_LT((r.sim->jointPositions() - q0).norm(), 1e-12);
  EXPECT_EQ(r.sim->now(), 0.0);  // no motion, no wait
}

TEST(CarryChoice, BadMassIsInvalidInput) {
  Rig r;
  EXPECT_EQ(r.pick(-1.0).cause, Cause::kInvalidInput);
  EXPECT_EQ(r.pick(std::nan("")).cause, Cause::kInvalidInput);
  EXPECT_EQ(r.oracle_calls, 0);
}

TEST(CarryOracle, TheOracleIsSentTheCarryAndItsSealLostAfterStopsTheLift) {
  Rig r;
  r.answer.success = false;
  r.answer.cause = Cause::kCarryShear;
  r.answer.seal_lost_after = 0.3;
  const PickOutcome o = r.pick(0.5);
  EXPECT_EQ(o.cause, Cause::kSealLost);
  EXPECT_EQ(o.oracle_cause, Cause::kCarryShear);
  EXPECT_EQ(o.failed_step, "lift");
  const CarryProfile& c = r.last_ctx.carry;
  ASSERT_GT(c.size(), 10u);
  EXPECT_EQ(c.front().t, 0.0);
  EXPECT_NEAR(c.back().t, r.last_ctx.transport_time, 1e-9);
  for (std::size_t i = 1; i < c.size(); ++i) ASSERT_GE(c[i].t, c[i - 1].t);
  // stopped 0.3 s (+ the pressure's decay) into the lift: above the push point, below the lift's end
  const double z = r.m->fk(r.sim->jointPositions()).translation().z();
  EXPECT_GT(z, 0.04 + 0.01);
  EXPECT_LT(z, 0.05 + r.cfg.pick.lift_distance - 0.01);
  EXPECT_FALSE(r.sim->vacuumOn());
}
