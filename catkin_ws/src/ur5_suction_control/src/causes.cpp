#include "ur5_suction_control/causes.h"

namespace ur5sc {
namespace {
struct CauseEntry {
  const char* name;
  Cause cause;
};
constexpr CauseEntry kCauses[] = {
#include "cause_table.inc"
};
}  // namespace

std::string causeName(Cause cause) {
  for (const auto& c : kCauses)
    if (cause == c.cause) return c.name;
  return "unknown";
}

Cause causeFromName(const std::string& name) {
  for (const auto& c : kCauses)
    if (name == c.name) return c.cause;
  return Cause::kUnknown;
}

Cause causeFromCode(std::uint8_t code) {
  for (const auto& c : kCauses)
    if (code == causeCode(c.cause)) return c.cause;
  return Cause::kUnknown;
}

std::vector<Cause> allCauses() {
  std::vector<Cause> out;
  for (const auto& c : kCauses) out.push_back(c.cause);
  return out;
}

}  // namespace ur5sc
