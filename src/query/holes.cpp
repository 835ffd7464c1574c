#include "tetratree/query/holes.h"

#include <cmath>
#include <map>
#include <sstream>
#include <unordered_map>
#include <unordered_set>

namespace tetratree {

namespace {

std::uint64_t edge_key(std::uint32_t a, std::uint32_t b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(a) << 32) | b;
}

std::unordered_map<std::uint64_t, std::uint32_t> edge_counts(const std::vector<Tri>& triangles) {
  std::unordered_map<std::uint64_t, std::uint32_t> count;
  count.reserve(triangles.size() * 2);
  for (const Tri& t : triangles)
    for (int i = 0; i < 3; ++i) ++count[edge_key(t[i], t[(i + 1) % 3])];
  return count;
}

// Loops with, per loop edge, the triangle it belongs to.
std::vector<std::pair<BoundaryLoop, std::vector<std::uint32_t>>> loops_with_triangles(
    const std::vector<Vec3>& points, const std::vector<Tri>& triangles) {
  const auto count = edge_counts(triangles);
  // Directed boundary edges by tail vertex (ordered map: loops in a fixed order).
  std::multimap<std::uint32_t, std::pair<std::uint32_t, std::uint32_t>> next;  // tail -> (head, triangle)
  for (std::size_t t = 0; t < triangles.size(); ++t)
    for (int i = 0; i < 3; ++i) {
      const std::uint32_t a = triangles[t][i], b = triangles[t][(i + 1) % 3];
      if (count.at(edge_key(a, b)) == 1) next.emplace(a, std::make_pair(b, static_cast<std::uint32_t>(t)));
    }
  std::vector<std::pair<BoundaryLoop, std::vector<std::uint32_t>>> out;
  auto length = [&](std::uint32_t a, std::uint32_t b) {
    if (points.empty()) return 0.0;
    double s = 0;
    for (int k = 0; k < 3; ++k) s += (points[a][k] - points[b][k]) * (points[a][k] - points[b][k]);
    return std::sqrt(s);
  };
  while (!next.empty()) {
    BoundaryLoop loop;
    std::vector<std::uint32_t> tris;
    auto it = next.begin();
    const std::uint32_t start = it->first;
    std::uint32_t v = start;
    while (it != next.end()) {
      const auto [head, tri] = it->second;
      loop.vertices.push_back(v);
      loop.length += length(v, head);
      tris.push_back(tri);
      next.erase(it);
      v = head;
      if (v == start) break;
      it = next.find(v);
    }
    out.emplace_back(std::move(loop), std::move(tris));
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
