// The pick as a state machine: its states, the events a state ends with, and the one
// transition table that says where each event leads. PickSequencer::run walks it.
#pragma once
#include <string>
#include <vector>

namespace ur5sc {

enum class PickState {
  Plan,       // plan the next candidate from the current state (all motions, all checks)
  PreGrasp,   // joint move above the bag, along the grasp normal
  Approach,   // line onto the surface and the push past it
  VacuumOn,   // vacuum on (sim: the oracle is asked here)
  SealWait,   // poll the pressure until the seal threshold or the timeout
  Retreat,    // no seal: vacuum off, back to the pre-grasp pose; retry or give up
  Lift,       // line back along the normal, seal monitored
  Place,      // joint move to the bin, seal monitored
  Release,    // vacuum off over the bin
  Home,       // joint move home
  Succeeded,  // terminal
  Failed,     // terminal: the outcome names cause and step
};

enum class PickEvent {
  Ok,          // the state did its job
  Failed,      // the pick ends here (cause and step recorded)
  SealFailed,  // no seal in time (no_seal / timeout)
  Retry,       // seal feedback: another candidate is allowed
};

struct PickTransition {
  PickState from;
  PickEvent on;
  PickState to;
};

const std::vector<PickTransition>& pickTransitions();
// The state `on` leads to from `from`; throws std::logic_error for a pair not in the table.
PickState nextState(PickState from, PickEvent on);
bool isTerminal(PickState s);
std::string stateName(PickState s);
std::vector<PickState> allPickStates();

}  // namespace ur5sc
