// Baseline (b) of the end-to-end benchmark: what a CGAL user would write
// without tetratree. The mesh becomes a CGAL::Surface_mesh of Epeck points;
// for every leaf cone of the tree a closed clipper is made (the cone truncated
// far beyond the mesh: the tetrahedron O, O + L·a, O + L·b, O + L·c) and a
// copy of the mesh is clipped by it with Polygon_mesh_processing::clip
// (corefinement, clip_volume = false). The result is the triangles of all the
// clipped copies: every triangle in one leaf cone, but neither minimal (the
// corefinement retriangulates) nor conforming across leaves (each copy has its
// own vertices). Only mesh reading, the apex and the cones come from tetratree.
//
//   tetratree_baseline_pmp MESH (--depth D | --adaptive N [--max-depth M])
//                          [--stats OUT.json] [--budget SECONDS]
//
// Adaptive trees are built first with the exact clipper of baseline (a)
// (baseline_common.h); that time is included. --budget stops after the given
// in-process time (the JSON then has "complete": false) and exits with 3.
#include <CGAL/Polygon_mesh_processing/clip.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/generators.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "baseline_common.h"
#include "tetratree/system/huge_pages.h"
#include "tetratree/io/mesh_io.h"

namespace PMP = CGAL::Polygon_mesh_processing;

namespace {

using namespace tetratree_bench;
using SM = CGAL::Surface_mesh<P3>;

struct Args : BaselineArgs {
  double budget = 0;  // 0: none
};

Args parse(int argc, char** argv) {
  Args a;
  static_cast<BaselineArgs&>(a) = parse_baseline_args(argc, argv, "tetratree_baseline_pmp", "MESH (--depth D | --adaptive N [--max-depth M]) [--stats S.json] [--budget SECONDS]", [&](const std::string& s, auto&& value) {
    if (s != "--budget") return false;
    a.budget = std::stod(value());
    return true;
  });
  return a;
}

}  // namespace

int main(int argc, char** argv) {
  // The same memory as the CLI gets (system/huge_pages.h), for a fair ratio.
  tetratree::reexec_with_huge_pages(argv);
  const Args a = parse(argc, argv);
  try {
    const tetratree::Mesh mesh = tetratree::read_mesh(a.input);
    const auto t0 = std::chrono::steady_clock::now();
    auto elapsed = [&]() { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
    const tetratree::Vec3 apex = tetratree::compute_apex(mesh, tetratree::TreeOptions());
    const P3 O = to_p3(apex);

    // Surface_mesh from the triangle soup (reoriented only if needed).
    std::vector<P3> points;
    for (const auto& p : mesh.points) points.push_back(to_p3(p));
    std::vector<std::vector<std::size_t>> polys;
    for (const auto& t : mesh.triangles) polys.push_back({t[0], t[1], t[2]});
    if (!PMP::is_polygon_soup_a_polygon_mesh(polys)) PMP::orient_polygon_soup(points, polys);
    SM sm;
    PMP::polygon_soup_to_polygon_mesh(points, polys, sm);

    // The tree: uniform, or adaptive by baseline (a)'s exact clipper.
    tetratree::Tree tree = tetratree::Tree::uniform(tetratree::RootKind::cube, apex, a.spec.depth);
    if (a.spec.adaptive) {
      EpeckClipper clipper(mesh, apex, tetratree::RootKind::cube, a.spec);
      clipper.run([](tetratree::NodeKey, std::vector<Piece>&) {});
      tree = clipper.tree();
    }
    const double tree_seconds = elapsed();

    // L: every cube-root cone's rays end on a plane at max-norm distance 1
    // from O, so a cone truncated at L > the mesh's max-norm radius holds all
    // of the mesh it contains. A power of two keeps L * ray exact.
    double R = 0;
    for (const auto& p : mesh.points)
      for (int i = 0; i < 3; ++i) R = std::max(R, std::abs(p[i] - apex[i]));
    const double L = std::ldexp(1.0, static_cast<int>(std::ceil(std::log2(R + 1))) + 2);

    std::size_t triangles = 0, vertices = 0, leaves_done = 0, nonempty = 0, nonmanifold = 0;
    bool complete = true;
    for (tetratree::NodeKey leaf : tree.leaves()) {
      if (a.budget > 0 && elapsed() > a.budget) {
        complete = false;
        break;
      }
      const tetratree::Cone cone = tree.cone(leaf);
      auto far = [&](int i) {
        return O + K::Vector_3(cone.ray[i][0], cone.ray[i][1], cone.ray[i][2]) * K::FT(L);
      };
      SM clipper;
      CGAL::make_tetrahedron(O, far(0), far(1), far(2), clipper);
      if (!PMP::is_outward_oriented(clipper)) PMP::reverse_face_orientations(clipper);
      SM copy = sm;
      if (!PMP::clip(copy, clipper, CGAL::parameters::clip_volume(false))) ++nonmanifold;
      triangles += copy.number_of_faces();
      vertices += copy.number_of_vertices();
      nonempty += copy.number_of_faces() > 0;
      ++leaves_done;
    }
    const double seconds = elapsed();
    std::cout << "baseline_pmp: " << mesh.triangles.size() << " triangles -> " << triangles << " triangles / "
              << vertices << " vertices (not merged across leaves), " << leaves_done << "/" << tree.leaf_count()
              << " leaves clipped (" << nonempty << " non-empty), " << seconds << " s"
              << (complete ? "" : " [budget exceeded]") << "\n";
    if (!a.stats.empty()) {
      nlohmann::json j = {{"input", a.input},
                          {"input_triangles", mesh.triangles.size()},
                          {"final_triangles", triangles},
                          {"final_vertices", vertices},
                          {"leaves", tree.leaf_count()},
                          {"leaves_done", leaves_done},
                          {"nonempty_leaves", nonempty},
                          {"nonmanifold_results", nonmanifold},
                          {"complete", complete},
                          {"tree_seconds", tree_seconds},
                          {"seconds", seconds}};
      std::ofstream(a.stats) << j.dump(2) << "\n";
    }
    return complete ? 0 : 3;
  } catch (const std::exception& e) {
    std::cerr << "tetratree_baseline_pmp: " << e.what() << "\n";
    return 1;
  }
}
