#include "tetratree/tree/tree.h"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "tetratree/error.h"

namespace tetratree {

void validate(const TreeOptions& o) {
  const std::string range = "1.." + std::to_string(kMaxDepth);
  if (!o.adaptive && (o.depth < 1 || o.depth > kMaxDepth)) throw UsageError("depth must be in " + range);
  if (o.adaptive && (o.max_depth < 1 || o.max_depth > kMaxDepth)) throw UsageError("max depth must be in " + range);
  if (o.adaptive && o.max_triangles < 1) throw UsageError("the adaptive triangle count must be >= 1");
  if (o.apex_mode == ApexMode::point)
    for (double x : o.apex_point)
      if (!std::isfinite(x)) throw UsageError("the apex must be finite");
}

Vec3 compute_apex(const Mesh& mesh, const TreeOptions& o) {
  Vec3 apex{0, 0, 0};
  switch (o.apex_mode) {
    case ApexMode::bbox_centre: {
      const auto box = bounding_box(mesh);
      // DESIGN's 0.5 * (lo + hi); where lo + hi overflows (coordinates near the
      // double limit) 0.5 * lo + 0.5 * hi, exact there (halving a large double
      // is exact), so the same bits wherever the first formula is finite.
      for (int i = 0; i < 3; ++i) {
        const double lo = box[0][i], hi = box[1][i];
        apex[i] = std::isfinite(lo + hi) ? 0.5 * (lo + hi) : 0.5 * lo + 0.5 * hi;
      }
      break;
    }
    case ApexMode::centroid: {
      if (mesh.points.empty()) throw UsageError("centroid apex of an empty mesh");
      for (const auto& p : mesh.points)
        for (int i = 0; i < 3; ++i) apex[i] += p[i];
      for (int i = 0; i < 3; ++i) apex[i] /= static_cast<double>(mesh.points.size());
      break;
    }
    case ApexMode::point:
      apex = o.apex_point;
      break;
  }
  for (double x : apex)
    if (!std::isfinite(x)) throw UsageError("apex is not finite");
  return apex;
}

const char* root_kind_name(RootKind kind) { return kind == RootKind::cube ? "cube" : "octahedron"; }

RootKind root_kind_from_name(const std::string& name) {
  if (name == "cube") return RootKind::cube;
  if (name == "octahedron" || name == "octa") return RootKind::octahedron;
  throw UsageError("unknown root kind '" + name + "' (expected cube or octahedron)");
}

Tree Tree::uniform(RootKind roots, const Vec3& apex, int depth) {
  if (depth < 1 || depth > kMaxDepth)
    throw UsageError("depth must be in 1.." + std::to_string(kMaxDepth));
  Tree t;
  t.roots_ = roots;
  t.apex_ = apex;
  t.uniform_depth_ = depth;
  return t;
}

Tree Tree::from_internal(RootKind roots, const Vec3& apex, std::unordered_set<NodeKey> internal) {
  Tree t;
  t.roots_ = roots;
  t.apex_ = apex;
  for (NodeKey k : internal) {
    if (!is_valid_key(k) || key_root(k) >= static_cast<int>(root_cones(roots).size()))
      throw UsageError("node key " + std::to_string(k) + " is not in this tree");
    if (key_depth(k) >= kMaxDepth) throw UsageError("tree deeper than the maximum depth");
    if (key_depth(k) > 1 && !internal.count(parent_key(k)))
      throw UsageError("subdivided node " + key_to_string(k) + " has an unsubdivided parent");
  }
  t.internal_ = std::move(internal);
  return t;
}

Tree Tree::from_leaves(RootKind roots, const Vec3& apex, const std::vector<NodeKey>& leaves) {
  std::unordered_set<NodeKey> internal;
  std::unordered_set<NodeKey> leafset;
  for (NodeKey k : leaves) {
    if (!is_valid_key(k) || key_root(k) >= static_cast<int>(root_cones(roots).size()))
      throw UsageError("leaf key " + std::to_string(k) + " is not a node key of this tree");
    if (!leafset.insert(k).second) throw UsageError("leaf " + key_to_string(k) + " listed twice");
    for (NodeKey p = k; key_depth(p) > 1;) {
      p = parent_key(p);
      internal.insert(p);
    }
  }
  Tree t = from_internal(roots, apex, internal);
  // The leaves must be exactly the non-subdivided children of subdivided nodes
  // plus the unsubdivided roots: a tiling, no overlaps, no holes.
  std::vector<NodeKey> expect = t.leaves();
  if (expect.size() != leafset.size()) throw UsageError("leaf keys do not tile the roots");
  for (NodeKey k : expect)
    if (!leafset.count(k)) throw UsageError("leaf keys do not tile the roots");
  return t;
}

int Tree::max_depth() const {
  if (is_uniform()) return uniform_depth_;
  int d = 1;
  for (NodeKey k : internal_) d = std::max(d, key_depth(k) + 1);
  return d;
}

bool Tree::contains(NodeKey key) const {
  if (!is_valid_key(key) || static_cast<std::size_t>(key_root(key)) >= root_count()) return false;
  const int d = key_depth(key);
  if (is_uniform()) return d <= uniform_depth_;
  return d == 1 || internal_.count(key >> 2) > 0;
}

bool Tree::is_leaf(NodeKey key) const {
  if (is_uniform())  // (the descent asks once per node: depth first)
    return is_valid_key(key) && key_depth(key) == uniform_depth_ && static_cast<std::size_t>(key_root(key)) < root_count();
  return contains(key) && internal_.count(key) == 0;
}

Cone Tree::cone(NodeKey key) const {
  Cone c = root_cones(roots_).at(static_cast<std::size_t>(key_root(key)));
  for (int i : key_path(key)) c = child_cone(c, i);
  return c;
}

std::uint64_t Tree::node_count() const {
  const std::uint64_t r = root_count();
  if (is_uniform()) {
    // r * (4^d - 1) / 3
    std::uint64_t p = 1;
    for (int i = 0; i < uniform_depth_; ++i) p *= 4;
    return r * (p - 1) / 3;
  }
  return r + 4 * static_cast<std::uint64_t>(internal_.size());
}

std::uint64_t Tree::leaf_count() const {
  const std::uint64_t r = root_count();
  if (is_uniform()) {
    std::uint64_t p = 1;
    for (int i = 1; i < uniform_depth_; ++i) p *= 4;
    return r * p;
  }
  return r + 3 * static_cast<std::uint64_t>(internal_.size());
}

void Tree::for_each_leaf(const std::function<void(NodeKey)>& f) const {
  std::function<void(NodeKey)> walk = [&](NodeKey k) {
    if (is_leaf(k)) {
      f(k);
      return;
    }
    for (int i = 0; i < 4; ++i) walk(child_key(k, i));
  };
  for (std::size_t r = 0; r < root_count(); ++r) walk(root_key(static_cast<int>(r)));
}

std::vector<NodeKey> Tree::leaves() const {
  std::vector<NodeKey> out;
  for_each_leaf([&](NodeKey k) { out.push_back(k); });
  return out;
}

std::string Tree::describe() const {
  std::ostringstream s;
  s << std::setprecision(17) << "roots=" << root_kind_name(roots_) << " apex=" << apex_[0] << ','
    << apex_[1] << ',' << apex_[2];
  if (is_uniform())
    s << " depth=" << uniform_depth_;
  else
    s << " adaptive leaves=" << leaf_count() << " max_depth=" << max_depth();
  return s.str();
}

}  // namespace tetratree
