// libFuzzer harness for the whole pipeline: read -> remesh (depth 1-2, the
// options taken from the input's first byte) -> verify -> model round trip
// (write the exact model as .ttx and .ttb, read each back) -> verify. Bytes 2.. are the mesh
// file, its format chosen by byte 0. A remesh that throws, or a model of our
// own that fails the exact verifier, is a crash.
//
// Byte 0, bit by bit: 0-1 format (off, obj, ply, stl), 2 depth 1 or 2, 3 roots
// cube or octahedron, 4 apex bbox or centroid, 5 arithmetic filtered or
// exact, 6 adaptive (leaves of at most 1 + (byte 1 & 7) triangles, max depth
// 2), 7 one or two threads.
#include <algorithm>
#include <array>
#include <set>

#include "fuzz_support.h"
#include "tetratree/io/mesh_io.h"
#include "tetratree/io/model_io.h"
#include "tetratree/remesh/remesh.h"
#include "tetratree/verify/verify.h"

namespace {
using namespace tetratree;

// Meshes with two triangles on the same three points (in any order) are left
// out until coincident triangles are settled (issue 9, another branch); the
// rest of the pipeline still runs on everything else.
bool has_coincident_triangles(const Mesh& m) {
  std::set<std::array<Vec3, 3>> seen;
  for (const Tri& t : m.triangles) {
    std::array<Vec3, 3> k{m.points[t[0]], m.points[t[1]], m.points[t[2]]};
    std::sort(k.begin(), k.end());
    if (!seen.insert(k).second) return true;
  }
  return false;
}

void expect_ok(const VerifyReport& r, const char* what) {
  if (!r.ok()) fuzz::fail(std::string(what) + " fails the verifier:\n" + r.text());
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 3 || size > 4096) return 0;
  static const char* const ext[] = {".off", ".obj", ".ply", ".stl"};
  const std::uint8_t b0 = data[0], b1 = data[1];
  Mesh mesh;
  try {
    mesh = read_mesh(fuzz::scratch_file(data + 2, size - 2, ext[b0 & 3]));
  } catch (const InputError&) {
    return 0;
  }
  if (mesh.triangles.size() > 32 || has_coincident_triangles(mesh)) return 0;

  RemeshOptions o;
  o.tree.depth = 1 + ((b0 >> 2) & 1);
  o.tree.roots = (b0 >> 3) & 1 ? RootKind::octahedron : RootKind::cube;
  o.tree.apex_mode = (b0 >> 4) & 1 ? ApexMode::centroid : ApexMode::bbox_centre;
  o.arithmetic = (b0 >> 5) & 1 ? Arithmetic::exact : Arithmetic::filtered;
  if ((b0 >> 6) & 1) {
    o.tree.adaptive = true;
    o.tree.max_triangles = 1 + (b1 & 7);
    o.tree.max_depth = 2;
  }
  o.threads = 1 + ((b0 >> 7) & 1);
  o.coordinates = o.exact_coordinates = true;
  try {
    (void)compute_apex(mesh, o.tree);
  } catch (const UsageError&) {  // a centroid beyond the double range: an input the CLI reports
    return 0;
  }
  const Model r = remesh(mesh, o);
  expect_ok(verify(r, mesh), "the model");

  for (const char* ext : {".ttx", ".ttb"}) {
    const std::string model_path = fuzz::scratch_file(nullptr, 0, ext);
    write_model(model_path, r);
    const Model back = read_model(model_path);
    if (back.exact_points != r.exact_points || back.triangles != r.triangles || back.node != r.node ||
        back.source != r.source || back.kase != r.kase)
      fuzz::fail(std::string("the model read back from ") + ext + " differs from the model written");
    expect_ok(verify(back, mesh), "the model read back");
  }
  return 0;
}
