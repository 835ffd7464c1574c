#include "tetratree/query/rays.h"

#include <algorithm>
#include <cmath>

#include "line_triangle.h"
#include "tetratree/error.h"

namespace tetratree {

using namespace query_detail;

const char* hit_kind_name(HitKind k) {
  switch (k) {
    case HitKind::interior: return "interior";
    case HitKind::boundary: return "boundary";
    case HitKind::in_plane: return "in_plane";
  }
  return "?";
}

std::vector<RayHit> ray_hits(const QueryIndex& index, const Vec3& origin, const Vec3& direction) {
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(origin[i]) || !std::isfinite(direction[i])) throw UsageError("ray is not finite");
  if (direction[0] == 0 && direction[1] == 0 && direction[2] == 0) throw UsageError("ray direction is zero");
  const IndexData& D = index.data();
  const Model& M = *D.model;
  const RVec3 oe = to_rational(origin), de = to_rational(direction);
  std::vector<RayHit> hits;
  CGAL::Protect_FPU_rounding<true> guard;
  const IV3 ob = to_box(origin), db = to_box(direction);
  // From the apex, every cone holds the origin: leaves met for t > 0, and the
  // triangles holding O for t = 0.
  const bool from_apex = D.apex_double && origin == D.apex;
  auto test = [&](std::uint32_t tri) {
      const Tri& t = M.triangles[tri];
      const auto v = line_values(vec::sub(D.box[t[0]], ob), vec::sub(D.box[t[1]], ob), vec::sub(D.box[t[2]], ob), db);
      const Meet m = classify(sign_of(v.k), sign_of(v.nd), kUnknown, {sign_of(v.e[0]), sign_of(v.e[1]), sign_of(v.e[2])});
      if (m.kind == Cross::none || (m.t0 != kUnknown && m.t0 < 0)) return;
      const ExactMeet e = exact_meet(rel_exact(D, t[0], oe), rel_exact(D, t[1], oe), rel_exact(D, t[2], oe), de);
      if (e.kind == Cross::none || e.t1 < 0) return;
      RayHit h;
      h.triangle = tri;
      h.source = M.source[tri];
      h.kind = e.kind == Cross::proper ? HitKind::interior : e.kind == Cross::boundary ? HitKind::boundary : HitKind::in_plane;
      h.t = e.t0 < 0 ? Rational(0) : e.t0;
      h.t_double = rational_to_double(h.t);
      hits.push_back(std::move(h));
  };
  for_ray_leaves(
      D, vec::sub(ob, D.apex_box), db,
      [&](std::uint32_t leaf) {
        for (std::uint32_t i = D.leaf_begin[leaf]; i < D.leaf_begin[leaf + 1]; ++i) test(D.leaf_tris[i]);
        return false;
      },
      from_apex);
  if (from_apex)
    for (std::uint32_t tri : D.apex_triangles) test(tri);
  std::sort(hits.begin(), hits.end(), [](const RayHit& a, const RayHit& b) {
    return a.t < b.t || (a.t == b.t && a.triangle < b.triangle);
  });
  hits.erase(std::unique(hits.begin(), hits.end(), [](const RayHit& a, const RayHit& b) { return a.triangle == b.triangle; }),
             hits.end());
  return hits;
}

std::optional<RayHit> first_hit(const QueryIndex& index, const Vec3& origin, const Vec3& direction) {
  auto hits = ray_hits(index, origin, direction);
  if (hits.empty()) return std::nullopt;
  return std::move(hits.front());
}

}  // namespace tetratree

namespace tetratree {
std::vector<NodeKey> ray_leaves(const QueryIndex& index, const Vec3& origin, const Vec3& direction) {
  using namespace query_detail;
  const IndexData& D = index.data();
  std::vector<NodeKey> out;
  CGAL::Protect_FPU_rounding<true> guard;
  for_ray_leaves(
      D, vec::sub(to_box(origin), D.apex_box), to_box(direction),
      [&](std::uint32_t leaf) {
        out.push_back(D.leaf_key[leaf]);
        return false;
      },
      D.apex_double && origin == D.apex && !vec::is_zero(direction));
  return out;
}
}  // namespace tetratree
