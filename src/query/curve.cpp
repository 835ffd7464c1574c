#include "tetratree/query/curve.h"

#include <algorithm>
#include <functional>
#include <map>
#include <unordered_map>

#include "tetratree/error.h"
#include "tetratree/tree/cone.h"

namespace tetratree {

namespace {

Vec3 mid(const Vec3& a, const Vec3& b) { return {(a[0] + b[0]) / 2, (a[1] + b[1]) / 2, (a[2] + b[2]) / 2}; }

int ray_index(const Cone& c, const Vec3& v) {
  for (int i = 0; i < 3; ++i)
    if (c.ray[i] == v) return i;
  throw InternalError("internal: curve ray is not a ray of its cone");
}

void walk(const Tree& tree, NodeKey key, const Cone& cone, const Vec3& X, const Vec3& Y, std::vector<CurveStep>& out) {
  if (tree.is_leaf(key)) {
    out.push_back({key, X, Y});
    return;
  }
  const int x = ray_index(cone, X), y = ray_index(cone, Y), z = 3 - x - y;
  const Vec3& Z = cone.ray[z];
  const Vec3 mxy = mid(X, Y), mzx = mid(Z, X), myz = mid(Y, Z);
  // Corner child i holds ray i (child_cone: 0 = (a, m_ab, m_ca), 1 = (m_ab, b, m_bc), 2 = (m_ca, m_bc, c)).
  const std::array<std::pair<int, std::array<Vec3, 2>>, 4> steps{{{x, {X, mxy}}, {3, {mxy, mzx}}, {z, {mzx, myz}}, {y, {myz, Y}}}};
  for (const auto& [child, io] : steps) walk(tree, child_key(key, child), child_cone(cone, child), io[0], io[1], out);
}

struct RootLink {
  int root;
  int entry, exit;  // ray indices
};

// A chain of all roots with exit(r_i) = entry(r_i+1), by depth-first search.
std::vector<RootLink> root_chain(RootKind kind) {
  const auto& roots = root_cones(kind);
  const int n = static_cast<int>(roots.size());
  std::vector<RootLink> chain;
  std::vector<bool> used(static_cast<std::size_t>(n), false);
  std::function<bool(const Vec3&)> extend = [&](const Vec3& entry_ray) -> bool {
    if (static_cast<int>(chain.size()) == n) return true;
    for (int r = 0; r < n; ++r) {
      if (used[static_cast<std::size_t>(r)]) continue;
      int e = -1;
      for (int i = 0; i < 3; ++i)
        if (roots[static_cast<std::size_t>(r)].ray[i] == entry_ray) e = i;
      if (e < 0) continue;
      used[static_cast<std::size_t>(r)] = true;
      for (int x = 0; x < 3; ++x) {
        if (x == e) continue;
        chain.push_back({r, e, x});
        if (extend(roots[static_cast<std::size_t>(r)].ray[x])) return true;
        chain.pop_back();
      }
      used[static_cast<std::size_t>(r)] = false;
    }
    return false;
  };
  for (int e = 0; e < 3; ++e) {
    used.assign(static_cast<std::size_t>(n), false);
    chain.clear();
    if (extend(roots[0].ray[e])) return chain;
  }
  throw InternalError("internal: no chain of the root cones");
}

}  // namespace

std::vector<CurveStep> curve_order(const Tree& tree) {
  static const std::map<RootKind, std::vector<RootLink>> chains{{RootKind::cube, root_chain(RootKind::cube)},
                                                                {RootKind::octahedron, root_chain(RootKind::octahedron)}};
  const auto& roots = root_cones(tree.roots());
  std::vector<CurveStep> out;
  out.reserve(tree.leaf_count());
  for (const RootLink& l : chains.at(tree.roots())) {
    const Cone& c = roots[static_cast<std::size_t>(l.root)];
    walk(tree, root_key(l.root), c, c.ray[l.entry], c.ray[l.exit], out);
  }
  return out;
}

bool in_subtree(NodeKey key, NodeKey node) {
  const int dk = key_depth(key), dn = key_depth(node);
  return dk >= dn && (key >> (2 * (dk - dn))) == node;
}

std::vector<NodeRun> order_along_curve(Model& m) {
  const auto curve = curve_order(m.tree);
  std::unordered_map<NodeKey, std::uint32_t> pos;
  for (std::size_t i = 0; i < curve.size(); ++i) pos.emplace(curve[i].leaf, static_cast<std::uint32_t>(i));
  std::vector<std::uint32_t> perm(m.triangles.size());
  for (std::size_t i = 0; i < perm.size(); ++i) perm[i] = static_cast<std::uint32_t>(i);
  std::stable_sort(perm.begin(), perm.end(), [&](std::uint32_t a, std::uint32_t b) { return pos.at(m.node[a]) < pos.at(m.node[b]); });
  auto permute = [&](auto& v) {
    if (v.size() != perm.size()) return;
    auto copy = v;
    for (std::size_t i = 0; i < perm.size(); ++i) v[i] = copy[perm[i]];
  };
  permute(m.triangles);
  permute(m.node);
  permute(m.source);
  permute(m.kase);
  // Runs: every ancestor of each leaf, extended over its triangles.
  std::vector<NodeRun> runs;
  std::unordered_map<NodeKey, std::size_t> at;
  for (std::size_t t = 0; t < m.node.size(); ++t)
    for (NodeKey k = m.node[t];; k = parent_key(k)) {
      auto it = at.find(k);
      if (it == at.end()) {
        at.emplace(k, runs.size());
        runs.push_back({k, static_cast<std::uint32_t>(t), static_cast<std::uint32_t>(t)});
      } else {
        TETRATREE_CHECK(runs[it->second].last + 1 == t || runs[it->second].last == t, "a subtree is not contiguous on the curve");
        runs[it->second].last = static_cast<std::uint32_t>(t);
      }
      if (key_depth(k) == 1) break;
    }
  return runs;
}

std::vector<std::uint32_t> node_triangles(const Model& m, NodeKey node) {
  if (!m.tree.contains(node)) throw UsageError("node " + key_to_string(node) + " is not a node of the model's tree");
  std::vector<std::uint32_t> out;
  for (std::size_t t = 0; t < m.node.size(); ++t)
    if (in_subtree(m.node[t], node)) out.push_back(static_cast<std::uint32_t>(t));
  return out;
}

}  // namespace tetratree
