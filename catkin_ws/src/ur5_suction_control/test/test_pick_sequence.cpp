// The pick state machine on the sim backend with a deterministic fake oracle: the
// success path and every named failure.
#include <gtest/gtest.h>
#include "test_common.h"
#include "ur5_suction_control/sim_backend.h"

using namespace ur5sc;
using namespace ur5sc_test;

namespace {
struct Rig {
  ControllerConfig cfg = config();
  std::shared_ptr<RobotModel> m = model();
  PickSequencer seq{m, cfg};
  OracleAnswer answer;
  int oracle_calls = 0;
  std::function<OracleAnswer(const VacuumContext&)> rule;  // when set, overrides `answer`
  VacuumContext last_ctx;
  std::vector<SimState> states;
  JointVector q_at_vacuum_on = JointVector::Zero();
  bool saw_vacuum = false;
  SimBackend sim;
  Rig()
      : sim(SimConfig(), config().pick.home_joints,
            [this](const VacuumContext& c) {
              ++oracle_calls;
              last_ctx = c;
              return rule ? rule(c) : answer;
            },
            [this](const SimState& s) {
              if (s.vacuum_on && !saw_vacuum) {
                saw_vacuum = true;
                q_at_vacuum_on = s.q;
              }
              states.push_back(s);
            }) {
    answer.ok = true;
    answer.sealed = true;
    answer.success = true;
    answer.vacuum_pressure = 52000.0;
    answer.seal_lost_after = -1.0;
  }
  PickOutcome pick(const Pose& g) { return seq.run({g}, sim); }
};
}  // namespace

TEST(Pick, SuccessPathEndsHomeWithCupAtTheGraspPoint) {
  Rig r;
  const Pose g = down(0.5, 0.05, 0.05);
  const PickOutcome o = r.pick(g);
  ASSERT_TRUE(o.success) << o.cause << ": " << o.detail;
  EXPECT_EQ(o.cause, Cause::kNone);
  EXPECT_EQ(o.attempts, 1);
  EXPECT_EQ(r.oracle_calls, 1);
  EXPECT_LT((r.last_ctx.cup_center - Eigen::Vector3d(0.5, 0.05, 0.05)).norm(), 1e-9);
  EXPECT_LT((r.last_ctx.approach - Eigen::Vector3d(0, 0, -1)).norm(), 1e-9);
  EXPECT_NEAR(r.last_ctx.push_depth, 0.01, 1e-12);
  EXPECT_GT(r.last_ctx.transport_time, 0.5);
  // When the vacuum switched on, the TCP was 1 cm past the grasp point along the normal.
  const Eigen::Vector3d tcp = r.m->fk(r.q_at_vacuum_on).translation();
  EXPECT_LT((tcp - Eigen::Vector3d(0.5, 0.05, 0.04)).norm(), 1e-6);
  EXPECT_LT((r.sim.jointPositions() - r.cfg.pick.home_joints).norm(), 1e-9);
  EXPECT_FALSE(r.sim.vacuumOn());
  EXPECT_GT(o.cycle_time, 3.0);
  EXPECT_LT(o.cycle_time, 30.0);
  // The whole executed motion stayed collision-free and in the envelope.
  CollisionChecker cc(r.m, r.cfg.collision);
  for (size_t i = 0; i < r.states.size(); i += 5) ASSERT_TRUE(cc.check(r.states[i].q).ok);
}

// The round cup's turn about its own axis is free. A grasp of the committed experiment, and
// the same grasp turned 90 deg about its axis, reach the same pre-grasp joints with wrist 3
// where the arm started (not turned by up to 2 pi); contact and axis stay as given. Over the
// bin the wrist then already has home's value, so the arm is home when it lets go.
TEST(Pick, TheCupsTurnIsFreeSoWristThreeStaysWhereTheArmStarts) {
  Rig r;
  const Eigen::Quaterniond grasp_q(0.006256661853981219, 0.7015450349824571, -0.7125816236568968, 0.004779926820458578);
  const Pose given = makePose(Eigen::Vector3d(0.447, 0.022, 0.056), grasp_q.normalized());
  Pose turned = given;
  turned.linear() = given.linear() * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const JointVector& home = r.cfg.pick.home_joints;
  std::vector<JointVector> pre;
  for (const Pose& g : {given, turned}) {
    PickPlan p;
    std::string step;
    ASSERT_TRUE(r.seq.plan(g, home, p, step).ok) << step;
    pre.push_back(p.to_pregrasp.q.back());
    EXPECT_NEAR(pre.back()[5], home[5], 1e-6);
    EXPECT_LT((p.grasp.translation() - g.translation()).norm(), 1e-12);
    EXPECT_LT((p.grasp.linear().col(2) - g.linear().col(2)).norm(), 1e-9);
    EXPECT_NEAR(p.to_place.q.back()[5], home[5], 1e-12);
    EXPECT_LT((p.to_home.q.back() - p.to_home.q.front()).cwiseAbs().maxCoeff(), 1e-9);  // no return move
    const Pose at_bin = r.m->fk(p.to_place.q.back());
    EXPECT_LT((at_bin.translation() - r.cfg.pick.place_position).norm(), 1e-6);
    EXPECT_LT((at_bin.linear().col(2) - Eigen::Vector3d(0, 0, -1)).norm(), 1e-6);
  }
  EXPECT_LT((pre[0] - pre[1]).cwiseAbs().maxCoeff(), 1e-6);
}

// A wrist turn between the lift's end and home longer than the carry's other joint moves is
// split halfway, so that neither the carry nor the return turns it by the whole difference.
TEST(Pick, ALongWristTurnIsSplitBetweenCarryAndReturn) {
  Rig r;
  JointVector start = r.cfg.pick.home_joints;
  start[5] += 3.0;  // e.g. left there by an operator's jog
  PickPlan p;
  std::string step;
  ASSERT_TRUE(r.seq.plan(down(0.5, 0.05, 0.05), start, p, step).ok) << step;
  const double q6_lift = p.lift_line.q.back()[5], q6_home = r.cfg.pick.home_joints[5];
  EXPECT_NEAR(q6_lift, start[5], 0.05);
  EXPECT_NEAR(p.to_place.q.back()[5], 0.5 * (q6_lift + q6_home), 1e-9);
  const Pose at_bin = r.m->fk(p.to_place.q.back());
  EXPECT_LT((at_bin.translation() - r.cfg.pick.place_position).norm(), 1e-6);
  EXPECT_LT((at_bin.linear().col(2) - Eigen::Vector3d(0, 0, -1)).norm(), 1e-6);
}

TEST(Pick, TiltedBagIsApproachedAlongItsNormal) {
  Rig r;
  // 20 deg platform tilt about base y: tool z = -(surface normal).
  const Eigen::Quaterniond q = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX())) *
                               Eigen::Quaterniond(Eigen::AngleAxisd(20 * M_PI / 180, Eigen::Vector3d::UnitY()));
  const Pose g = makePose(Eigen::Vector3d(0.55, -0.1, 0.08), q);
  const PickOutcome o = r.pick(g);
  ASSERT_TRUE(o.success) << o.cause << ": " << o.detail;
  EXPECT_LT((r.last_ctx.approach - g.linear().col(2)).norm(), 1e-9);
}

TEST(Pick, NoSealRetreatsAndReportsNoSeal) {
  Rig r;
  r.answer.sealed = false;
  r.answer.success = false;
  r.answer.vacuum_pressure = 0.0;
  r.answer.cause = Cause::kEdge;
  const PickOutcome o = r.pick(down(0.5, 0.0, 0.05));
  EXPECT_FALSE(o.success);
  EXPECT_EQ(o.cause, Cause::kNoSeal);
  EXPECT_EQ(o.failed_step, "seal");
  EXPECT_NE(o.detail.find("cause=edge"), std::string::npos) << o.detail;  // oracle's reason kept
  EXPECT_EQ(o.oracle_cause, Cause::kEdge);  // and as a field of its own
  ASSERT_EQ(o.records.size(), 1u);
  EXPECT_EQ(o.records[0].oracle_cause, Cause::kEdge);
  EXPECT_FALSE(r.sim.vacuumOn());
  const Eigen::Vector3d tcp = r.m->fk(r.sim.jointPositions()).translation();
  EXPECT_LT((tcp - Eigen::Vector3d(0.5, 0.0, 0.15)).norm(), 1e-6);  // back at pre-grasp
}

// After a failed seal the arm waits at the pre-grasp pose; the same grasp again starts
// there: its pre-grasp move has nothing to do (at rest), and the bag is contacted again.
TEST(Pick, TheSameGraspAgainStartsFromItsPreGrasp) {
  Rig r;
  r.answer.sealed = false;
  r.answer.success = false;
  r.answer.vacuum_pressure = 0.0;
  const Pose g = down(0.5, 0.0, 0.05);
  ASSERT_EQ(r.pick(g).cause, Cause::kNoSeal);
  const PickOutcome o = r.pick(g);
  EXPECT_EQ(o.cause, Cause::kNoSeal) << o.detail;
  EXPECT_EQ(o.failed_step, "seal");
  EXPECT_EQ(r.oracle_calls, 2);
}

TEST(Pick, WeakSealIsATimeout) {
  Rig r;
  r.answer.vacuum_pressure = 20000.0;  // between no_seal (5 kPa) and the threshold (30 kPa)
  const PickOutcome o = r.pick(down(0.5, 0.0, 0.05));
  EXPECT_EQ(o.cause, Cause::kTimeout);
  EXPECT_EQ(o.failed_step, "seal");
  EXPECT_EQ(o.oracle_cause, Cause::kNone);  // the oracle named no cause
}

TEST(Pick, SealLostInTransportStopsTheArm) {
  Rig r;
  r.answer.success = false;
  r.answer.cause = Cause::kMelting;
  r.answer.seal_lost_after = 0.6;
  const PickOutcome o = r.pick(down(0.5, 0.0, 0.05));
  EXPECT_FALSE(o.success);
  EXPECT_EQ(o.cause, Cause::kSealLost);
  EXPECT_EQ(o.oracle_cause, Cause::kMelting);
  EXPECT_TRUE(o.failed_step == "lift" || o.failed_step == "place") << o.failed_step;
  // Stopped: neither at the place pose nor home, and above the grasp.
  const Eigen::Vector3d tcp = r.m->fk(r.sim.jointPositions()).translation();
  EXPECT_GT((tcp - r.cfg.pick.place_position).norm(), 0.05);
  EXPECT_GT((r.sim.jointPositions() - r.cfg.pick.home_joints).norm(), 0.05);
  EXPECT_GT(tcp.z(), 0.05);
  EXPECT_FALSE(r.sim.vacuumOn());
}

TEST(Pick, RefusalsWithoutMotion) {
  struct Case { Pose g; Cause cause; };
  Pose nan = down(0.5, 0, 0.05);
  nan.translation().y() = std::nan("");
  const std::vector<Case> cases = {
      {down(0.88, 0.0, 0.05), Cause::kUnreachable},
      {down(0.5, 0.0, -0.02), Cause::kBelowTable},
      {down(0.5, 0.95, 0.30), Cause::kOutsideWorkspace},
      {down(0.0, 0.1095, 0.30), Cause::kSingular},   // wrist point on the joint-1 axis (shoulder)
      {down(0.50, 0.40, 0.30), Cause::kCollision},  // cup body against the camera post
      {nan, Cause::kInvalidInput},
  };
  for (const auto& c : cases) {
    Rig r;
    const JointVector q0 = r.sim.jointPositions();
    const PickOutcome o = r.pick(c.g);
    EXPECT_FALSE(o.success);
    EXPECT_EQ(o.cause, c.cause) << o.detail;
    EXPECT_FALSE(o.moved);
    EXPECT_TRUE(r.states.empty());
    EXPECT_EQ(r.oracle_calls, 0);
    EXPECT_LT((r.sim.jointPositions() - q0).norm(), 1e-15);
  }
}

TEST(Pick, FallbackPoseIsUsedWhenTheFirstCannotBePlanned) {
  Rig r;
  const PickOutcome o = r.seq.run({down(0.88, 0.0, 0.05), down(0.5, 0.0, 0.05)}, r.sim);
  ASSERT_TRUE(o.success) << o.detail;
  EXPECT_EQ(o.attempts, 2);
  EXPECT_EQ(o.grasp_index, 1);
}

TEST(Pick, OracleUnavailableIsABackendError) {
  Rig r;
  r.answer.ok = false;
  r.answer.error = "no service";
  const PickOutcome o = r.pick(down(0.5, 0.0, 0.05));
  EXPECT_EQ(o.cause, Cause::kBackendError);
  EXPECT_EQ(o.failed_step, "vacuum_on");
}

TEST(Config, BadValueIsRefusedNamingTheKey) {
  ControllerConfig c = config();
  c.pick.seal_timeout = -1;
  try {
    validateConfig(c);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("pick.seal_timeout"), std::string::npos) << e.what();
  }
  EXPECT_THROW(loadControllerConfig("/nonexistent.yaml"), std::runtime_error);
}

// Seal feedback: the oracle refuses a seal at y > 0.2 (an edge), seals elsewhere.
namespace {
OracleAnswer edgeRule(const VacuumContext& c) {
  OracleAnswer a;
  a.ok = true;
  if (c.cup_center.y() > 0.2) {
    a.cause = Cause::kEdge;
    a.detail = "fake: rim off the bag";
  } else {
    a.sealed = a.success = true;
    a.vacuum_pressure = 52000.0;
  }
  return a;
}
}  // namespace

TEST(SealRetry, FirstSealFailsSecondCandidateSucceeds) {
  Rig r;
  r.rule = edgeRule;
  const PickOutcome o = r.seq.run({down(0.5, 0.25, 0.05), down(0.5, 0.05, 0.05)}, r.sim, 3);
  ASSERT_TRUE(o.success) << o.cause << ": " << o.detail;
  EXPECT_EQ(o.grasp_index, 1);
  EXPECT_EQ(o.seal_attempts, 2);
  EXPECT_EQ(o.attempts, 2);
  EXPECT_EQ(r.oracle_calls, 2);
  ASSERT_EQ(o.records.size(), 2u);
  EXPECT_EQ(o.records[0].grasp_index, 0);
  EXPECT_EQ(o.records[0].cause, Cause::kNoSeal);
  EXPECT_EQ(o.records[0].step, "seal");
  EXPECT_TRUE(o.records[0].contact);
  EXPECT_LT(o.records[0].vacuum_pressure, 5000.0);
  EXPECT_NE(o.records[0].detail.find("cause=edge"), std::string::npos) << o.records[0].detail;
  EXPECT_EQ(o.records[1].grasp_index, 1);
  EXPECT_EQ(o.records[1].cause, Cause::kNone);
  EXPECT_GT(o.records[1].vacuum_pressure, 30000.0);
  EXPECT_LE(o.records[0].end_time, o.records[1].start_time + 1e-9);
  EXPECT_NEAR(o.records[1].end_time, o.cycle_time, 1e-9);
  // The second contact was at the second grasp, 1 cm pushed, and the arm ends at home.
  EXPECT_LT((r.last_ctx.cup_center - Eigen::Vector3d(0.5, 0.05, 0.05)).norm(), 1e-9);
  EXPECT_LT((r.sim.jointPositions() - r.cfg.pick.home_joints).norm(), 1e-6);
}

TEST(SealRetry, AttemptLimitAndDefaultNoRetry) {
  Rig r;
  r.rule = edgeRule;
  // Config default (1): the old behaviour, the first no_seal ends the pick.
  PickOutcome o = r.seq.run({down(0.5, 0.25, 0.05), down(0.5, 0.05, 0.05)}, r.sim);
  EXPECT_FALSE(o.success);
  EXPECT_EQ(o.cause, Cause::kNoSeal);
  EXPECT_EQ(o.seal_attempts, 1);
  EXPECT_EQ(r.oracle_calls, 1);
  // Two allowed, both on the edge: two contacts, then no_seal with both recorded.
  Rig r2;
  r2.rule = edgeRule;
  o = r2.seq.run({down(0.5, 0.25, 0.05), down(0.5, 0.22, 0.05), down(0.5, 0.05, 0.05)}, r2.sim, 2);
  EXPECT_FALSE(o.success);
  EXPECT_EQ(o.cause, Cause::kNoSeal);
  EXPECT_EQ(o.seal_attempts, 2);
  EXPECT_EQ(r2.oracle_calls, 2);
  ASSERT_EQ(o.records.size(), 2u);
  EXPECT_NE(o.detail.find("2 seal attempts"), std::string::npos) << o.detail;
  // An unplannable candidate between them is recorded and skipped.
  Rig r3;
  r3.rule = edgeRule;
  o = r3.seq.run({down(0.5, 0.25, 0.05), down(0.88, 0.0, 0.05), down(0.5, 0.0, 0.05)}, r3.sim, 3);
  ASSERT_TRUE(o.success) << o.detail;
  EXPECT_EQ(o.grasp_index, 2);
  ASSERT_EQ(o.records.size(), 3u);
  EXPECT_EQ(o.records[1].cause, Cause::kUnreachable);
  EXPECT_FALSE(o.records[1].contact);
}

// ---- Approach direction against the table: the cup axis within a cone of straight down.
namespace {
Pose tilted(double x, double y, double z, double tilt_deg) {  // cup axis tilt_deg from straight down
  const Eigen::Quaterniond q = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX())) *
                               Eigen::Quaterniond(Eigen::AngleAxisd(tilt_deg * M_PI / 180, Eigen::Vector3d::UnitY()));
  return makePose(Eigen::Vector3d(x, y, z), q);
}
}  // namespace

TEST(ApproachCone, CupPointingUpOrSidewaysIsRefusedBeforeAnyMotion) {
  const std::vector<Pose> bad = {
      makePose(Eigen::Vector3d(0.4, 0.2, 0.5), Eigen::Quaterniond(1, 0, 0, 0)),  // xyzw (0,0,0,1): cup up
      tilted(0.4, 0.2, 0.5, 135.0),  // 45 deg above the horizontal
      tilted(0.5, 0.0, 0.2, 90.0),   // horizontal
      tilted(0.5, 0.0, 0.2, 61.0),   // just outside the 60 deg default
  };
  for (const Pose& g : bad) {
    Rig r;
    int trajectories = 0;
    r.seq.on_trajectory = [&](const Trajectory&) { ++trajectories; };
    const PickOutcome o = r.pick(g);
    EXPECT_EQ(o.cause, Cause::kApproachNotDownward) << o.detail;
    EXPECT_EQ(o.failed_step, "grasp");
    EXPECT_FALSE(o.moved);
    EXPECT_EQ(trajectories, 0);
    EXPECT_TRUE(r.states.empty());  // the sim never advanced: no motion, no vacuum
    EXPECT_EQ(r.oracle_calls, 0);
  }
}

TEST(ApproachCone, LimitIsConfigurableAndValidated) {
  EXPECT_TRUE(checkApproachDirection(tilted(0, 0, 0, 44.0).linear().col(2), M_PI / 4).ok);
  EXPECT_EQ(checkApproachDirection(tilted(0, 0, 0, 46.0).linear().col(2), M_PI / 4).cause,
            Cause::kApproachNotDownward);
  Rig r;
  r.cfg.pick.max_approach_tilt = 10.0 * M_PI / 180;
  PickSequencer strict(r.m, r.cfg);
  const Pose g = tilted(0.55, -0.1, 0.08, 20.0);  // the 20 deg bag the default picks
  EXPECT_TRUE(r.seq.run({g}, r.sim).success);
  Rig r2;
  EXPECT_EQ(strict.run({g}, r2.sim).cause, Cause::kApproachNotDownward);
  for (double deg : {0.0, -5.0, 91.0, std::nan("")}) {
    ControllerConfig c = config();
    c.pick.max_approach_tilt = deg * M_PI / 180;
    try {
      validateConfig(c);
      ADD_FAILURE() << deg << " deg accepted";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("pick.max_approach_tilt_deg"), std::string::npos) << e.what();
    }
  }
  EXPECT_NEAR(config().pick.max_approach_tilt, 60.0 * M_PI / 180, 1e-12);  // from the YAML
}

// ---- State gate: no planning or motion from stale or implausible state.
namespace {
// The sim arm, with the state it reports and the failures of its motions scripted.
class ScriptedSim : public SimBackend {
 public:
  using SimBackend::SimBackend;
  double age = 0.0;
  bool plausible = true;
  JointVector offset = JointVector::Zero();
  std::function<void(const std::string&)> after_move;  // may change the fields above
  std::string fail_move;
  Cause fail_cause = Cause::kNone;  // this motion fails with this cause
  std::vector<std::string> executed;
  StateSample jointState() override {
    StateSample s;
    s.q = jointPositions() + offset;
    s.age = age;
    s.plausible = plausible;
    s.why = plausible ? "" : "scripted";
    return s;
  }
  Status execute(const Trajectory& t, const ExecOptions& o) override {
    if (t.name == fail_move) return Status::Fail(fail_cause, "scripted");
    executed.push_back(t.name);
    const Status s = SimBackend::execute(t, o);
    if (after_move) after_move(t.name);
    return s;
  }
};
struct GateRig {
  ControllerConfig cfg = config();
  PickSequencer seq{model(), cfg};
  int oracle_calls = 0;
  std::vector<bool> vacuum_cmds;
  ScriptedSim sim{SimConfig(), config().pick.home_joints, [this](const VacuumContext&) {
                    ++oracle_calls;
                    OracleAnswer a;
                    a.ok = a.sealed = a.success = true;
                    a.vacuum_pressure = 52000.0;
                    return a;
                  }};
  GateRig() {
    seq.on_vacuum = [this](bool on) { vacuum_cmds.push_back(on); };
  }
  PickOutcome pick() { return seq.run({down(0.5, 0.05, 0.05)}, sim); }
};
}  // namespace

TEST(StateGate, StaleOrImplausibleStateIsNotPlannedFrom) {
  struct Case { double age; bool plausible; JointVector offset; Cause cause; };
  JointVector elbow_out = JointVector::Zero();
  elbow_out[2] = 4.0;  // the elbow's limit is pi
  JointVector nan = JointVector::Zero();
  nan[4] = std::nan("");
  const std::vector<Case> cases = {
      {0.3, true, JointVector::Zero(), Cause::kStaleState},   // bound 0.25 s
      {std::numeric_limits<double>::infinity(), true, JointVector::Zero(), Cause::kStaleState},  // never had any
      {0.0, false, JointVector::Zero(), Cause::kImplausibleState},
      {0.0, true, elbow_out, Cause::kImplausibleState},
      {0.0, true, nan, Cause::kImplausibleState},
  };
  for (const auto& c : cases) {
    GateRig r;
    r.sim.age = c.age;
    r.sim.plausible = c.plausible;
    r.sim.offset = c.offset;
    const PickOutcome o = r.pick();
    EXPECT_EQ(o.cause, c.cause) << o.detail;
    EXPECT_EQ(o.failed_step, "state");
    EXPECT_FALSE(o.moved);
    EXPECT_TRUE(r.sim.executed.empty());
    EXPECT_EQ(r.oracle_calls, 0);
  }
  GateRig fresh;
  fresh.sim.age = 0.2;  // within the bound
  EXPECT_TRUE(fresh.pick().success);
}

TEST(StateGate, EachMotionChecksTheStateFirst) {
  // The state stops after the first motion: the approach is never sent.
  GateRig r;
  r.sim.after_move = [&](const std::string& name) {
    if (name == "pre_grasp") r.sim.age = 0.5;
  };
  PickOutcome o = r.pick();
  EXPECT_EQ(o.cause, Cause::kStaleState) << o.detail;
  EXPECT_EQ(o.failed_step, "approach");
  EXPECT_EQ(r.sim.executed, std::vector<std::string>{"pre_grasp"});
  EXPECT_EQ(r.oracle_calls, 0);
  // The arm is reported away from where the next motion starts: not sent either.
  GateRig m;
  m.sim.after_move = [&](const std::string& name) {
    if (name == "pre_grasp") m.sim.offset[0] = 0.05;
  };
  o = m.pick();
  EXPECT_EQ(o.cause, Cause::kStateMismatch) << o.detail;
  EXPECT_EQ(m.sim.executed, std::vector<std::string>{"pre_grasp"});
}

TEST(StateGate, StateLostWhileCarryingKeepsTheVacuumOn) {
  for (const std::string move : {"lift", "place"}) {
    for (const Cause cause : {Cause::kStateLost, Cause::kTimeout, Cause::kBackendError}) {
      GateRig r;
      r.sim.fail_move = move;
      r.sim.fail_cause = cause;
      const PickOutcome o = r.pick();
      EXPECT_EQ(o.cause, cause);
      EXPECT_EQ(o.failed_step, move);
      EXPECT_TRUE(r.sim.vacuumOn()) << move << " " << cause;  // the bag stays on the cup
      ASSERT_FALSE(r.vacuum_cmds.empty());
      EXPECT_TRUE(r.vacuum_cmds.back());
      EXPECT_NE(o.detail.find("vacuum kept ON"), std::string::npos) << o.detail;
    }
  }
  // A reported seal loss (nothing held) still releases, as before.
  GateRig s;
  s.sim.fail_move = "place";
  s.sim.fail_cause = Cause::kSealLost;
  EXPECT_EQ(s.pick().cause, Cause::kSealLost);
  EXPECT_FALSE(s.sim.vacuumOn());
}

TEST(StateGate, StaleAtTheSealReleasesOnTheTableWithoutMoving) {
  GateRig r;
  r.sim.after_move = [&](const std::string& name) {
    if (name == "approach") r.sim.age = 0.5;
  };
  const PickOutcome o = r.pick();
  EXPECT_EQ(o.cause, Cause::kStaleState) << o.detail;
  EXPECT_EQ(o.failed_step, "seal");
  EXPECT_EQ(r.sim.executed, (std::vector<std::string>{"pre_grasp", "approach"}));  // no lift, no retreat
  EXPECT_FALSE(r.sim.vacuumOn());  // the bag lies on the table: nothing is dropped
}

TEST(StateGate, MaxStateAgeIsValidated) {
  for (double v : {0.0, -0.1, 1.5, std::nan("")}) {
    ControllerConfig c = config();
    c.pick.max_state_age = v;
    try {
      validateConfig(c);
      ADD_FAILURE() << v << " accepted";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("pick.max_state_age"), std::string::npos) << e.what();
    }
  }
}

// ---- Release: leave the bin once the cup reads released, never while it may hold the bag.
namespace {
class StuckValveSim : public ScriptedSim {  // off is acknowledged, the cup keeps reading vacuum
 public:
  using ScriptedSim::ScriptedSim;
  bool stuck = false;
  double vacuumPressure() override { return stuck ? 40000.0 : ScriptedSim::vacuumPressure(); }
};
}  // namespace

TEST(Release, LeavesTheBinAsSoonAsTheCupReadsReleased) {
  Rig r;
  ASSERT_TRUE(r.pick(down(0.5, 0.05, 0.05)).success);
  // From vacuum off to the pick's end (home is the place pose: no move follows): the
  // pressure decays from 52 kPa with tau = 0.05 s and reads below 1 kPa after
  // 0.05 ln(52) = 0.198 s, not the 0.5 s deadline.
  std::size_t off = 0;
  for (std::size_t i = 1; i < r.states.size(); ++i)
    if (r.states[i - 1].vacuum_on && !r.states[i].vacuum_on) off = i;
  ASSERT_GT(off, 0u);
  for (std::size_t i = off; i < r.states.size(); ++i) EXPECT_EQ(r.states[i].qd.norm(), 0.0) << i;
  const double dwell = r.states.back().t - r.states[off].t;
  EXPECT_GT(dwell, 0.19);
  EXPECT_LT(dwell, 0.25);
}

TEST(Release, ACupThatStillReadsVacuumKeepsTheArmOverTheBin) {
  ControllerConfig cfg = config();
  PickSequencer seq{model(), cfg};
  std::vector<bool> cmds;
  seq.on_vacuum = [&](bool on) { cmds.push_back(on); };
  StuckValveSim sim{SimConfig(), cfg.pick.home_joints, [](const VacuumContext&) {
                      OracleAnswer a;
                      a.ok = a.sealed = a.success = true;
                      a.vacuum_pressure = 52000.0;
                      return a;
                    }};
  sim.after_move = [&](const std::string& name) {
    if (name == "place") sim.stuck = true;
  };
  const PickOutcome o = seq.run({down(0.5, 0.05, 0.05)}, sim);
  EXPECT_EQ(o.cause, Cause::kVacuumFault) << o.detail;
  EXPECT_EQ(o.failed_step, "release");
  EXPECT_NE(o.detail.find("the bag may hang on the cup"), std::string::npos) << o.detail;
  EXPECT_EQ(sim.executed.back(), "place");  // no move home
  ASSERT_FALSE(cmds.empty());
  EXPECT_FALSE(cmds.back());                // what was sent: off
  EXPECT_EQ(seq.vacuum().state(), VacuumState::Unknown);  // in doubt: no motion without a carry
}
