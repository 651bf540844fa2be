// Deadlines for calls without one of their own (DeadlineCaller), and a seal oracle that
// never answers: the pick ends within the deadline with oracle_timeout, the vacuum off,
// and the next pick runs.
#include <gtest/gtest.h>
#include <chrono>
#include "ur5_suction_control/deadline_call.h"
#include "vacuum_rig.h"

using namespace ur5sc;
using namespace ur5sc_test;

namespace {
double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
// A call that blocks until the test lets it go (a service that never answers).
struct Gate {
  std::shared_ptr<std::mutex> mu = std::make_shared<std::mutex>();
  std::shared_ptr<std::condition_variable> cv = std::make_shared<std::condition_variable>();
  std::shared_ptr<bool> open = std::make_shared<bool>(false);
  std::function<int()> blocked(int value) const {
    auto m = mu;
    auto c = cv;
    auto o = open;
    return [m, c, o, value]() {
      std::unique_lock<std::mutex> lk(*m);
      c->wait(lk, [&] { return *o; });
      return value;
    };
  }
  void release() {
    {
      std::lock_guard<std::mutex> lk(*mu);
      *open = true;
    }
    cv->notify_all();
  }
};
}  // namespace

TEST(DeadlineCaller, AnsweredCallReturnsItsValue) {
  DeadlineCaller<int> caller;
  int out = 0;
  EXPECT_EQ(caller.call([] { return 7; }, 1.0, out), DeadlineOutcome::Answered);
  EXPECT_EQ(out, 7);
  EXPECT_EQ(caller.running(), 0);
}

TEST(DeadlineCaller, CallThatNeverReturnsTimesOutAtItsDeadline) {
  DeadlineCaller<int> caller(2);
  Gate gate;
  int out = 0;
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(caller.call(gate.blocked(1), 0.2, out), DeadlineOutcome::TimedOut);
  const double waited = since(t0);
  EXPECT_GE(waited, 0.2);
  EXPECT_LT(waited, 0.4);
  EXPECT_EQ(out, 0);
  EXPECT_EQ(caller.call(gate.blocked(2), 0.05, out), DeadlineOutcome::TimedOut);
  // Two abandoned calls still wait for their server: the next is refused at once.
  const auto t1 = std::chrono::steady_clock::now();
  EXPECT_EQ(caller.call([] { return 3; }, 1.0, out), DeadlineOutcome::Refused);
  EXPECT_LT(since(t1), 0.05);
  gate.release();  // the server answers late: the results are dropped, the threads end
  for (int i = 0; i < 100 && caller.running() > 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_EQ(caller.running(), 0);
  EXPECT_EQ(caller.call([] { return 4; }, 1.0, out), DeadlineOutcome::Answered);
  EXPECT_EQ(out, 4);
}

TEST(DeadlineCaller, WhatTheCallThrowsIsRethrownToTheCaller) {
  DeadlineCaller<int> caller;
  int out = 0;
  EXPECT_THROW(caller.call([]() -> int { throw std::runtime_error("boom"); }, 1.0, out), std::runtime_error);
  EXPECT_EQ(caller.running(), 0);
}

// The node asks the oracle through a DeadlineCaller (askOracle); here the same with an
// oracle that never answers.
TEST(OracleDeadline, OracleThatNeverAnswersEndsThePickWithTheVacuumOff) {
  VacuumRig r;
  Gate gate;
  DeadlineCaller<OracleAnswer> caller;
  const double deadline = 0.3;
  bool hang = true;
  r.oracle = [&](const VacuumContext& c) {
    OracleAnswer a;
    std::function<OracleAnswer()> work = [c] { return sealing(c); };
    if (hang) {
      auto blocked = gate.blocked(0);
      work = [blocked] {
        blocked();
        return OracleAnswer();
      };
    }
    if (caller.call(work, deadline, a) != DeadlineOutcome::Answered) {
      a = OracleAnswer();
      a.timed_out = true;
      a.error = "no answer within the deadline";
    }
    return a;
  };
  const auto t0 = std::chrono::steady_clock::now();
  PickOutcome o = r.pick();
  EXPECT_LT(since(t0), deadline + 2.0);  // the sim arm runs in simulated time
  EXPECT_EQ(o.cause, Cause::kOracleTimeout) << o.detail;
  EXPECT_EQ(o.failed_step, "vacuum_on");
  EXPECT_FALSE(r.published.back());
  EXPECT_FALSE(r.sim.vacuumOn());
  EXPECT_EQ(r.sim.moveNames(), (std::vector<std::string>{"pre_grasp", "approach", "retreat"}));
  EXPECT_TRUE(r.sim.movesWithVacuumWithoutBag().empty());
  hang = false;
  o = r.pick();
  EXPECT_TRUE(o.success) << o.cause << ": " << o.detail;
  gate.release();
}
