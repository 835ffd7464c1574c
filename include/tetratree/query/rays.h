// Exact ray hits on an exact model: every triangle met by {o + t d, t >= 0},
// with the exact parameter t, traversing only the leaves the ray passes
// (a ray from the apex stays in the leaves holding its direction: usually one).
#pragma once
#include <optional>
#include <vector>

#include "tetratree/numbers/exact.h"
#include "tetratree/query/index.h"

namespace tetratree {

// How the ray meets a closed triangle: through its interior, through one of
// its edges or vertices, or lying in its plane (then t is where it enters).
enum class HitKind { interior, boundary, in_plane };
const char* hit_kind_name(HitKind k);

struct RayHit {
  std::uint32_t triangle = 0;  // output triangle (model index)
  std::uint32_t source = 0;    // its input triangle
  Rational t;                  // exact parameter: the hit is o + t d
  double t_double = 0;         // t rounded to nearest
  HitKind kind = HitKind::interior;
};

// Every hit, sorted by (t, triangle). Throws UsageError if d = 0 or a
// coordinate is not finite.
std::vector<RayHit> ray_hits(const QueryIndex& index, const Vec3& origin, const Vec3& direction);
// The hit of least t (least triangle index on ties), if any.
std::optional<RayHit> first_hit(const QueryIndex& index, const Vec3& origin, const Vec3& direction);

}  // namespace tetratree

namespace tetratree {
// The leaves with triangles that the traversal of ray (origin, direction)
// visits, in visiting order: a superset (decided on intervals) of the leaves
// whose closed cone meets the ray. direction = 0: the leaves that may hold origin.
std::vector<NodeKey> ray_leaves(const QueryIndex& index, const Vec3& origin, const Vec3& direction);
}  // namespace tetratree
