// Baseline (a) of the end-to-end benchmark: the straightforward all-exact
// remesher (every triangle clipped level by level with CGAL's Epeck kernel;
// see baseline_common.h). It builds the same exact model as
// `tetratree remesh` and reports the same counts.
//
//   tetratree_baseline_epeck MESH (--depth D | --adaptive N [--max-depth M])
//                            [--stats OUT.json] [-o OUT.off]
//
// Prints one line "baseline_epeck: ..." and, with --stats, a JSON object with
// input_triangles, input_points, final_triangles, final_points, nodes,
// leaves, pieces, seconds (in-process time after reading the mesh).
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <tuple>

#include "baseline_common.h"
#include "tetratree/system/huge_pages.h"
#include "tetratree/error.h"
#include "tetratree/io/mesh_io.h"

namespace {

using namespace tetratree_bench;

struct Args : BaselineArgs {
  std::string output;
};

Args parse(int argc, char** argv) {
  Args a;
  static_cast<BaselineArgs&>(a) = parse_baseline_args(argc, argv, "tetratree_baseline_epeck", "MESH (--depth D | --adaptive N [--max-depth M]) [--stats S.json] [-o OUT.off]", [&](const std::string& s, auto&& value) {
    if (s != "-o" && s != "--output") return false;
    a.output = value();
    return true;
  });
  return a;
}

// Identity of a new vertex: its support (input edge a < b, or triangle a) and
// its exact point (nothing is welded across supports, DESIGN §2.4).
struct VKey {
  int kind;  // 0 edge, 1 face
  std::uint32_t a, b;
  P3 p;
};
struct VKeyLess {
  bool operator()(const VKey& x, const VKey& y) const {
    if (std::tie(x.kind, x.a, x.b) != std::tie(y.kind, y.a, y.b)) return std::tie(x.kind, x.a, x.b) < std::tie(y.kind, y.a, y.b);
    return CGAL::compare_xyz(x.p, y.p) == CGAL::SMALLER;
  }
};

struct LeafPiece {
  std::uint32_t tri;
  std::vector<std::uint32_t> ids;
};

}  // namespace

int main(int argc, char** argv) {
  // The same memory as the CLI gets (system/huge_pages.h), for a fair ratio.
  tetratree::reexec_with_huge_pages(argv);
  const Args a = parse(argc, argv);
  try {
    const tetratree::Mesh mesh = tetratree::read_mesh(a.input);
    const auto t0 = std::chrono::steady_clock::now();
    tetratree::TreeOptions to;
    const tetratree::Vec3 apex = tetratree::compute_apex(mesh, to);
    const std::uint32_t n_in = static_cast<std::uint32_t>(mesh.points.size());

    std::map<VKey, std::uint32_t, VKeyLess> vertex_id;
    std::vector<P3> fresh;  // new vertices, id - n_in
    std::vector<LeafPiece> pieces;
    EpeckClipper clipper(mesh, apex, tetratree::RootKind::cube, a.spec);
    clipper.run([&](tetratree::NodeKey, std::vector<Piece>& here) {
      for (const Piece& p : here) {
        const auto& T = mesh.triangles[p.tri];
        LeafPiece lp;
        lp.tri = p.tri;
        for (const PV& v : p.v) {
          if (v.corner >= 0) {
            lp.ids.push_back(T[static_cast<std::size_t>(v.corner)]);
            continue;
          }
          VKey key{1, p.tri, 0, v.p};
          if (v.edge >= 0) {
            const std::uint32_t x = T[static_cast<std::size_t>(v.edge)], y = T[static_cast<std::size_t>((v.edge + 1) % 3)];
            key = {0, std::min(x, y), std::max(x, y), v.p};
          }
          auto it = vertex_id.find(key);
          if (it == vertex_id.end()) {
            it = vertex_id.emplace(key, n_in + static_cast<std::uint32_t>(fresh.size())).first;
            fresh.push_back(v.p);
          }
          lp.ids.push_back(it->second);
        }
        pieces.push_back(std::move(lp));
      }
    });
    const tetratree::Tree tree = clipper.tree();
    auto point = [&](std::uint32_t id) -> P3 { return id < n_in ? to_p3(mesh.points[id]) : fresh[id - n_in]; };

    // Non-uniform tree: put on each piece's boundary the vertices of the same
    // triangle (or of its edges, from any triangle) that lie inside its edges.
    std::vector<bool> flats(pieces.size(), false);
    if (!tree.is_uniform()) {
      std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<std::uint32_t>> on_edge;
      for (const auto& kv : vertex_id)
        if (kv.first.kind == 0) on_edge[{kv.first.a, kv.first.b}].push_back(kv.second);
      std::stable_sort(pieces.begin(), pieces.end(), [](const LeafPiece& x, const LeafPiece& y) { return x.tri < y.tri; });
      for (std::size_t i = 0; i < pieces.size();) {
        std::size_t j = i;
        while (j < pieces.size() && pieces[j].tri == pieces[i].tri) ++j;
        std::vector<std::uint32_t> cand;
        for (std::size_t k = i; k < j; ++k)
          for (std::uint32_t id : pieces[k].ids)
            if (id >= n_in) cand.push_back(id);
        const auto& T = mesh.triangles[pieces[i].tri];
        for (int e = 0; e < 3; ++e) {
          auto it = on_edge.find({std::min(T[e], T[(e + 1) % 3]), std::max(T[e], T[(e + 1) % 3])});
          if (it != on_edge.end()) cand.insert(cand.end(), it->second.begin(), it->second.end());
        }
        std::sort(cand.begin(), cand.end());
        cand.erase(std::unique(cand.begin(), cand.end()), cand.end());
        for (std::size_t k = i; k < j; ++k) {
          const std::vector<std::uint32_t> poly = pieces[k].ids;
          std::vector<std::uint32_t> out;
          for (std::size_t s = 0; s < poly.size(); ++s) {
            out.push_back(poly[s]);
            const P3 u = point(poly[s]), w = point(poly[(s + 1) % poly.size()]);
            std::vector<std::pair<K::FT, std::uint32_t>> add;
            for (std::uint32_t c : cand) {
              if (std::find(poly.begin(), poly.end(), c) != poly.end()) continue;
              const P3 x = point(c);
              if (CGAL::collinear(u, x, w) && CGAL::collinear_are_strictly_ordered_along_line(u, x, w))
                add.push_back({CGAL::squared_distance(u, x), c});
            }
            std::sort(add.begin(), add.end(), [](const auto& p, const auto& q) { return p.first < q.first; });
            for (const auto& x : add) out.push_back(x.second);
          }
          flats[k] = out.size() != poly.size();
          pieces[k].ids = std::move(out);
        }
        i = j;
      }
    }

    // Triangulate: a fan, or ear clipping when the piece carries flat vertices.
    std::vector<tetratree::Tri> tris;
    for (std::size_t k = 0; k < pieces.size(); ++k) {
      const auto& v = pieces[k].ids;
      if (!flats[k]) {
        for (std::size_t i = 1; i + 1 < v.size(); ++i) tris.push_back({v[0], v[i], v[i + 1]});
        continue;
      }
      std::vector<std::uint32_t> idx = v;
      while (idx.size() > 3) {
        const std::size_t n = idx.size();
        std::vector<bool> corner(n);
        int corners = 0;
        for (std::size_t i = 0; i < n; ++i)
          corners += (corner[i] = !CGAL::collinear(point(idx[(i + n - 1) % n]), point(idx[i]), point(idx[(i + 1) % n])));
        std::size_t pick = n;
        for (std::size_t i = 0; i < n && pick == n; ++i)
          if (corner[i] && (corners >= 4 || !corner[(i + n - 1) % n] || !corner[(i + 1) % n])) pick = i;
        if (pick == n) throw std::logic_error("baseline: no ear");
        tris.push_back({idx[(pick + n - 1) % n], idx[pick], idx[(pick + 1) % n]});
        idx.erase(idx.begin() + static_cast<std::ptrdiff_t>(pick));
      }
      tris.push_back({idx[0], idx[1], idx[2]});
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    const std::size_t final_points = n_in + fresh.size();
    std::cout << "baseline_epeck: " << mesh.triangles.size() << " triangles / " << n_in << " points -> " << tris.size()
              << " triangles / " << final_points << " points, " << tree.leaf_count() << " leaves (depth "
              << tree.max_depth() << "), " << seconds << " s\n";
    if (!a.stats.empty()) {
      nlohmann::json j = {{"input", a.input},
                          {"input_triangles", mesh.triangles.size()},
                          {"input_points", n_in},
                          {"final_triangles", tris.size()},
                          {"final_points", final_points},
                          {"degenerate_input_triangles", clipper.degenerate()},
                          {"nodes", tree.node_count()},
                          {"leaves", tree.leaf_count()},
                          {"depth", tree.max_depth()},
                          {"pieces", pieces.size()},
                          {"seconds", seconds}};
      std::ofstream(a.stats) << j.dump(2) << "\n";
    }
    if (!a.output.empty()) {
      std::vector<tetratree::Vec3> pts(mesh.points);
      for (const P3& p : fresh) pts.push_back({CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())});
      tetratree::write_off(a.output, pts, tris);
    }
  } catch (const std::exception& e) {
    std::cerr << "tetratree_baseline_epeck: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
