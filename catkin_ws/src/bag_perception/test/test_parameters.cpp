#include <fstream>
#include <iomanip>
#include <sstream>

#include <gtest/gtest.h>

#include "bag_perception/parameters.h"

namespace bp = bag_perception;

TEST(Parameters, EveryListedNameIsSettable) {
  bp::PipelineConfig config;
  for (const auto* list : {&bp::preprocessParameters(), &bp::graspParameters()}) {
    for (const auto& p : *list) {
      double value = -1.0;
      ASSERT_TRUE(bp::getParameter(config, p.name, &value)) << p.name;
      EXPECT_EQ(bp::setParameter(&config, p.name, value), "") << p.name;
    }
  }
}

TEST(Parameters, SetsTheNamedField) {
  bp::PipelineConfig config;
  EXPECT_EQ(bp::setParameter(&config, "query_radius", 0.03), "");
  EXPECT_DOUBLE_EQ(config.grasp.scoring.query_radius, 0.03);
  EXPECT_EQ(bp::setParameter(&config, "min_neighbours", 40), "");
  EXPECT_EQ(config.grasp.scoring.min_neighbours, 40);
  EXPECT_EQ(bp::setParameter(&config, "normal_radius", 0.02), "");
  EXPECT_DOUBLE_EQ(config.grasp.box.normal_radius, 0.02);
}

TEST(Parameters, RejectsUnknownAndNonInteger) {
  bp::PipelineConfig config;
  EXPECT_NE(bp::setParameter(&config, "no_such_param", 1.0).find("unknown parameter"), std::string::npos);
  EXPECT_NE(bp::setParameter(&config, "min_cluster_size", 2.5).find("integer"), std::string::npos);
}

TEST(Parameters, ValidationNamesTheField) {
  bp::PipelineConfig config;
  config.preprocess.voxel_leaf_size = -0.005;
  EXPECT_EQ(bp::validate(config.preprocess).rfind("voxel_leaf_size", 0), 0u);
  config = bp::PipelineConfig();
  config.preprocess.keep_nearest_fraction = 1.5;
  EXPECT_EQ(bp::validate(config.preprocess).rfind("keep_nearest_fraction", 0), 0u);
  config = bp::PipelineConfig();
  config.grasp.scoring.query_radius = 0.0;
  EXPECT_EQ(bp::validate(config.grasp).rfind("query_radius", 0), 0u);
  EXPECT_EQ(bp::validate(bp::PipelineConfig().preprocess), "");
  EXPECT_EQ(bp::validate(bp::PipelineConfig().grasp), "");
}

TEST(Parameters, EveryParameterIsDocumentedInTheReadmeWithItsDefault) {
  // The nodelets read every name of the table; the README's parameter table must list
  // each as `~name` with the built-in default in the next column.
  std::ifstream in(BAGPICK_PACKAGE_README);
  ASSERT_TRUE(in.good()) << BAGPICK_PACKAGE_README;
  std::stringstream text;
  text << in.rdbuf();
  const std::string readme = text.str();
  bp::PipelineConfig config;
  for (const auto* list : {&bp::preprocessParameters(), &bp::graspParameters()}) {
    for (const auto& p : *list) {
      const std::string row = "| `~" + p.name + "` | ";
      const auto at = readme.find(row);
      ASSERT_NE(at, std::string::npos) << p.name << " is not in the README's parameter table";
      double value = 0.0;
      ASSERT_TRUE(bp::getParameter(config, p.name, &value));
      const std::string cell = readme.substr(at + row.size(), readme.find(" |", at + row.size()) - at - row.size());
      EXPECT_NEAR(std::stod(cell), value, 1e-9 + 1e-6 * std::abs(value)) << p.name << ": README says " << cell;
    }
  }
}
