// The filtered instantiation of the remeshing driver.
#include <chrono>

#include "path_filtered.h"
#include "driver.h"
#include "paths.h"

namespace tetratree::detail {

Model remesh_filtered(const Mesh& mesh, const Tree& tree, const RemeshOptions& options) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  const Vec3 apex = tree.apex();
  const FilteredPath::Inputs inputs(mesh, apex, std::max(1, options.threads));
  const double seconds_inputs = std::chrono::duration<double>(clock::now() - t0).count();
  Driver<FilteredPath> driver(mesh, options, [&]() { return FilteredPath(mesh, apex, inputs); });
  Model m = driver.run(tree);
  m.stats.seconds_split += seconds_inputs;  // the split's input boxes
  m.stats.seconds_total += seconds_inputs;
  return m;
}

Model remesh_filtered_adaptive(const Mesh& mesh, const RemeshOptions& options) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  const Vec3 apex = compute_apex(mesh, options.tree);
  const FilteredPath::Inputs inputs(mesh, apex, std::max(1, options.threads));
  Driver<FilteredPath> driver(mesh, options, [&]() { return FilteredPath(mesh, apex, inputs); });
  Driver<FilteredPath>::LeafPieces pieces;
  const Tree tree = driver.build_adaptive(apex, &pieces);
  const double seconds_tree = std::chrono::duration<double>(clock::now() - t0).count();
  Model m = driver.run(tree, &pieces);
  m.stats.seconds_tree = seconds_tree;
  m.stats.seconds_total += seconds_tree;
  return m;
}

Tree build_adaptive_tree(const Mesh& mesh, const TreeOptions& options, int threads) {
  const Vec3 apex = compute_apex(mesh, options);
  RemeshOptions ro;
  ro.tree = options;
  ro.threads = threads;
  const FilteredPath::Inputs inputs(mesh, apex, std::max(1, threads));
  Driver<FilteredPath> driver(mesh, ro, [&]() { return FilteredPath(mesh, apex, inputs); });
  return driver.build_adaptive(apex);
}

}  // namespace tetratree::detail
