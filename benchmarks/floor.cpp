// The bare-kernel floor of issue 14: what splitting a mesh through the tree
// costs with nothing but double arithmetic, to read tetratree's times against.
//
//   tetratree_floor MESH (--depth D) [--reps K] [--stats OUT.json]
//
// Every input triangle is clipped (Sutherland–Hodgman, closed half-spaces, in
// double) by the three face planes of each of the 24 cube roots, then level by
// level down the uniform tree of TT depth D (the tree of `remesh --depth D`:
// the roots and D − 1 levels of subdivision, same apex) by the split planes of
// each node (children 0..2: one plane each; centre: all three). A bounding-sign
// early exit skips a cone when every vertex is strictly outside one of its
// planes and copies the polygon when every vertex is inside all of them. No
// exactness, no tie rule, no vertex identity, no triangulation, no output: the
// pieces are only counted (so that the work stays observable). The split
// planes of every node are computed before the clock starts (tetratree's cone
// cache is built per run and timed).
//
// Prints one line and, with --stats, a JSON object {input_triangles, depth,
// pieces, piece_vertices, seconds} (seconds: the best of K runs of the split,
// mesh reading excluded), read by scripts/benchmark.sh as tool "floor".
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bench_args.h"
#include "tetratree/system/huge_pages.h"
#include "tetratree/error.h"
#include "tetratree/io/mesh_io.h"
#include "tetratree/tree/cone.h"
#include "tetratree/tree/tree.h"

namespace {

using tetratree::Vec3;

struct Plane {
  double n[3];
};

// A convex polygon (relative to O); a triangle clipped by a cone's planes
// keeps at most 3 + 3 vertices, 12 leave room for the intermediate steps.
struct Poly {
  int n = 0;
  Vec3 v[12];
};

inline double side(const Plane& p, const Vec3& x) { return p.n[0] * x[0] + p.n[1] * x[1] + p.n[2] * x[2]; }

// Clip to {side >= 0}; false when nothing is left.
bool clip(const Poly& in, const Plane& p, Poly& out) {
  double s[12];
  int neg = 0;
  for (int i = 0; i < in.n; ++i) neg += (s[i] = side(p, in.v[i])) < 0;
  if (neg == 0) {
    out = in;
    return true;
  }
  if (neg == in.n) return false;
  out.n = 0;
  for (int i = 0; i < in.n; ++i) {
    const int j = i + 1 == in.n ? 0 : i + 1;
    if (s[i] >= 0) out.v[out.n++] = in.v[i];
    if ((s[i] < 0) != (s[j] < 0)) {
      const double t = s[i] / (s[i] - s[j]);
      const Vec3 &a = in.v[i], &b = in.v[j];
      out.v[out.n++] = {a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2])};
    }
  }
  return out.n >= 3;
}

// Clip by the planes whose `negated` bit is off as given and on as negated.
bool clip_all(Poly cur, const Plane* planes, const bool* negated, int k, Poly& out) {
  // Bounding signs first: all outside one plane -> nothing; all inside every one -> as is.
  bool all_in = true;
  for (int q = 0; q < k; ++q) {
    int in = 0;
    for (int i = 0; i < cur.n; ++i) in += (negated[q] ? -side(planes[q], cur.v[i]) : side(planes[q], cur.v[i])) >= 0;
    if (in == 0) return false;
    all_in = all_in && in == cur.n;
  }
  if (all_in) {
    out = cur;
    return true;
  }
  Poly next;
  for (int q = 0; q < k; ++q) {
    Plane p = planes[q];
    if (negated[q]) p = {{-p.n[0], -p.n[1], -p.n[2]}};
    if (!clip(cur, p, next)) return false;
    cur = next;
  }
  out = cur;
  return true;
}

struct Floor {
  int levels = 0;                         // subdivision levels below the roots
  std::vector<std::array<Plane, 3>> root;  // per root: its face planes
  // Split planes per node, per root a complete 4-ary tree in heap order
  // (node i's children 4i + 1 .. 4i + 4) over the levels above the leaves.
  std::vector<std::vector<std::array<Plane, 3>>> split;
  std::size_t pieces = 0, piece_vertices = 0;

  explicit Floor(int depth) : levels(depth - 1) {
    for (const tetratree::Cone& c : tetratree::root_cones(tetratree::RootKind::cube)) {
      std::array<Plane, 3> f;
      for (int i = 0; i < 3; ++i) f[i] = to_plane(c.plane[i]);
      root.push_back(f);
      std::vector<std::array<Plane, 3>> nodes;
      std::vector<tetratree::Cone> cones{c};
      std::size_t interior = 0;
      for (int l = 0, w = 1; l < levels; ++l, w *= 4) interior += static_cast<std::size_t>(w);
      for (std::size_t i = 0; i < interior; ++i) {
        const auto s = tetratree::split_forms(cones[i]);
        nodes.push_back({to_plane(s[0]), to_plane(s[1]), to_plane(s[2])});
        for (int k = 0; k < 4; ++k) cones.push_back(tetratree::child_cone(cones[i], k));
      }
      split.push_back(std::move(nodes));
    }
  }

  static Plane to_plane(const tetratree::IVec3& g) {
    return {{static_cast<double>(g[0]), static_cast<double>(g[1]), static_cast<double>(g[2])}};
  }

  void descend(const Poly& p, std::size_t r, std::size_t node, int level) {
    if (level == levels) {
      ++pieces;
      piece_vertices += static_cast<std::size_t>(p.n);
      return;
    }
    const std::array<Plane, 3>& s = split[r][node];
    static const bool pos[3] = {false, false, false}, neg[3] = {true, true, true};
    Poly child;
    for (int k = 0; k < 3; ++k)
      if (clip_all(p, &s[static_cast<std::size_t>(k)], pos, 1, child)) descend(child, r, 4 * node + 1 + static_cast<std::size_t>(k), level + 1);
    if (clip_all(p, s.data(), neg, 3, child)) descend(child, r, 4 * node + 4, level + 1);
  }

  void run(const tetratree::Mesh& mesh, const Vec3& o) {
    pieces = piece_vertices = 0;
    static const bool pos[3] = {false, false, false};
    for (const tetratree::Tri& t : mesh.triangles) {
      Poly p;
      p.n = 3;
      for (int k = 0; k < 3; ++k) {
        const Vec3& x = mesh.points[t[static_cast<std::size_t>(k)]];
        p.v[k] = {x[0] - o[0], x[1] - o[1], x[2] - o[2]};
      }
      Poly in_root;
      for (std::size_t r = 0; r < root.size(); ++r)
        if (clip_all(p, root[r].data(), pos, 3, in_root)) descend(in_root, r, 0, 0);
    }
  }
};

}  // namespace

int main(int argc, char** argv) {
  // The same memory as the CLI gets (system/huge_pages.h), for a fair ratio.
  tetratree::reexec_with_huge_pages(argv);
  int reps = 3;
  const std::string usage_line = "MESH --depth D [--reps K] [--stats OUT.json]";
  const tetratree_bench::BaselineArgs a =
      tetratree_bench::parse_baseline_args(argc, argv, "tetratree_floor", usage_line, [&](const std::string& s, auto&& value) {
        if (s != "--reps") return false;
        reps = std::stoi(value());
        return true;
      });
  const int depth = a.spec.depth;
  const std::string &input = a.input, &stats = a.stats;
  if (a.spec.adaptive || depth < 1 || depth > 7 || reps < 1) {
    std::cerr << "tetratree_floor: uniform depths 1..7 only, --reps at least 1\nusage: tetratree_floor " << usage_line << "\n";
    return 2;
  }
  try {
    const tetratree::Mesh mesh = tetratree::read_mesh(input);
    tetratree::TreeOptions to;
    to.depth = depth;
    const Vec3 apex = tetratree::compute_apex(mesh, to);
    Floor f(depth);
    double best = 1e300;
    for (int r = 0; r < reps; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      f.run(mesh, apex);
      best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    std::cout << "floor: " << mesh.triangles.size() << " triangles, depth " << depth << ": " << f.pieces << " pieces ("
              << f.piece_vertices << " vertices) in " << best * 1e3 << " ms (best of " << reps << ")\n";
    if (!stats.empty()) {
      const nlohmann::json j = {{"input", input},   {"input_triangles", mesh.triangles.size()},
                                {"depth", depth},   {"pieces", f.pieces},
                                {"piece_vertices", f.piece_vertices}, {"seconds", best}};
      std::ofstream out(stats);
      out << j.dump(2) << "\n";
      if (!out) throw tetratree::InputError(stats, "cannot write");
    }
  } catch (const std::exception& e) {
    std::cerr << "tetratree_floor: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
