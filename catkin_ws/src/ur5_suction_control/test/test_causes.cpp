// The causes the controller carries (Cause, generated at build time) against
// bag_msgs/msg/PickCause.msg as it reads now: every constant of the file is one Cause
// with the same code, its name is the constant in lower case, and names and codes map
// back to the same Cause; nothing else is a cause.
#include <gtest/gtest.h>
#include <algorithm>
#include <cctype>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include "ur5_suction_control/causes.h"
#include "ur5_suction_control/types.h"

using namespace ur5sc;

namespace {
// name (lower case, "" for NONE) -> code, every `uint8 NAME = n` line of the file.
std::map<std::string, int> constantsOfTheMessage() {
  std::ifstream in(UR5SC_CAUSE_MSG);
  EXPECT_TRUE(in.good()) << "cannot read " << UR5SC_CAUSE_MSG;
  const std::regex constant(R"(^\s*uint8\s+([A-Z_]+)\s*=\s*([0-9]+))");
  std::map<std::string, int> out;
  std::smatch m;
  for (std::string line; std::getline(in, line);) {
    if (!std::regex_search(line, m, constant)) continue;
    std::string name = m[1];
    std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return std::tolower(c); });
    out[name == "none" ? "" : name] = std::stoi(m[2]);
  }
  return out;
}
}  // namespace

TEST(Causes, EveryConstantOfTheMessageIsACauseWithItsCode) {
  const auto constants = constantsOfTheMessage();
  ASSERT_GE(constants.size(), 40u);
  for (const auto& [name, code] : constants) {
    const Cause c = causeFromName(name);
    EXPECT_EQ(static_cast<int>(causeCode(c)), code) << "'" << name << "'";
    EXPECT_EQ(causeName(c), name);
    EXPECT_EQ(causeFromCode(static_cast<std::uint8_t>(code)), c) << code;
  }
}

TEST(Causes, EveryCauseIsAConstantOfTheMessage) {
  const auto constants = constantsOfTheMessage();
  const auto all = allCauses();
  EXPECT_EQ(all.size(), constants.size());
  std::set<int> codes;
  for (const Cause c : all) {
    const auto it = constants.find(causeName(c));
    ASSERT_NE(it, constants.end()) << causeName(c) << " is not in PickCause.msg";
    EXPECT_EQ(it->second, static_cast<int>(causeCode(c))) << causeName(c);
    codes.insert(causeCode(c));
  }
  EXPECT_EQ(codes.size(), all.size());  // no two causes share a code
}

TEST(Causes, TheEnumeratorsAreTheConstants) {
  // Spot checks that the generated enumerators carry the file's codes and names.
  EXPECT_EQ(causeCode(Cause::kNone), 0);
  EXPECT_EQ(causeName(Cause::kNone), "");
  EXPECT_EQ(causeCode(Cause::kNoSeal), 10);
  EXPECT_EQ(causeName(Cause::kNoSeal), "no_seal");
  EXPECT_EQ(causeName(Cause::kApproachNotDownward), "approach_not_downward");
  EXPECT_EQ(causeCode(Cause::kProtectiveStop), 40);
  EXPECT_EQ(causeCode(Cause::kUnknown), 255);
}

TEST(Causes, WhatIsNotListedIsUnknown) {
  EXPECT_EQ(causeFromName("not_a_cause"), Cause::kUnknown);
  EXPECT_EQ(causeFromName("NO_SEAL"), Cause::kUnknown);  // names are lower case
  EXPECT_EQ(causeFromCode(200), Cause::kUnknown);
  EXPECT_EQ(causeName(static_cast<Cause>(200)), "unknown");
}

TEST(Causes, AStatusCarriesItsCauseAndNamesItOnce) {
  const Status s = Status::Fail(Cause::kSealLost, "lost");
  EXPECT_FALSE(s.ok);
  EXPECT_EQ(s.cause, Cause::kSealLost);
  EXPECT_EQ(causeName(s.cause), "seal_lost");
  EXPECT_EQ(Status::Ok().cause, Cause::kNone);
  std::ostringstream os;
  os << s.cause << " " << Status::Ok().cause;
  EXPECT_EQ(os.str(), "seal_lost none");  // how gtest prints a cause
}
