// The pick's transition table: deterministic, every state's exits, every state
// reachable from the start, and from every state a terminal state (no dead states).
#include <gtest/gtest.h>
#include <map>
#include <set>
#include <stdexcept>
#include "ur5_suction_control/pick_states.h"

using namespace ur5sc;
using S = PickState;
using E = PickEvent;

namespace {
std::set<S> reachableFrom(S start) {
  std::set<S> seen{start};
  std::vector<S> todo{start};
  while (!todo.empty()) {
    const S s = todo.back();
    todo.pop_back();
    for (const auto& t : pickTransitions())
      if (t.from == s && seen.insert(t.to).second) todo.push_back(t.to);
  }
  return seen;
}
std::map<E, S> exits(S s) {
  std::map<E, S> out;
  for (const auto& t : pickTransitions())
    if (t.from == s) out[t.on] = t.to;
  return out;
}
}  // namespace

TEST(PickStates, TheTableIsDeterministic) {
  std::set<std::pair<int, int>> keys;
  for (const auto& t : pickTransitions())
    EXPECT_TRUE(keys.insert({static_cast<int>(t.from), static_cast<int>(t.on)}).second)
        << stateName(t.from) << " has two transitions on one event";
}

TEST(PickStates, EveryStatesExits) {
  const std::map<S, std::map<E, S>> expected = {
      {S::Plan, {{E::Ok, S::PreGrasp}, {E::Failed, S::Failed}}},
      {S::PreGrasp, {{E::Ok, S::Approach}, {E::Failed, S::Failed}}},
      {S::Approach, {{E::Ok, S::VacuumOn}, {E::Failed, S::Failed}}},
      {S::VacuumOn, {{E::Ok, S::SealWait}, {E::Failed, S::Failed}}},
      {S::SealWait, {{E::Ok, S::Lift}, {E::SealFailed, S::Retreat}, {E::Failed, S::Failed}}},
      {S::Retreat, {{E::Retry, S::Plan}, {E::Failed, S::Failed}}},
      {S::Lift, {{E::Ok, S::Place}, {E::Failed, S::Failed}}},
      {S::Place, {{E::Ok, S::Release}, {E::Failed, S::Failed}}},
      {S::Release, {{E::Ok, S::Home}, {E::Failed, S::Failed}}},
      {S::Home, {{E::Ok, S::Succeeded}, {E::Failed, S::Failed}}},
      {S::Succeeded, {}},
      {S::Failed, {}},
  };
  for (const S s : allPickStates()) {
    ASSERT_TRUE(expected.count(s)) << stateName(s);
    EXPECT_EQ(exits(s), expected.at(s)) << stateName(s);
    for (const auto& [e, to] : expected.at(s)) EXPECT_EQ(nextState(s, e), to) << stateName(s);
  }
}

TEST(PickStates, NoDeadStates) {
  const std::set<S> from_start = reachableFrom(S::Plan);
  for (const S s : allPickStates()) {
    EXPECT_TRUE(from_start.count(s)) << stateName(s) << " is never reached";
    EXPECT_EQ(isTerminal(s), exits(s).empty()) << stateName(s);
    const std::set<S> ahead = reachableFrom(s);
    EXPECT_TRUE(ahead.count(S::Failed) || s == S::Succeeded) << stateName(s) << " cannot fail";
    if (!isTerminal(s)) EXPECT_TRUE(ahead.count(S::Succeeded)) << stateName(s) << " cannot succeed";
  }
}

TEST(PickStates, AnEventAStateDoesNotHaveIsALogicError) {
  EXPECT_THROW(nextState(S::Plan, E::SealFailed), std::logic_error);
  EXPECT_THROW(nextState(S::Succeeded, E::Ok), std::logic_error);
  EXPECT_EQ(stateName(S::SealWait), "seal_wait");
}
