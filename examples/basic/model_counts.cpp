// Reads a mesh, builds its exact model at uniform depth 3 (filtered
// arithmetic), proves it with the exact verifier and prints the counts.
//   model_counts MESH [DEPTH]
#include <cstdlib>
#include <iostream>

#include "tetratree/error.h"
#include "tetratree/io/mesh_io.h"
#include "tetratree/remesh/remesh.h"
#include "tetratree/verify/verify.h"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: model_counts MESH [DEPTH]\n";
    return 2;
  }
  try {
    const tetratree::Mesh mesh = tetratree::read_mesh(argv[1]);
    tetratree::RemeshOptions options;
    options.tree.depth = argc > 2 ? std::atoi(argv[2]) : 3;
    const tetratree::Model model = tetratree::remesh(mesh, options);
    const tetratree::VerifyReport report = tetratree::verify(model, mesh);
    std::cout << "input: " << mesh.triangles.size() << " triangles / " << mesh.points.size() << " points\n"
              << "model: " << model.triangles.size() << " triangles / " << model.vertex_count() << " points in "
              << model.tree.leaf_count() << " leaves\n"
              << "verified: " << (report.ok() ? "all properties hold" : "VIOLATIONS") << "\n";
    return report.ok() ? 0 : 1;
  } catch (const tetratree::Error& e) {
    std::cerr << "model_counts: " << e.what() << "\n";
    return 1;
  }
}
