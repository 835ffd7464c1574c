// Entry points of the three instantiations (one translation unit each, so
// they compile in parallel). Private to src/.
#pragma once
#include "tetratree/remesh/remesh.h"

namespace tetratree::detail {
Model remesh_fast(const Mesh& mesh, const RemeshOptions& options);
Model remesh_exact(const Mesh& mesh, const RemeshOptions& options);
Model remesh_filtered(const Mesh& mesh, const RemeshOptions& options);
}  // namespace tetratree::detail
