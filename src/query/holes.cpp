#include "tetratree/query/holes.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <unordered_map>
#include <unordered_set>

#include "tetratree/error.h"

namespace tetratree {

namespace {

std::uint64_t edge_key(std::uint32_t a, std::uint32_t b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(a) << 32) | b;
}

// Triangles per edge. A triangle repeating a corner (a tombstone (a, a, a),
// or (a, a, b), which names edge a–b twice) adds nothing odd: its "edges"
// from a vertex to itself are no edges.
std::unordered_map<std::uint64_t, std::uint32_t> edge_counts(const std::vector<Tri>& triangles) {
  std::unordered_map<std::uint64_t, std::uint32_t> count;
  count.reserve(triangles.size() * 2);
  for (const Tri& t : triangles)
    for (int i = 0; i < 3; ++i)
      if (t[i] != t[(i + 1) % 3]) ++count[edge_key(t[i], t[(i + 1) % 3])];
  return count;
}

// Loops with, per loop edge, the triangle it belongs to. A boundary edge is
// an edge with an odd number of triangles (the parity point in solid needs),
// directed as in the first of them; every vertex then has an even number of
// boundary edges, so a walk that leaves each vertex by an unused edge closes
// at its start. The walk takes, at each vertex, its first unused boundary
// edge leaving it in its triangle's direction, else the first one entering
// it (a wrongly oriented triangle, or an odd non-manifold edge), walked
// backwards; loops start at the lowest vertex with an unused edge.
std::vector<std::pair<BoundaryLoop, std::vector<std::uint32_t>>> loops_with_triangles(
    const std::vector<Vec3>& points, const std::vector<Tri>& triangles) {
  auto count = edge_counts(triangles);
  struct Edge {
    std::uint32_t a, b, tri;
  };
  std::vector<Edge> edges;  // in triangle order
  std::uint32_t n_vertices = 0;
  for (std::size_t t = 0; t < triangles.size(); ++t)
    for (int i = 0; i < 3; ++i) {
      const std::uint32_t a = triangles[t][i], b = triangles[t][(i + 1) % 3];
      if (a == b) continue;
      // An odd edge is taken once, from its first triangle: its count is
      // then set to 0 (even), so later triangles pass it by.
      std::uint32_t& c = count.at(edge_key(a, b));
      if (c % 2 == 0) continue;
      c = 0;
      edges.push_back({a, b, static_cast<std::uint32_t>(t)});
      n_vertices = std::max(n_vertices, std::max(a, b) + 1);
    }
  // Per vertex: the edges leaving it, then those entering it, each in edge order.
  std::vector<std::uint32_t> at(n_vertices + 1, 0), around(2 * edges.size());
  for (const Edge& e : edges) ++at[e.a + 1], ++at[e.b + 1];
  for (std::uint32_t v = 0; v < n_vertices; ++v) at[v + 1] += at[v];
  {
    std::vector<std::uint32_t> next(at.begin(), at.end() - 1);
    for (std::uint32_t k = 0; k < edges.size(); ++k) around[next[edges[k].a]++] = k;
    for (std::uint32_t k = 0; k < edges.size(); ++k) around[next[edges[k].b]++] = k;
  }
  std::vector<char> used(edges.size(), 0);
  std::vector<std::uint32_t> first(at.begin(), at.end() - 1);  // per vertex: no unused edge before it
  auto unused_edge = [&](std::uint32_t v) -> std::int64_t {
    while (first[v] < at[v + 1] && used[around[first[v]]]) ++first[v];
    return first[v] < at[v + 1] ? static_cast<std::int64_t>(around[first[v]]) : -1;
  };
  auto length = [&](std::uint32_t a, std::uint32_t b) {
    if (points.empty()) return 0.0;
    double s = 0;
    for (int k = 0; k < 3; ++k) s += (points[a][k] - points[b][k]) * (points[a][k] - points[b][k]);
    return std::sqrt(s);
  };
  std::vector<std::pair<BoundaryLoop, std::vector<std::uint32_t>>> out;
  for (std::uint32_t start = 0; start < n_vertices; ++start) {
    while (unused_edge(start) >= 0) {
      BoundaryLoop loop;
      std::vector<std::uint32_t> tris;
      std::uint32_t v = start;
      do {
        const std::int64_t k = unused_edge(v);
        TETRATREE_CHECK(k >= 0, "a boundary walk stopped before its start");
        const Edge& e = edges[static_cast<std::size_t>(k)];
        used[static_cast<std::size_t>(k)] = 1;
        const std::uint32_t w = e.a == v ? e.b : e.a;
        loop.vertices.push_back(v);
        loop.length += length(v, w);
        tris.push_back(e.tri);
        v = w;
      } while (v != start);
      out.emplace_back(std::move(loop), std::move(tris));
    }
  }
  return out;
}

}  // namespace

std::vector<BoundaryLoop> boundary_loops(const std::vector<Vec3>& points, const std::vector<Tri>& triangles) {
  std::vector<BoundaryLoop> out;
  for (auto& l : loops_with_triangles(points, triangles)) out.push_back(std::move(l.first));
  return out;
}

std::vector<BoundaryLoop> holes(const Model& model) {
  std::vector<Vec3> pts = model.points;
  if (!model.exact_points.empty()) {
    pts.clear();
    for (const RVec3& p : model.exact_points) pts.push_back(to_double(p));
  }
  std::vector<BoundaryLoop> out;
  for (auto& [loop, tris] : loops_with_triangles(pts, model.triangles)) {
    std::unordered_set<NodeKey> seen;
    for (std::uint32_t t : tris)
      if (seen.insert(model.node[t]).second) loop.leaves.push_back(model.node[t]);
    out.push_back(std::move(loop));
  }
  return out;
}

std::size_t odd_edges(const std::vector<Tri>& triangles) {
  std::size_t n = 0;
  for (const auto& [k, c] : edge_counts(triangles)) n += c % 2;
  return n;
}

std::string describe_loops(const std::vector<BoundaryLoop>& loops, std::size_t max_vertices) {
  std::ostringstream s;
  s << loops.size() << " boundary loop" << (loops.size() == 1 ? "" : "s");
  for (std::size_t i = 0; i < loops.size(); ++i) {
    const auto& l = loops[i];
    s << (i ? "; " : ": ") << "loop " << i << " (" << l.vertices.size() << " edges, length " << l.length << ", vertices";
    for (std::size_t j = 0; j < l.vertices.size() && j < max_vertices; ++j) s << ' ' << l.vertices[j];
    if (l.vertices.size() > max_vertices) s << " ...";
    s << ")";
  }
  return s.str();
}

}  // namespace tetratree
