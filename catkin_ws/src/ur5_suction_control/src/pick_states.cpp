#include "ur5_suction_control/pick_states.h"
#include <stdexcept>

namespace ur5sc {

const std::vector<PickTransition>& pickTransitions() {
  using S = PickState;
  using E = PickEvent;
  static const std::vector<PickTransition> table = {
      {S::Plan, E::Ok, S::PreGrasp},        {S::Plan, E::Failed, S::Failed},
      {S::PreGrasp, E::Ok, S::Approach},    {S::PreGrasp, E::Failed, S::Failed},
      {S::Approach, E::Ok, S::VacuumOn},    {S::Approach, E::Failed, S::Failed},
      {S::VacuumOn, E::Ok, S::SealWait},    {S::VacuumOn, E::Failed, S::Failed},
      {S::SealWait, E::Ok, S::Lift},        {S::SealWait, E::SealFailed, S::Retreat},
      {S::SealWait, E::Failed, S::Failed},  // state not current: vacuum off, arm stays
      {S::Retreat, E::Retry, S::Plan},      {S::Retreat, E::Failed, S::Failed},
      {S::Lift, E::Ok, S::Place},           {S::Lift, E::Failed, S::Failed},
      {S::Place, E::Ok, S::Release},        {S::Place, E::Failed, S::Failed},
      {S::Release, E::Ok, S::Home},         {S::Release, E::Failed, S::Failed},
      {S::Home, E::Ok, S::Succeeded},       {S::Home, E::Failed, S::Failed},
  };
  return table;
}

PickState nextState(PickState from, PickEvent on) {
  for (const auto& t : pickTransitions())
    if (t.from == from && t.on == on) return t.to;
  throw std::logic_error("pick: no transition from " + stateName(from) + " on event " +
                         std::to_string(static_cast<int>(on)));
}

bool isTerminal(PickState s) { return s == PickState::Succeeded || s == PickState::Failed; }

std::string stateName(PickState s) {
  static const char* names[] = {"plan", "pre_grasp", "approach", "vacuum_on", "seal_wait", "retreat",
                                "lift", "place", "release", "home", "succeeded", "failed"};
  return names[static_cast<int>(s)];
}

std::vector<PickState> allPickStates() {
  std::vector<PickState> out;
  for (int i = 0; i <= static_cast<int>(PickState::Failed); ++i) out.push_back(static_cast<PickState>(i));
  return out;
}

}  // namespace ur5sc
