#include "tetratree/remesh/remesh.h"

#include "paths.h"
#include "tetratree/error.h"

namespace tetratree {

const char* arithmetic_name(Arithmetic a) {
  switch (a) {
    case Arithmetic::fast: return "fast";
    case Arithmetic::filtered: return "filtered";
    case Arithmetic::exact: return "exact";
  }
  return "?";
}

Arithmetic arithmetic_from_name(const std::string& name) {
  if (name == "fast") return Arithmetic::fast;
  if (name == "filtered") return Arithmetic::filtered;
  if (name == "exact") return Arithmetic::exact;
  throw UsageError("unknown arithmetic '" + name + "' (expected fast, filtered or exact)");
}

Model remesh(const Mesh& mesh, const RemeshOptions& options) {
  if (mesh.points.empty() || mesh.triangles.empty()) throw UsageError("the mesh has no triangles");
  if (!options.tree.adaptive && (options.tree.depth < 1 || options.tree.depth > kMaxDepth))
    throw UsageError("depth must be in 1.." + std::to_string(kMaxDepth));
  if (options.epsilon < 0) throw UsageError("epsilon must be >= 0");
  switch (options.arithmetic) {
    case Arithmetic::fast: return detail::remesh_fast(mesh, options);
    case Arithmetic::exact: return detail::remesh_exact(mesh, options);
    case Arithmetic::filtered: break;
  }
  return detail::remesh_filtered(mesh, options);
}

}  // namespace tetratree
