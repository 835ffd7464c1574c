#include "tetratree/update/canonical.h"

#include <algorithm>
#include <numeric>
#include <sstream>
#include <tuple>

namespace tetratree {

namespace {

auto support_key(const NewVertex& v) { return std::tie(v.support.kind, v.support.a, v.support.b); }

}  // namespace

Model canonicalize(const Model& m) {
  const std::size_t n_in = m.input_points, n_new = m.new_vertices.size();
  std::vector<std::uint32_t> by_def(n_new);
  std::iota(by_def.begin(), by_def.end(), 0u);
  // By support, then by definition (which fixes the point).
  std::sort(by_def.begin(), by_def.end(), [&](std::uint32_t x, std::uint32_t y) {
    const NewVertex &a = m.new_vertices[x], &b = m.new_vertices[y];
    if (support_key(a) != support_key(b)) return support_key(a) < support_key(b);
    return a.dir < b.dir;
  });
  std::vector<std::uint32_t> rank(n_new);
  for (std::size_t k = 0; k < n_new; ++k) rank[by_def[k]] = static_cast<std::uint32_t>(n_in + k);
  Model c;
  c.tree = m.tree;
  c.deformed = m.deformed;
  c.input = m.input;
  c.input_points = n_in;
  c.approximate = m.approximate;
  c.stats = m.stats;
  for (std::uint32_t j : by_def) c.new_vertices.push_back(m.new_vertices[j]);
  auto permute_points = [&](const auto& from, auto& to) {
    if (from.size() != n_in + n_new) {
      to = from;  // absent (or inconsistent: left for same_model to report)
      return;
    }
    to.assign(from.begin(), from.begin() + static_cast<std::ptrdiff_t>(n_in));
    for (std::uint32_t j : by_def) to.push_back(from[n_in + j]);
  };
  permute_points(m.points, c.points);
  permute_points(m.exact_points, c.exact_points);
  std::vector<Tri> tris = m.triangles;
  for (Tri& t : tris)
    for (auto& v : t)
      if (v >= n_in && v - n_in < n_new) v = rank[v - n_in];
  const std::size_t nt = tris.size();
  const bool full = m.node.size() == nt && m.source.size() == nt;
  std::vector<std::uint32_t> order(nt);
  std::iota(order.begin(), order.end(), 0u);
  if (full)
    std::sort(order.begin(), order.end(), [&](std::uint32_t x, std::uint32_t y) {
      return std::tie(m.source[x], m.node[x], tris[x]) < std::tie(m.source[y], m.node[y], tris[y]);
    });
  for (std::uint32_t i : order) {
    c.triangles.push_back(tris[i]);
    if (i < m.node.size()) c.node.push_back(m.node[i]);
    if (i < m.source.size()) c.source.push_back(m.source[i]);
    if (i < m.kase.size()) c.kase.push_back(m.kase[i]);
  }
  return c;
}

std::string same_model(const Model& a0, const Model& b0) {
  std::ostringstream s;
  if (a0.tree.roots() != b0.tree.roots() || a0.tree.apex() != b0.tree.apex() ||
      a0.tree.uniform_depth() != b0.tree.uniform_depth() || a0.tree.leaves() != b0.tree.leaves())
    return "different trees: " + a0.tree.describe() + " / " + b0.tree.describe();
  if (a0.input != b0.input) return "different input fingerprints";
  if (a0.input_points != b0.input_points)
    return "input points " + std::to_string(a0.input_points) + " / " + std::to_string(b0.input_points);
  if (a0.new_vertices.size() != b0.new_vertices.size())
    return "new vertices " + std::to_string(a0.new_vertices.size()) + " / " + std::to_string(b0.new_vertices.size());
  if (a0.triangles.size() != b0.triangles.size())
    return "triangles " + std::to_string(a0.triangles.size()) + " / " + std::to_string(b0.triangles.size());
  const Model a = canonicalize(a0), b = canonicalize(b0);
  for (std::size_t j = 0; j < a.new_vertices.size(); ++j)
    if (!(a.new_vertices[j] == b.new_vertices[j])) {
      const NewVertex &x = a.new_vertices[j], &y = b.new_vertices[j];
      s << "new vertex " << j << " (canonical order): support " << int(x.support.kind) << ":" << x.support.a << ","
        << x.support.b << " dir " << x.dir[0] << "," << x.dir[1] << "," << x.dir[2] << " / support "
        << int(y.support.kind) << ":" << y.support.a << "," << y.support.b << " dir " << y.dir[0] << "," << y.dir[1]
        << "," << y.dir[2];
      return s.str();
    }
  if (!a.points.empty() && !b.points.empty() && a.points != b.points) {
    for (std::size_t i = 0; i < a.points.size(); ++i)
      if (a.points[i] != b.points[i]) return "double coordinates of vertex " + std::to_string(i) + " differ";
    return "double coordinates differ";
  }
  if (!a.exact_points.empty() && !b.exact_points.empty()) {
    if (a.exact_points.size() != b.exact_points.size()) return "exact point counts differ";
    for (std::size_t i = 0; i < a.exact_points.size(); ++i)
      if (a.exact_points[i] != b.exact_points[i]) return "exact coordinates of vertex " + std::to_string(i) + " differ";
  }
  for (std::size_t f = 0; f < a.triangles.size(); ++f) {
    if (a.triangles[f] != b.triangles[f] || a.node[f] != b.node[f] || a.source[f] != b.source[f] ||
        (a.kase.size() == b.kase.size() && a.kase[f] != b.kase[f])) {
      s << "triangle " << f << " (canonical order): (" << a.triangles[f][0] << "," << a.triangles[f][1] << ","
        << a.triangles[f][2] << ") leaf " << a.node[f] << " source " << a.source[f] << " / (" << b.triangles[f][0]
        << "," << b.triangles[f][1] << "," << b.triangles[f][2] << ") leaf " << b.node[f] << " source "
        << b.source[f];
      return s.str();
    }
  }
  if (a.kase.size() != b.kase.size()) return "case codes present in one model only";
  return "";
}

}  // namespace tetratree
