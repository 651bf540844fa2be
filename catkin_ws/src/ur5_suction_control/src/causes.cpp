#include "ur5_suction_control/causes.h"

namespace ur5sc {
namespace {
struct CauseEntry {
  const char* name;
  std::uint8_t code;
};
constexpr CauseEntry kCauses[] = {
#include "cause_table.inc"
};
}  // namespace

std::uint8_t causeCode(const std::string& name) {
  for (const auto& c : kCauses)
    if (name == c.name) return c.code;
  return kCauseUnknown;
}

std::string causeName(std::uint8_t code) {
  for (const auto& c : kCauses)
    if (code == c.code) return c.name;
  return "unknown";
}

std::vector<std::string> causeNames() {
  std::vector<std::string> out;
  for (const auto& c : kCauses) out.push_back(c.name);
  return out;
}

}  // namespace ur5sc
