// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026, the surfel_nav developers
// README.md's parameter tables are generated from the tools' configuration table (examples/common/config.cpp,
// the defaults of a default-constructed ToolConfig): this test fails when README.md's copy differs. Regenerate
// with `surfel_nav_map --print-config-markdown` and paste each block over the one between the same markers.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "config.hpp"

namespace surfel_nav {
namespace {

namespace st = surfel_nav::tools;

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// README.md's block of `section`, from the start of its begin marker line to the end of its end marker line;
/// empty if a marker is missing.
std::string readmeBlock(const std::string& readme, const std::string& section) {
  const std::string begin = "<!-- parameters:" + section + ":begin -->";
  const std::string end = "<!-- parameters:" + section + ":end -->\n";
  const std::size_t b = readme.find(begin);
  if (b == std::string::npos) return {};
  const std::size_t e = readme.find(end, b);
  if (e == std::string::npos) return {};
  return readme.substr(b, e + end.size() - b);
}

TEST(ReadmeTables, MatchTheConfigurationTable) {
  const std::string readme = readFile(SURFEL_NAV_README);
  for (const std::string& section : st::configMarkdownSections()) {
    SCOPED_TRACE(section);
    const std::string generated = st::configMarkdownBlock(section);
    const std::string in_readme = readmeBlock(readme, section);
    ASSERT_FALSE(in_readme.empty()) << "README.md has no block between <!-- parameters:" << section
                                    << ":begin --> and <!-- parameters:" << section << ":end -->";
    EXPECT_EQ(in_readme, generated) << "README.md's '" << section
                                    << "' table differs from the configuration table; regenerate it with "
                                       "surfel_nav_map --print-config-markdown. Expected:\n"
                                    << generated;
    // Each block once: a second copy would not be checked.
    EXPECT_EQ(readme.find("<!-- parameters:" + section + ":begin -->",
                          readme.find("<!-- parameters:" + section + ":begin -->") + 1),
              std::string::npos);
  }
  EXPECT_EQ(st::configMarkdownTables().find("<!-- parameters:"), 0u);
}

TEST(ReadmeTables, DefaultsAreTheDefaultConstructedStructs) {
  // Spot checks that the default column is the structs' value, not text of its own.
  EXPECT_EQ(st::configDefault("planner.time_s"), "5");
  EXPECT_EQ(st::configDefault("planner.planner"), PlannerOptions{}.planner);
  EXPECT_EQ(st::configDefault("robot.motion_model"), toString(RobotModel{}.motion_model));
  const std::string map = st::configMarkdownBlock("map");
  EXPECT_NE(map.find("| `sampling_voxel_m` | m | " + st::configDefault("map.sampling_voxel_m") + " |"),
            std::string::npos)
      << map;
  EXPECT_THROW(st::configDefault("planner.no_such_key"), std::logic_error);
  EXPECT_THROW(st::configMarkdownBlock("no_such_table"), std::invalid_argument);
}

}  // namespace
}  // namespace surfel_nav
