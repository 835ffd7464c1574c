// Estimates of a remesh's output and memory (see estimate.h).
#include "tetratree/remesh/estimate.h"

#include <algorithm>
#include <cmath>

namespace tetratree {

RemeshEstimate estimate_remesh(const Mesh& mesh, const TreeOptions& tree, bool exact_coordinates) {
  const double roots = tree.roots == RootKind::cube ? 24 : 8, t = static_cast<double>(mesh.triangles.size());
  if (!tree.adaptive) return estimate_remesh(mesh, roots * std::pow(4.0, tree.depth - 1), exact_coordinates);
  return estimate_remesh(mesh,
                         std::min(roots * std::pow(4.0, tree.max_depth - 1),
                                  roots + 3.0 * tree.max_depth * std::ceil(t / static_cast<double>(tree.max_triangles))),
                         exact_coordinates);
}

RemeshEstimate estimate_remesh(const Mesh& mesh, double leaves, bool exact_coordinates) {
  const double t = static_cast<double>(mesh.triangles.size());
  RemeshEstimate e;
  e.leaves = leaves;
  e.triangles = t + 8.0 * std::sqrt(e.leaves * t) + 1.2 * e.leaves;
  e.memory_bytes = (exact_coordinates ? 1000.0 : 500.0) * e.triangles + 64.0 * e.leaves;
  return e;
}

}  // namespace tetratree
