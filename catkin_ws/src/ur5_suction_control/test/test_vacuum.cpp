// The vacuum has one owner: the suction command published is each command the backend
// was sent, no motion is sent without a bag while the valve may be open, and every
// failure after contact ends with the vacuum off unless a bag is carried.
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>
#include "ur5_suction_control/urscript_backend.h"
#include "vacuum_rig.h"

using namespace ur5sc;
using namespace ur5sc_test;

namespace {
OracleAnswer unavailable(const VacuumContext&) {
  OracleAnswer a;
  a.error = "service 'check_grasp' not available";
  return a;
}
OracleAnswer noSeal(const VacuumContext&) {
  OracleAnswer a;
  a.ok = true;
  a.cause = Cause::kEdge;
  return a;
}
void expectPublishedWhatWasSent(const VacuumRig& r) {
  EXPECT_EQ(r.published, r.sim.sent);
  EXPECT_TRUE(r.sim.movesWithVacuumWithoutBag().empty())
      << "first: " << (r.sim.movesWithVacuumWithoutBag().empty() ? "" : r.sim.movesWithVacuumWithoutBag()[0]);
}
}  // namespace

TEST(VacuumOwner, OracleUnavailableTurnsTheVacuumOffAndBacksOff) {
  VacuumRig r;
  r.oracle = unavailable;
  const PickOutcome o = r.pick();
  EXPECT_EQ(o.cause, Cause::kBackendError);
  EXPECT_EQ(o.failed_step, "vacuum_on");
  ASSERT_FALSE(r.published.empty());
  EXPECT_FALSE(r.published.back()) << o.detail;  // suction_command ends False
  EXPECT_FALSE(r.sim.vacuumOn());
  // Off the bag along the normal with the vacuum off, not left pressed 10 mm into it.
  EXPECT_EQ(r.sim.moveNames(), (std::vector<std::string>{"pre_grasp", "approach", "retreat"}));
  expectPublishedWhatWasSent(r);
  // The next pick moves without the vacuum and succeeds.
  r.oracle = sealing;
  const PickOutcome next = r.pick();
  EXPECT_TRUE(next.success) << next.cause << ": " << next.detail;
  expectPublishedWhatWasSent(r);
}

TEST(VacuumOwner, LinkDropDuringVacuumOnWithOffRefusedStopsAllMotion) {
  // URScript: the link drops while set_digital_out(.., True) is sent, and stays down.
  VacuumRig r;
  r.sim.fail_on = r.sim.fail_off = true;
  PickOutcome o = r.pick();
  EXPECT_EQ(o.cause, Cause::kBackendError);
  EXPECT_EQ(o.failed_step, "vacuum_on");
  EXPECT_NE(o.detail.find("state is unknown"), std::string::npos) << o.detail;
  EXPECT_EQ(r.sim.moveNames(), (std::vector<std::string>{"pre_grasp", "approach"}));  // no retreat in doubt
  EXPECT_EQ(r.sim.sent, (std::vector<bool>{true, false}));
  // The next pick tries to switch it off first; refused: no motion at all.
  r.sim.fail_on = false;
  o = r.pick();
  EXPECT_EQ(o.cause, Cause::kVacuumFault) << o.detail;
  EXPECT_EQ(o.failed_step, "vacuum");
  EXPECT_FALSE(o.moved);
  EXPECT_EQ(r.sim.moves.size(), 2u);
  expectPublishedWhatWasSent(r);
  // Link back: the vacuum is confirmed off, then the pick runs.
  r.sim.fail_off = false;
  o = r.pick();
  EXPECT_TRUE(o.success) << o.cause << ": " << o.detail;
  expectPublishedWhatWasSent(r);
}

TEST(VacuumOwner, NoSealWithOffRefusedDoesNotRetreat) {
  VacuumRig r;
  r.oracle = noSeal;
  r.sim.fail_off = true;
  const PickOutcome o = r.pick();
  EXPECT_EQ(o.cause, Cause::kVacuumFault) << o.detail;
  EXPECT_EQ(o.failed_step, "seal");
  EXPECT_EQ(r.sim.moveNames(), (std::vector<std::string>{"pre_grasp", "approach"}));
  expectPublishedWhatWasSent(r);
}

TEST(VacuumOwner, ReleaseRefusedKeepsTheArmOverTheBin) {
  VacuumRig r;
  r.sim.fail_off_after = "place";
  const PickOutcome o = r.pick();
  EXPECT_EQ(o.cause, Cause::kVacuumFault) << o.detail;
  EXPECT_EQ(o.failed_step, "release");
  EXPECT_EQ(r.sim.moveNames(), (std::vector<std::string>{"pre_grasp", "approach", "lift", "place"}));
  // The next pick does not move while the vacuum is in doubt.
  const PickOutcome next = r.pick();
  EXPECT_EQ(next.cause, Cause::kVacuumFault);
  EXPECT_EQ(r.sim.moves.size(), 4u);
  expectPublishedWhatWasSent(r);
}

TEST(VacuumOwner, EveryPathPublishesWhatTheBackendWasSent) {
  for (int path = 0; path < 4; ++path) {
    VacuumRig r;
    if (path == 1) r.oracle = noSeal;
    if (path == 2) r.sim.fail_move = "place", r.sim.fail_cause = Cause::kSealLost;
    if (path == 3) r.sim.fail_move = "approach", r.sim.fail_cause = Cause::kTimeout;
    r.pick();
    expectPublishedWhatWasSent(r);
    EXPECT_TRUE(r.published.empty() || !r.published.back()) << "path " << path;
    EXPECT_FALSE(r.sim.vacuumOn()) << "path " << path;
  }
}

TEST(PickThrows, OracleThatThrowsEndsThePickWithTheVacuumOff) {
  VacuumRig r;
  r.oracle = [](const VacuumContext&) -> OracleAnswer { throw std::runtime_error("oracle client blew up"); };
  PickOutcome o;
  ASSERT_NO_THROW(o = r.pick());
  EXPECT_EQ(o.cause, Cause::kPickException);
  EXPECT_EQ(o.failed_step, "vacuum_on");
  EXPECT_NE(o.detail.find("oracle client blew up"), std::string::npos) << o.detail;
  ASSERT_FALSE(r.published.empty());
  EXPECT_FALSE(r.published.back());
  expectPublishedWhatWasSent(r);
}

TEST(PickThrows, ThrowBeforeContactLeavesTheVacuumUntouched) {
  VacuumRig r;
  r.sim.throw_in = "approach";
  PickOutcome o;
  ASSERT_NO_THROW(o = r.pick());
  EXPECT_EQ(o.cause, Cause::kPickException);
  EXPECT_EQ(o.failed_step, "approach");
  EXPECT_TRUE(r.sim.sent.empty());
}

// ---- A carry that fails holds the bag: the vacuum stays on and no pick starts until
// the operator releases it.
TEST(VacuumHeld, FailedCarryRefusesTheNextPickUntilReleased) {
  for (const std::string how : {"state_lost", "throw"}) {
    VacuumRig r;
    if (how == "throw")
      r.sim.throw_in = "place";
    else
      r.sim.fail_move = "place", r.sim.fail_cause = Cause::kStateLost;
    PickOutcome o = r.pick();
    EXPECT_EQ(o.cause, how == "throw" ? Cause::kPickException : Cause::kStateLost);
    EXPECT_EQ(o.failed_step, "place");
    EXPECT_TRUE(r.sim.vacuumOn()) << how;
    EXPECT_TRUE(r.published.back());
    EXPECT_NE(o.detail.find("vacuum kept ON"), std::string::npos) << o.detail;
    EXPECT_TRUE(r.seq.vacuum().held());
    const size_t moves = r.sim.moves.size();
    o = r.pick();
    EXPECT_EQ(o.cause, Cause::kVacuumHeld) << how;
    EXPECT_EQ(o.failed_step, "vacuum");
    EXPECT_FALSE(o.moved);
    EXPECT_EQ(r.sim.moves.size(), moves);
    EXPECT_TRUE(r.sim.vacuumOn());  // still holding
    // The operator has put the bag down.
    r.sim.throw_in = r.sim.fail_move = "";
    EXPECT_TRUE(r.seq.releaseVacuum(r.sim).ok);
    EXPECT_FALSE(r.sim.vacuumOn());
    EXPECT_FALSE(r.published.back());
    o = r.pick();
    EXPECT_TRUE(o.success) << how << ": " << o.cause << ": " << o.detail;
    expectPublishedWhatWasSent(r);
  }
}

TEST(VacuumHeld, ReleaseRefusedByTheBackendIsAVacuumFault) {
  VacuumRig r;
  r.sim.fail_move = "lift";
  r.sim.fail_cause = Cause::kTimeout;
  r.pick();
  r.sim.fail_off = true;
  const Status s = r.seq.releaseVacuum(r.sim);
  EXPECT_EQ(s.cause, Cause::kVacuumFault);
  EXPECT_EQ(r.seq.vacuum().state(), VacuumState::Unknown);
  EXPECT_FALSE(r.seq.vacuum().held());
  const PickOutcome o = r.pick();  // tries off again: still refused, no motion
  EXPECT_EQ(o.cause, Cause::kVacuumFault);
  EXPECT_FALSE(o.moved);
  expectPublishedWhatWasSent(r);
}

// ---- The same on the URScript backend: the script link is down when set_digital_out
// (.., True) is sent.
namespace {
int unusedPort() {  // bound, then closed: nothing listens there
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof(a);
  ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a));
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  ::close(fd);
  return ntohs(a.sin_port);
}
}  // namespace

TEST(VacuumOwner, UrScriptLinkDownDuringVacuumOnLeavesTheVacuumUnknown) {
  UrScriptConfig uc;
  uc.host = "127.0.0.1";
  uc.script_port = unusedPort();
  uc.rt_port = unusedPort();
  UrScriptBackend ur(uc);
  std::vector<bool> published;
  const std::function<void(bool)> listener = [&](bool on) { published.push_back(on); };
  VacuumSwitch vacuum(listener);
  const Status s = vacuum.on(ur);
  EXPECT_EQ(s.cause, Cause::kBackendError);
  EXPECT_NE(s.detail.find("state is unknown"), std::string::npos) << s.detail;
  EXPECT_EQ(vacuum.state(), VacuumState::Unknown);
  EXPECT_EQ(published, (std::vector<bool>{true, false}));  // both commands, as sent
  EXPECT_EQ(vacuum.off(ur).cause, Cause::kVacuumFault);
}

// ---- Every fault at every step, then the next pick: never a motion without a bag while
// the valve may be open, and what was published is what was sent.
TEST(VacuumOwner, NoFaultAtAnyStepLeavesTheVacuumOnForAMotionWithoutABag) {
  const std::vector<std::string> moves = {"pre_grasp", "approach", "retreat", "lift", "place", "home"};
  std::vector<std::function<void(VacuumRig&)>> faults = {
      [](VacuumRig& r) { r.oracle = unavailable; },
      [](VacuumRig& r) { r.oracle = noSeal; },
      [](VacuumRig& r) { r.oracle = [](const VacuumContext&) -> OracleAnswer { throw std::runtime_error("x"); }; },
      [](VacuumRig& r) { r.sim.fail_on = true; },
      [](VacuumRig& r) { r.sim.fail_on = r.sim.fail_off = true; },
  };
  for (const auto& m : moves) {
    faults.push_back([m](VacuumRig& r) { r.sim.throw_in = m; });
    faults.push_back([m](VacuumRig& r) { r.sim.fail_off_after = m; });
    for (const Cause cause : {Cause::kTimeout, Cause::kStateLost, Cause::kSealLost, Cause::kBackendError})
      faults.push_back([m, cause](VacuumRig& r) { r.sim.fail_move = m, r.sim.fail_cause = cause; });
  }
  int scenarios = 0;
  for (size_t i = 0; i < faults.size(); ++i) {
    for (bool no_seal_first : {false, true}) {
      VacuumRig r;
      if (no_seal_first) r.oracle = noSeal;  // so that the retreat runs
      faults[i](r);
      r.pick();
      r.pick();  // the next pick, with the fault still there
      r.sim.fail_on = r.sim.fail_off = false;
      r.sim.throw_in = r.sim.fail_move = r.sim.fail_off_after = "";
      r.oracle = sealing;
      if (r.seq.vacuum().held()) EXPECT_TRUE(r.seq.releaseVacuum(r.sim).ok);
      const PickOutcome last = r.pick();  // faults gone: the cell works again
      EXPECT_TRUE(last.success) << "fault " << i << ": " << last.cause << ": " << last.detail;
      EXPECT_EQ(r.published, r.sim.sent) << "fault " << i;
      EXPECT_EQ(r.sim.movesWithVacuumWithoutBag(), std::vector<std::string>()) << "fault " << i;
      ++scenarios;
    }
  }
  EXPECT_EQ(scenarios, 2 * (5 + 6 * 6));
}
