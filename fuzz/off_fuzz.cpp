// libFuzzer harness: the OFF reader (read_mesh on a .off file) either
// returns a valid mesh or throws InputError (fuzz_support.h).
#include <cmath>

#include "fuzz_support.h"
#include "tetratree/io/mesh_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  tetratree::fuzz::read_or_reject(data, size, ".off", [](const std::string& path) {
    const tetratree::Mesh m = tetratree::read_mesh(path);
    // What read_mesh promises: finite coordinates, indices in range, a face.
    if (m.triangles.empty()) tetratree::fuzz::fail("a mesh without triangles");
    for (const auto& p : m.points)
      for (double c : p)
        if (!std::isfinite(c)) tetratree::fuzz::fail("a non-finite coordinate");
    for (const auto& t : m.triangles)
      for (auto v : t)
        if (v >= m.points.size()) tetratree::fuzz::fail("an index out of range");
  });
  return 0;
}
