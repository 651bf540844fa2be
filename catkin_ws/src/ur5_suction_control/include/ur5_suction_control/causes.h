// Cause names <-> bag_msgs/PickCause codes. The table is generated at build time from
// bag_msgs/msg/PickCause.msg, the one list of causes, so the core stays ROS-free and
// the C++ and Python sides cannot drift apart.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace ur5sc {

constexpr std::uint8_t kCauseNone = 0;       // "" (success)
constexpr std::uint8_t kCauseUnknown = 255;  // a name that is not listed

std::uint8_t causeCode(const std::string& name);  // kCauseUnknown for a name not listed
std::string causeName(std::uint8_t code);         // "unknown" for a code not listed
std::vector<std::string> causeNames();            // every listed name, "" included

}  // namespace ur5sc
