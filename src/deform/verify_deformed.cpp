// verify_deformed: the proof of a deformed model (deform.h). The pulled-back
// model goes through the ordinary verifier (verify.h), so properties 1–6 are
// proved by the same independent checker as any model.
#include <unordered_map>

#include "tetratree/deform/deform.h"
#include "tetratree/error.h"
#include "tetratree/numbers/vec.h"

namespace tetratree {

namespace {

void fail(VerifyCheck& c, const std::string& what) {
  if (c.examples.size() < 5) c.examples.push_back(what);
  ++c.failures;
}

}  // namespace

VerifyReport verify_deformed(const Model& model, const Mesh& input, const VerifyOptions& options) {
  std::vector<RVec3> own;
  const std::vector<RVec3>* original = &model.exact_points;
  VerifyCheck tree_check{"deformed_tree", 0, {}}, agree{"leaf_agreement", 0, {}}, in_cone{"deformed_in_cone", 0, {}},
      flat{"deformed_non_degenerate", 0, {}};
  if (model.deformed) {
    if (model.exact_points.size() != model.vertex_count())
      throw UsageError("a deformed model without exact points cannot be verified");
    const TreeRays rays = tree_rays(model.tree);
    const RayState s = current_state(model, rays);
    try {
      check_valid(rays, s);
    } catch (const InputError& e) {
      fail(tree_check, e.what());
    }
    own = pull_back(model, rays);
    original = &own;
    // Every corner of every triangle, seen from that triangle's leaf: it lies
    // in the deformed leaf's closed cone and pulls back to the one point.
    std::unordered_map<NodeKey, std::uint32_t> index;
    for (std::uint32_t i = 0; i < rays.leaves.size(); ++i) index[rays.leaves[i]] = i;
    std::vector<std::array<RVec3, 3>> n(rays.leaves.size());
    std::vector<Rational> det(rays.leaves.size());
    std::vector<char> ready(rays.leaves.size(), 0);
    const RVec3 o = to_rational(model.tree.apex());
    for (std::size_t t = 0; t < model.triangles.size(); ++t) {
      const auto it = index.find(model.node[t]);
      if (it == index.end()) continue;  // reported by the structure check
      const std::uint32_t li = it->second;
      const auto& r = rays.leaf_rays[li];
      if (!ready[li]) {
        const RVec3 &a = s.rays[r[0]], &b = s.rays[r[1]], &c = s.rays[r[2]];
        n[li] = {vec::cross(b, c), vec::cross(c, a), vec::cross(a, b)};
        det[li] = vec::dot(a, n[li][0]);
        ready[li] = 1;
      }
      const Tri& tri = model.triangles[t];
      const std::string name = "triangle " + std::to_string(t) + " (leaf " + key_to_string(model.node[t]) + ")";
      for (std::uint32_t v : tri) {
        const RVec3 x = vec::sub(model.exact_points.at(v), s.apex);
        RVec3 p = o;
        bool inside = det[li] > 0;
        for (std::size_t k = 0; k < 3; ++k) {
          const Rational ck = vec::dot(x, n[li][k]) / det[li];
          inside = inside && ck >= 0;
          const Vec3& id = rays.ids[r[k]];
          for (std::size_t j = 0; j < 3; ++j) p[j] += ck * Rational(id[j]);
        }
        if (!inside) fail(in_cone, name + ": vertex " + std::to_string(v) + " is outside the deformed leaf");
        if (p != own[v]) fail(agree, name + ": vertex " + std::to_string(v) + " pulls back elsewhere than through its first leaf");
      }
      const RVec3& a = model.exact_points[tri[0]];
      if (vec::is_zero(vec::cross(vec::sub(model.exact_points[tri[1]], a), vec::sub(model.exact_points[tri[2]], a))))
        fail(flat, name + ": zero area after deformation");
    }
  } else if (model.exact_points.size() != model.vertex_count()) {
    own.reserve(model.vertex_count());
    for (std::size_t i = 0; i < model.input_points; ++i) own.push_back(to_rational(input.points.at(i)));
    for (std::size_t i = 0; i < model.new_vertices.size(); ++i) own.push_back(exact_new_vertex(model, input, i));
    original = &own;
  }
  // The pulled-back model: the original's points in the original tree.
  Model back = model;
  back.deformed.reset();
  if (original != &model.exact_points) back.exact_points = std::move(own);
  VerifyReport rep = verify(back, input, options);
  if (model.deformed)
    for (auto* c : {&tree_check, &agree, &in_cone, &flat}) rep.checks.push_back(*c);
  return rep;
}

}  // namespace tetratree
