// The exact instantiation of the remeshing driver.
#include "path_exact.h"
#include "driver.h"
#include "paths.h"

namespace tetratree::detail {

Model remesh_exact(const Mesh& mesh, const RemeshOptions& options) {
  const Vec3 apex = compute_apex(mesh, options.tree);
  Driver<ExactPath> driver(mesh, options, [&]() { return ExactPath(mesh, apex); });
  return driver.run();
}

}  // namespace tetratree::detail
