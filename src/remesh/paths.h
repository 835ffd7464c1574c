// Entry points of the three instantiations (one translation unit each, so
// they compile in parallel). Private to src/.
#pragma once
#include "tetratree/remesh/remesh.h"

namespace tetratree::detail {
RemeshResult remesh_fast(const Mesh& mesh, const RemeshOptions& options);
RemeshResult remesh_exact(const Mesh& mesh, const RemeshOptions& options);
RemeshResult remesh_filtered(const Mesh& mesh, const RemeshOptions& options);
}  // namespace tetratree::detail
