#include "tetratree/mesh/topology.h"

#include <algorithm>
#include <map>
#include <numeric>
#include <unordered_map>

namespace tetratree {

long Topology::genus() const {
  if (!manifold() || !oriented()) return -1;
  const long twice = 2 * static_cast<long>(components) - euler - static_cast<long>(boundary_loops);
  return twice >= 0 && twice % 2 == 0 ? twice / 2 : -1;
}

namespace {
struct UnionFind {
  std::vector<std::uint32_t> p;
  explicit UnionFind(std::size_t n) : p(n) { std::iota(p.begin(), p.end(), 0u); }
  std::uint32_t find(std::uint32_t x) {
    while (p[x] != x) x = p[x] = p[p[x]];
    return x;
  }
  void unite(std::uint32_t a, std::uint32_t b) { p[find(a)] = find(b); }
};
}  // namespace

Topology topology(const std::vector<Vec3>& points, const std::vector<Tri>& all) {
  Topology t;
  t.vertices = points.size();
  t.triangles = all.size();
  // A triangle repeating a corner (a removed triangle's tombstone (a, a, a),
  // or (a, a, b)) has no edges and joins nothing: left out of the rest.
  std::vector<Tri> tris;
  tris.reserve(all.size());
  for (const Tri& f : all)
    if (!repeats_a_corner(f)) tris.push_back(f);
  {
    std::vector<std::uint32_t> order(points.size());
    std::iota(order.begin(), order.end(), 0u);
    std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return points[a] < points[b]; });
    for (std::size_t i = 1; i < order.size(); ++i) t.duplicate_vertices += points[order[i]] == points[order[i - 1]];
  }
  // Directed edge counts per undirected edge.
  std::unordered_map<std::uint64_t, std::array<std::uint32_t, 2>> edges;
  std::vector<char> used(points.size(), 0);
  UnionFind uf(points.size());
  for (const Tri& f : tris) {
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = f[k], b = f[(k + 1) % 3];
      used[a] = 1;
      const std::uint64_t key = (static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
      edges[key][a < b ? 0 : 1]++;
      uf.unite(a, b);
    }
  }
  t.used_vertices = static_cast<std::size_t>(std::count(used.begin(), used.end(), 1));
  t.edges = edges.size();
  std::unordered_map<std::uint32_t, std::vector<std::uint32_t>> boundary_next;  // boundary graph
  for (const auto& [key, c] : edges) {
    const std::uint32_t n = c[0] + c[1];
    if (n == 1) {
      ++t.boundary_edges;
      const std::uint32_t a = static_cast<std::uint32_t>(key >> 32), b = static_cast<std::uint32_t>(key);
      boundary_next[a].push_back(b);
      boundary_next[b].push_back(a);
    } else if (n > 2) {
      ++t.non_manifold_edges;
    } else if (c[0] != 1) {
      ++t.inconsistent_edges;
    }
  }
  // Boundary loops: connected components of the boundary graph.
  {
    std::unordered_map<std::uint32_t, char> seen;
    for (const auto& [v, nb] : boundary_next) {
      if (seen[v]) continue;
      ++t.boundary_loops;
      std::vector<std::uint32_t> stack{v};
      seen[v] = 1;
      while (!stack.empty()) {
        const std::uint32_t x = stack.back();
        stack.pop_back();
        for (std::uint32_t y : boundary_next[x])
          if (!seen[y]) seen[y] = 1, stack.push_back(y);
      }
    }
  }
  // Vertex fans: triangles around a vertex connected through shared edges.
  {
    std::vector<std::vector<std::uint32_t>> around(points.size());
    for (std::uint32_t i = 0; i < tris.size(); ++i)
      for (int k = 0; k < 3; ++k) around[tris[i][k]].push_back(i);
    for (std::uint32_t v = 0; v < points.size(); ++v) {
      const auto& fs = around[v];
      if (fs.size() < 2) continue;
      std::map<std::uint32_t, std::vector<std::size_t>> by_other;  // other vertex -> local faces
      for (std::size_t i = 0; i < fs.size(); ++i)
        for (int k = 0; k < 3; ++k)
          if (tris[fs[i]][k] != v) by_other[tris[fs[i]][k]].push_back(i);
      UnionFind local(fs.size());
      for (const auto& [o, list] : by_other)
        for (std::size_t i = 1; i < list.size(); ++i)
          local.unite(static_cast<std::uint32_t>(list[0]), static_cast<std::uint32_t>(list[i]));
      std::size_t fans = 0;
      for (std::size_t i = 0; i < fs.size(); ++i) fans += local.find(static_cast<std::uint32_t>(i)) == i;
      if (fans > 1) ++t.non_manifold_vertices;
    }
  }
  for (std::uint32_t v = 0; v < points.size(); ++v)
    if (used[v] && uf.find(v) == v) ++t.components;
  t.euler = static_cast<long>(t.used_vertices) - static_cast<long>(t.edges) + static_cast<long>(tris.size());
  return t;
}

}  // namespace tetratree
