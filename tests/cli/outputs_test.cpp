// What the CLI writes besides models: the contents of STATS.json (DESIGN §6)
// and of `table` (the paper's Figure 4), checked against the model and the
// reference figures, not only for presence.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "test_support.h"
#include "tetratree/cases/cases.h"
#include "tetratree/io/mesh_io.h"
#include "tetratree/io/model_io.h"
#include "tetratree/tree/node_key.h"

namespace tetratree {
namespace {

using test::run_cli;

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

std::vector<std::vector<std::string>> csv_rows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream s(text);
  for (std::string line; std::getline(s, line);) {
    std::vector<std::string> cells;
    std::istringstream l(line);
    for (std::string c; std::getline(l, c, ',');) cells.push_back(c);
    rows.push_back(cells);
  }
  return rows;
}

TEST(Outputs, StatsJsonMatchesTheModel) {
  const std::string dir = test::scratch_dir("outputs_stats");
  const std::string in = test::repo_mesh_dir() + "/sphere966.off";
  const auto r = run_cli({"remesh", in, "--depth", "3", "--stats", dir + "/s.json", "--exact-out", dir + "/m.ttx"});
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = read_json(dir + "/s.json");
  const Model m = read_model(dir + "/m.ttx");
  EXPECT_EQ(j.at("input_triangles"), 1848);
  EXPECT_EQ(j.at("input_points"), 926);
  EXPECT_EQ(j.at("final_triangles"), m.triangles.size());
  EXPECT_EQ(j.at("final_points"), m.vertex_count());
  EXPECT_EQ(j.at("final_triangles"), 8576);  // DESIGN §5
  EXPECT_EQ(j.at("final_points"), 4290);
  EXPECT_EQ(j.at("nodes"), 504);
  EXPECT_EQ(j.at("leaves"), 384);
  EXPECT_EQ(j.at("depth"), 3);
  EXPECT_EQ(j.at("leaf_depth").at("triangles"), nlohmann::json({{"3", 8576}}));
  EXPECT_EQ(j.at("leaf_depth").at("mean"), 3.0);
  EXPECT_EQ(j.at("arithmetic"), "filtered");
  EXPECT_EQ(j.at("tree"), m.tree.describe());
  // Descents started below the roots from the located vertices: some, and
  // never more than there are triangles.
  EXPECT_GT(j.at("located_triangles").get<std::size_t>(), 0u);
  EXPECT_LE(j.at("located_triangles").get<std::size_t>(), 1848u);
  // The case distribution counts pairs: every output triangle's pair is one
  // of them, and the pieces are the non-rejected pairs.
  std::map<std::string, std::uint64_t> pairs_of_triangles;
  std::map<std::pair<std::uint32_t, NodeKey>, int> pair_code;
  for (std::size_t i = 0; i < m.triangles.size(); ++i) pair_code[{m.source[i], m.node[i]}] = m.kase[i];
  for (const auto& [pair, code] : pair_code) ++pairs_of_triangles[case_name(static_cast<Case>(code))];
  std::uint64_t pieces = 0;
  for (const auto& [name, count] : j.at("cases").items()) {
    const std::uint64_t n = count.get<std::uint64_t>();
    if (pairs_of_triangles.count(name)) {
      EXPECT_EQ(n, pairs_of_triangles[name]) << name;
    }
    if (name.rfind("rejected", 0) != 0) pieces += n;
  }
  EXPECT_EQ(pieces, pair_code.size());
  EXPECT_EQ(j.at("pieces"), pair_code.size());
  for (const char* t : {"tree", "split", "assemble", "coordinates", "total"}) {
    EXPECT_GE(j.at("timings").at(t).get<double>(), 0.0) << t;
    EXPECT_LE(j.at("timings").at(t).get<double>(), j.at("timings").at("total").get<double>() + 1e-9) << t;
  }
}

// An adaptive tree's output triangles lie at several depths: the stats count
// them per depth of their leaf (read here from the leaf's name, r5.0.3 being
// depth 3) and give the mean.
TEST(Outputs, StatsJsonCountsTrianglesByLeafDepth) {
  const std::string dir = test::scratch_dir("outputs_leaf_depth");
  const std::string in = test::repo_mesh_dir() + "/sphere966.off";
  const auto r = run_cli({"remesh", in, "--adaptive", "16", "--max-depth", "5", "--stats", dir + "/s.json",
                          "--exact-out", dir + "/m.ttx"});
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = read_json(dir + "/s.json");
  const Model m = read_model(dir + "/m.ttx");
  std::map<std::string, std::size_t> expected;
  double sum = 0;
  for (const NodeKey k : m.node) {
    const std::string name = key_to_string(k);
    const int depth = 1 + static_cast<int>(std::count(name.begin(), name.end(), '.'));
    ++expected[std::to_string(depth)];
    sum += depth;
  }
  ASSERT_GE(expected.size(), 3u) << "the tree should have leaves at several depths";
  EXPECT_EQ(j.at("leaf_depth").at("triangles"), nlohmann::json(expected));
  EXPECT_NEAR(j.at("leaf_depth").at("mean").get<double>(), sum / static_cast<double>(m.node.size()), 1e-12);
}

TEST(Outputs, TableRowsAreTheReferenceFigures) {
  const std::string in = test::repo_mesh_dir() + "/mesh_with_border.off";
  const auto r = run_cli({"table", in, "--depths", "1-3", "--format", "csv"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto rows = csv_rows(r.out);
  ASSERT_EQ(rows.size(), 4u) << r.out;
  const auto& head = rows[0];
  auto col = [&](const std::string& name) {
    const auto it = std::find(head.begin(), head.end(), name);
    EXPECT_NE(it, head.end()) << name << " in " << r.out;
    return static_cast<std::size_t>(it - head.begin());
  };
  // DESIGN §5: mesh_with_border, depths 1-3 (nodes 24, 120, 504).
  const std::size_t want[3][3] = {{24, 1622, 859}, {120, 2400, 1255}, {504, 3950, 2044}};
  for (int d = 1; d <= 3; ++d) {
    const auto& row = rows[static_cast<std::size_t>(d)];
    EXPECT_EQ(std::stoul(row.at(col("tt_generated"))), want[d - 1][0]);
    EXPECT_EQ(std::stoul(row.at(col("final_triangles"))), want[d - 1][1]);
    EXPECT_EQ(std::stoul(row.at(col("final_points"))), want[d - 1][2]);
  }
  // The same figures in every format.
  const auto md = run_cli({"table", in, "--depths", "3"});
  EXPECT_NE(md.out.find("| 3 | 504 | 3950 | 2044 |"), std::string::npos) << md.out;
  const auto js = run_cli({"table", in, "--depths", "3", "--format", "json"});
  const nlohmann::json j = nlohmann::json::parse(js.out);
  EXPECT_EQ(j.at("rows").at(0).at("final_triangles"), 3950);
}

}  // namespace
}  // namespace tetratree
