// A sim arm that records every vacuum command and every motion with the vacuum as it
// stood, and whose vacuum commands and motions can be made to fail or throw; and a
// sequencer rig that records what it published.
#pragma once
#include <stdexcept>
#include "test_common.h"
#include "ur5_suction_control/sim_backend.h"

namespace ur5sc_test {

class RecordingSim : public ur5sc::SimBackend {
 public:
  using SimBackend::SimBackend;
  struct Move {
    std::string name;
    bool vacuum_maybe_on;  // the valve was commanded on, or switching it off had failed
    bool holding;          // sent as a carry
  };
  std::vector<bool> sent;       // every vacuum command, in order
  bool fail_on = false;         // setVacuum(true) fails without an answer (link drop mid-command)
  bool fail_off = false;        // setVacuum(false) fails (link down)
  std::string throw_in;         // this motion throws
  std::string fail_off_after;   // every setVacuum(false) fails once this motion was sent
  std::string fail_move;
  ur5sc::Cause fail_cause = ur5sc::Cause::kNone;
  std::vector<Move> moves;
  bool maybe_on = false;

  ur5sc::Status setVacuum(bool on) override {
    sent.push_back(on);
    if (on) maybe_on = true;  // from here on the valve may be open, whatever the answer
    if (on && fail_on) return ur5sc::Status::Fail(ur5sc::Cause::kBackendError, "scripted: link dropped during the command");
    if (!on && fail_off) return ur5sc::Status::Fail(ur5sc::Cause::kBackendError, "scripted: link down");
    const ur5sc::Status s = SimBackend::setVacuum(on);
    if (!on && s.ok) maybe_on = false;
    return s;
  }
  ur5sc::Status execute(const ur5sc::Trajectory& t, const ur5sc::ExecOptions& o) override {
    moves.push_back({t.name, maybe_on, o.holding});
    if (t.name == fail_off_after) fail_off = true;
    if (t.name == throw_in) throw std::runtime_error("scripted throw in " + t.name);
    if (t.name == fail_move) return ur5sc::Status::Fail(fail_cause, "scripted");
    return SimBackend::execute(t, o);
  }
  std::vector<std::string> moveNames() const {
    std::vector<std::string> n;
    for (const auto& m : moves) n.push_back(m.name);
    return n;
  }
  // Motions sent without a bag while the valve may have been open.
  std::vector<std::string> movesWithVacuumWithoutBag() const {
    std::vector<std::string> n;
    for (const auto& m : moves)
      if (m.vacuum_maybe_on && !m.holding) n.push_back(m.name);
    return n;
  }
};

inline ur5sc::OracleAnswer sealing(const ur5sc::VacuumContext&) {
  ur5sc::OracleAnswer a;
  a.ok = a.sealed = a.success = true;
  a.vacuum_pressure = 52000.0;
  return a;
}

struct VacuumRig {
  ur5sc::ControllerConfig cfg = config();
  ur5sc::PickSequencer seq{model(), cfg};
  std::vector<bool> published;  // what the sequencer published as the suction command
  std::function<ur5sc::OracleAnswer(const ur5sc::VacuumContext&)> oracle = sealing;
  RecordingSim sim{ur5sc::SimConfig(), config().pick.home_joints,
                   [this](const ur5sc::VacuumContext& c) { return oracle(c); }};
  VacuumRig() {
    seq.on_vacuum = [this](bool on) { published.push_back(on); };
  }
  ur5sc::PickOutcome pick(double y = 0.05) { return seq.run({down(0.5, y, 0.05)}, sim); }
};

}  // namespace ur5sc_test
