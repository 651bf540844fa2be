// The cause table generated from bag_msgs/msg/PickCause.msg: every cause the controller
// can report has a code there, and names and codes map one to one.
#include <gtest/gtest.h>
#include <dirent.h>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include "ur5_suction_control/causes.h"

using namespace ur5sc;

namespace {
std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
std::vector<std::string> sources(const std::string& dir) {
  std::vector<std::string> out;
  if (DIR* d = opendir(dir.c_str())) {
    while (dirent* e = readdir(d)) {
      const std::string n = e->d_name;
      if (n.size() > 4 && n.substr(n.size() - 4) == ".cpp") out.push_back(dir + "/" + n);
    }
    closedir(d);
  }
  return out;
}
}  // namespace

TEST(Causes, EveryCauseTheControllerReportsHasACode) {
  // Status::Fail("name", ...) and `cause = "name"` in the core and the node.
  const std::regex re(R"((?:Fail\(|cause = )\"([a-z_]+)\")");
  std::set<std::string> used;
  for (const std::string dir : {"/src", "/src/ros"})
    for (const auto& f : sources(UR5SC_SOURCE_DIR + std::string(dir))) {
      const std::string text = slurp(f);
      for (std::sregex_iterator it(text.begin(), text.end(), re), end; it != end; ++it) used.insert((*it)[1]);
    }
  ASSERT_GE(used.size(), 17u);  // the controller's causes, as its README lists them
  for (const auto& n : used) EXPECT_NE(causeCode(n), kCauseUnknown) << n << " is not in bag_msgs/PickCause";
}

TEST(Causes, NamesAndCodesMapOneToOne) {
  const auto names = causeNames();
  ASSERT_GE(names.size(), 27u);
  std::set<int> codes;
  for (const auto& n : names) {
    codes.insert(causeCode(n));
    EXPECT_EQ(causeName(causeCode(n)), n);
  }
  EXPECT_EQ(codes.size(), names.size());
  EXPECT_EQ(causeCode(""), kCauseNone);
  EXPECT_EQ(causeCode("no_seal"), 10);
  EXPECT_EQ(causeCode("edge"), 30);
  EXPECT_EQ(causeCode("not_a_cause"), kCauseUnknown);
  EXPECT_EQ(causeName(200), "unknown");
}
