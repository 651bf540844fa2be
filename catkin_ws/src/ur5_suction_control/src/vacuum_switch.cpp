#include "ur5_suction_control/vacuum_switch.h"

namespace ur5sc {

// A backend that throws leaves the valve in doubt: Unknown, told, and the throw goes on.
Status VacuumSwitch::send(Backend& b, bool on) {
  Status s;
  try {
    s = b.setVacuum(on);
  } catch (...) {
    state_ = VacuumState::Unknown;
    if (listener_) listener_(on);
    throw;
  }
  if (s.ok)
    state_ = on ? VacuumState::On : VacuumState::Off;
  else if (!on || state_ != VacuumState::Off)
    state_ = VacuumState::Unknown;
  if (listener_) listener_(on);
  return s;
}

Status VacuumSwitch::on(Backend& b) {
  Status s = send(b, true);
  if (s.ok) return s;
  const Status off_again = send(b, false);
  s.detail += off_again.ok ? "; vacuum switched off again"
                           : "; switching the vacuum off again failed (" + causeName(off_again.cause) + ": " +
                                 off_again.detail + "): its state is unknown";
  return s;
}

Status VacuumSwitch::off(Backend& b) {
  held_ = false;  // off is meant: whatever the answer, no bag is held for any more
  const Status s = send(b, false);
  if (s.ok) return s;
  return Status::Fail(Cause::kVacuumFault, "the backend refused to switch the vacuum off (" + causeName(s.cause) +
                                               ": " + s.detail + "); its state is unknown, no motion without a bag");
}

std::string VacuumSwitch::describe() const {
  switch (state_) {
    case VacuumState::Off: return "off";
    case VacuumState::On: return held_ ? "on (holding a bag)" : "on";
    default: return "unknown";
  }
}

}  // namespace ur5sc
