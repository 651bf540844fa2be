// The README's parameter table is what controller_node reads: readParameters (the node's
// own reading and checking) runs on a table that records every name it asks for, with no
// master, and the names asked are the rows of the table, no more and no fewer.
#include <gtest/gtest.h>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include "../src/ros/node_params.h"

using namespace ur5sc;

namespace {
std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
std::set<std::string> matches(const std::string& text, const std::regex& re) {
  std::set<std::string> out;
  for (std::sregex_iterator it(text.begin(), text.end(), re), end; it != end; ++it) out.insert((*it)[1]);
  return out;
}

// Answers only the strings it is given (every other parameter: its default) and records
// every name asked.
class RecordingSource : public ParamSource {
 public:
  std::map<std::string, std::string> strings;
  std::set<std::string> asked;
  bool get(const std::string& name, double&) override { return ask(name); }
  bool get(const std::string& name, int&) override { return ask(name); }
  bool get(const std::string& name, std::vector<double>&) override { return ask(name); }
  bool get(const std::string& name, std::string& v) override {
    ask(name);
    const auto it = strings.find(name);
    if (it == strings.end()) return false;
    v = it->second;
    return true;
  }

 private:
  bool ask(const std::string& name) {
    asked.insert(name);
    return false;
  }
};

// Names in the first column of each row of the README's "### Parameters" table (a row may
// list several, `a`, `b`).
std::set<std::string> documentedParameters() {
  const std::string readme = slurp(UR5SC_SOURCE_DIR "/README.md");
  const size_t a = readme.find("### Parameters"), b = readme.find("\n### ", a + 1);
  EXPECT_NE(a, std::string::npos) << "README.md has no ### Parameters section";
  if (a == std::string::npos) return {};
  const std::string table = readme.substr(a, b - a);
  std::set<std::string> documented;
  for (const auto& row : matches(table, std::regex(R"(\n\| ([^|]+) \|)")))
    for (const auto& n : matches(row, std::regex(R"(`(\w+)`)"))) documented.insert(n);
  return documented;
}
}  // namespace

TEST(Readme, ParameterTableIsWhatTheNodeReads) {
  RecordingSource src;
  src.strings = {{"urdf_path", UR5SC_DEFAULT_URDF}, {"config_path", UR5SC_DEFAULT_CONFIG}};
  const NodeParams p = readParameters(src);
  EXPECT_EQ(p.backend_name, "sim");  // every default taken, and accepted
  EXPECT_TRUE(p.initial_joints == p.cfg.pick.home_joints);
  ASSERT_GE(src.asked.size(), 15u);
  const std::set<std::string> documented = documentedParameters();
  for (const auto& n : src.asked) EXPECT_TRUE(documented.count(n)) << "~" << n << " is not in the README table";
  for (const auto& n : documented) EXPECT_TRUE(src.asked.count(n)) << "README lists ~" << n << ", the node does not read it";
}

TEST(Readme, AParameterSetIsTheOneUsed) {
  RecordingSource src;
  src.strings = {{"urdf_path", UR5SC_DEFAULT_URDF}, {"config_path", UR5SC_DEFAULT_CONFIG},
                 {"backend", "urscript"}, {"robot_host", "10.0.0.7"}};
  const NodeParams p = readParameters(src);
  EXPECT_EQ(p.backend_name, "urscript");
  EXPECT_EQ(p.ur_host, "10.0.0.7");
}
