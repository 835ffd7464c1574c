// Tests of remesh/estimate.h: the estimate of the output triangle count stays
// within [0.8, 1.6] of the measured count on real meshes at depths 1-4
// (uniform trees), and does not underestimate an adaptive tree.
#include "tetratree/remesh/estimate.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "tetratree/io/mesh_io.h"
#include "tetratree/remesh/remesh.h"
#include "test_support.h"

namespace tetratree {
namespace {

std::vector<std::string> estimate_meshes() {
  std::vector<std::string> out = {test::repo_mesh_dir() + "/sphere966.off"};
  const std::string shared = test::shared_mesh_dir();
  for (const char* m : {"camel.off", "fandisk.off"})
    if (!shared.empty() && std::filesystem::exists(shared + "/" + m)) out.push_back(shared + "/" + m);
  return out;
}

TEST(Estimate, UniformTreesWithinMeasuredRange) {
  for (const std::string& path : estimate_meshes()) {
    const Mesh mesh = read_mesh(path);
    for (int depth = 1; depth <= 4; ++depth) {
      SCOPED_TRACE(path + " depth " + std::to_string(depth));
      RemeshOptions o;
      o.tree.depth = depth;
      o.coordinates = false;
      const Model r = remesh(mesh, o);
      const RemeshEstimate e = estimate_remesh(mesh, o.tree, false);
      EXPECT_EQ(e.leaves, static_cast<double>(r.stats.leaves));
      const double ratio = e.triangles / static_cast<double>(r.stats.final_triangles);
      EXPECT_GE(ratio, 0.8);
      EXPECT_LE(ratio, 1.6);
      EXPECT_GT(estimate_remesh(mesh, o.tree, true).memory_bytes, e.memory_bytes);
    }
  }
}

TEST(Estimate, AdaptiveTreesNotUnderestimated) {
  const Mesh mesh = read_mesh(test::repo_mesh_dir() + "/sphere966.off");
  for (int max_triangles : {10, 50, 200}) {
    SCOPED_TRACE(max_triangles);
    RemeshOptions o;
    o.tree.adaptive = true;
    o.tree.max_triangles = static_cast<std::size_t>(max_triangles);
    o.tree.max_depth = 4;
    o.coordinates = false;
    const Model r = remesh(mesh, o);
    const RemeshEstimate e = estimate_remesh(mesh, o.tree, false);
    EXPECT_GE(e.leaves, static_cast<double>(r.stats.leaves));
    EXPECT_GE(e.triangles, 0.8 * static_cast<double>(r.stats.final_triangles));
  }
}

TEST(Estimate, Depth14OnALargeMeshIsBeyondAnyMachine) {
  const Mesh mesh = read_mesh(test::repo_mesh_dir() + "/sphere966.off");
  TreeOptions t;
  t.depth = 14;
  EXPECT_GT(estimate_remesh(mesh, t, false).memory_bytes, 1e11);
}

}  // namespace
}  // namespace tetratree
