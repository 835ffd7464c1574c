// Deforming the exact model vs rebuilding it (README "Deformation",
// scripts/benchmark.sh section `deform`). In process, the model in memory:
//
//   tetratree_deform_compare [--depth D] [--frames N] [--threads T] [--csv] MESH...
//
// Per mesh: remesh it (filtered, exact coordinates: the model a user holds),
// then, for one rotation about a generic axis through the apex,
//   rebuild   the classical route: the rotation applied to the input vertices
//             in double, then build_tree + remesh again (double output);
//   prepare   Deformer(model, input): per-vertex leaf coordinates, once per model;
//   deform    apply the rotation to the tree + the correctly rounded double points;
//   exact     the exact points of the deformed model (rationals);
//   frames    an animation: N frames of a rotation (and of a twist), each apply +
//             double points, in frames per second.
// Prints one markdown row per mesh (or CSV) with both sizes and the ratio.
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <string>
#include <vector>

#include "tetratree/deform/deform.h"
#include "tetratree/io/mesh_io.h"
#include "tetratree/remesh/remesh.h"

using namespace tetratree;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

template <class F>
double timed(F f) {
  const auto t = std::chrono::steady_clock::now();
  f();
  return seconds_since(t);
}

}  // namespace

int main(int argc, char** argv) {
  int depth = 4, frames = 100, threads = 1;
  bool csv = false;
  std::vector<std::string> meshes;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--depth" && i + 1 < argc) depth = std::atoi(argv[++i]);
    else if (a == "--frames" && i + 1 < argc) frames = std::atoi(argv[++i]);
    else if (a == "--threads" && i + 1 < argc) threads = std::atoi(argv[++i]);
    else if (a == "--csv") csv = true;
    else if (!a.empty() && a[0] == '-') {
      std::cerr << "usage: tetratree_deform_compare [--depth D] [--frames N] [--threads T] [--csv] MESH...\n";
      return 2;
    } else meshes.push_back(a);
  }
  if (csv)
    std::cout << "mesh,input_triangles,depth,remesh_s,rebuild_s,rebuild_triangles,rebuild_points,prepare_s,deform_s,"
                 "deformed_triangles,deformed_points,ratio,ratio_with_prepare,exact_s,fallbacks,rotate_fps,twist_fps\n";
  else
    std::cout << "| mesh | input tris | depth | rebuild (s) | rebuild tris / pts | prepare (s) | deform (s) | deformed tris / pts | "
                 "ratio | ratio incl. prepare | exact points (s) | rotate fps | twist fps |\n"
                 "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  try {
    for (const std::string& path : meshes) {
      const Mesh mesh = read_mesh(path);
      RemeshOptions o;
      o.tree.depth = depth;
      o.threads = threads;
      Model model;
      const double remesh_s = timed([&] { model = remesh(mesh, o); });
      const RVec3 apex = to_rational(model.tree.apex());
      const RVec3 axis{Rational(1), Rational(2), Rational(3)};
      Deformation rot;
      rot.kind = Deformation::Kind::affine;
      rot.affine = rotation(axis, 30, apex);
      rot.name = "rotate";

      // The classical route: move the input in double, rebuild everything.
      Model rebuilt;
      const double rebuild_s = timed([&] {
        Mesh moved = mesh;
        for (Vec3& p : moved.points) p = to_double(rot.affine.apply(to_rational(p)));
        RemeshOptions r;
        r.tree.depth = depth;
        r.threads = threads;
        r.exact_coordinates = false;
        rebuilt = remesh(moved, r);
      });

      std::unique_ptr<Deformer> df;
      const double prepare_s = timed([&] { df = std::make_unique<Deformer>(model, mesh); });
      std::vector<Vec3> pts;
      std::size_t fallbacks = 0;
      RayState target;
      double apply_s = 0;
      const double deform_s = timed([&] {
        apply_s = timed([&] { target = apply(rot, df->rays(), df->state()); });
        pts = df->double_points(target, &fallbacks, threads);
      });
      std::vector<RVec3> exact;
      const double exact_s = timed([&] { exact = df->exact_points(target, threads); });

      auto fps = [&](bool twist) {
        const double s = timed([&] {
          for (int f = 0; f < frames; ++f) {
            Deformation d;
            if (twist) {
              d.kind = Deformation::Kind::field;
              d.field.kind = FieldKind::twist;
              d.field.amount = 90.0 * f / frames;
            } else {
              d.kind = Deformation::Kind::affine;
              d.affine = rotation(axis, 360.0 * f / frames, apex);
            }
            d.name = twist ? "twist" : "rotate";
            pts = df->double_points(apply(d, df->rays(), df->state()), nullptr, threads);
          }
        });
        return frames / s;
      };
      const double rot_fps = frames > 0 ? fps(false) : 0, twist_fps = frames > 0 ? fps(true) : 0;
      const std::string name = path.substr(path.find_last_of('/') + 1);
      const double ratio = rebuild_s / deform_s, ratio_p = rebuild_s / (deform_s + prepare_s);
      (void)remesh_s;
      std::cerr << name << ": apply " << apply_s << " s, points " << deform_s - apply_s << " s, " << fallbacks
                << " exact fallbacks\n";
      if (csv) {
        std::cout << name << ',' << mesh.triangles.size() << ',' << depth << ',' << remesh_s << ',' << rebuild_s << ','
                  << rebuilt.triangles.size() << ',' << rebuilt.vertex_count() << ',' << prepare_s << ',' << deform_s << ','
                  << model.triangles.size() << ',' << pts.size() << ',' << ratio << ',' << ratio_p << ',' << exact_s << ','
                  << fallbacks << ',' << rot_fps << ',' << twist_fps << "\n";
      } else {
        std::cout << std::fixed << "| " << name << " | " << mesh.triangles.size() << " | " << depth << " | "
                  << std::setprecision(3) << rebuild_s << " | " << rebuilt.triangles.size() << " / " << rebuilt.vertex_count()
                  << " | " << prepare_s << " | " << std::setprecision(4) << deform_s << " | " << model.triangles.size()
                  << " / " << pts.size() << " | " << std::setprecision(1) << ratio << "x | " << ratio_p << "x | "
                  << std::setprecision(3) << exact_s << " | ";
        if (frames > 0) std::cout << std::setprecision(1) << rot_fps << " | " << twist_fps << " |\n";
        else std::cout << "- | - |\n";
      }
      std::cout.flush();
    }
  } catch (const std::exception& e) {
    std::cerr << "tetratree_deform_compare: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
