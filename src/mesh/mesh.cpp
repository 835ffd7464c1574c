#include "tetratree/mesh/mesh.h"

#include <algorithm>

#include "tetratree/error.h"

namespace tetratree {

std::array<Vec3, 2> bounding_box(const Mesh& mesh) {
  TETRATREE_CHECK(!mesh.points.empty(), "bounding_box of a mesh without points");
  Vec3 lo = mesh.points.front(), hi = lo;
  for (const Vec3& p : mesh.points)
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], p[k]);
      hi[k] = std::max(hi[k], p[k]);
    }
  return {lo, hi};
}

}  // namespace tetratree
