// The README's parameter table and the node's parameters stay in sync: every private
// parameter controller_node reads (src/ros/node_params.cpp, where it reads them all) is a
// row of the table, and every row is read.
#include <gtest/gtest.h>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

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
}  // namespace

TEST(Readme, ParameterTableMatchesTheNode) {
  const std::string node = slurp(UR5SC_SOURCE_DIR "/src/ros/node_params.cpp");
  const std::string readme = slurp(UR5SC_SOURCE_DIR "/README.md");
  ASSERT_FALSE(node.empty());
  const size_t a = readme.find("### Parameters"), b = readme.find("\n### ", a + 1);
  ASSERT_NE(a, std::string::npos);
  const std::string table = readme.substr(a, b - a);
  std::set<std::string> read = matches(node, std::regex(R"(param<[^>]+>\(pnh, \"(\w+)\")"));
  for (const auto& n : matches(node, std::regex(R"(getParam\(\"(\w+)\")"))) read.insert(n);
  ASSERT_GE(read.size(), 15u);
  // Names in the first column of each row (a row may list several, `a`, `b`).
  std::set<std::string> documented;
  for (const auto& row : matches(table, std::regex(R"(\n\| ([^|]+) \|)")))
    for (const auto& n : matches(row, std::regex(R"(`(\w+)`)"))) documented.insert(n);
  for (const auto& n : read) EXPECT_TRUE(documented.count(n)) << "~" << n << " is not in the README table";
  for (const auto& n : documented) EXPECT_TRUE(read.count(n)) << "README lists ~" << n << ", the node does not read it";
}
