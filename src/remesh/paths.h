// Entry points of the three instantiations (one translation unit each, so
// they compile in parallel). Private to src/.
#pragma once
#include "tetratree/remesh/remesh.h"

namespace tetratree::detail {
// Each remeshes `mesh` in `tree` (already built and validated).
Model remesh_fast(const Mesh& mesh, const Tree& tree, const RemeshOptions& options);
Model remesh_exact(const Mesh& mesh, const Tree& tree, const RemeshOptions& options);
Model remesh_filtered(const Mesh& mesh, const Tree& tree, const RemeshOptions& options);
// Filtered remeshing in the adaptive tree of options.tree (validated), built
// and split in one descent (Driver::build_adaptive keeping the leaf pieces).
Model remesh_filtered_adaptive(const Mesh& mesh, const RemeshOptions& options);
// The adaptive tree of DESIGN §1, by exact (filtered) piece tests.
Tree build_adaptive_tree(const Mesh& mesh, const TreeOptions& options, int threads);
}  // namespace tetratree::detail
