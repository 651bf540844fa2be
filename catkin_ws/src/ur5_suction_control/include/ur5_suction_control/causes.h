// The causes a pick can end with. The type Cause (pick_cause.h) and its name table are
// generated at build time from bag_msgs/msg/PickCause.msg, the one list of causes, so the
// core stays ROS-free and the C++ and Python sides cannot drift apart. The core carries
// a Cause; its name is made here and nowhere else (logs, the pick result's cause text).
#pragma once
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>
#include "ur5_suction_control/pick_cause.h"

namespace ur5sc {

// A cause's name: its PickCause constant in lower case, "" for kNone; "unknown" for a
// value that names no constant.
std::string causeName(Cause cause);
inline std::uint8_t causeCode(Cause cause) { return static_cast<std::uint8_t>(cause); }
// The cause a name (from a message, e.g. the seal oracle's answer) stands for; kUnknown
// for a name not listed.
Cause causeFromName(const std::string& name);
// The cause a code stands for; kUnknown for a code not listed.
Cause causeFromCode(std::uint8_t code);
std::vector<Cause> allCauses();  // every listed cause, kNone included, in the file's order

inline std::ostream& operator<<(std::ostream& os, Cause cause) {  // gtest prints names
  return os << (cause == Cause::kNone ? "none" : causeName(cause));
}

}  // namespace ur5sc
