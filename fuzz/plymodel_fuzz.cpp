// libFuzzer harness: read_ply_model (tetratree's own PLY family) either
// returns a model whose face properties have one value per triangle, or
// throws InputError (fuzz_support.h).
#include "fuzz_support.h"
#include "tetratree/io/ply.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  tetratree::fuzz::read_or_reject(data, size, ".ply", [](const std::string& path) {
    const tetratree::PlyModel m = tetratree::read_ply_model(path);
    const std::size_t n = m.triangles.size();
    for (std::size_t k : {m.faces.node.size(), m.faces.source.size(), m.faces.kase.size()})
      if (k != 0 && k != n) tetratree::fuzz::fail("a face property without one value per triangle");
    for (const auto& t : m.triangles)
      for (auto v : t)
        if (v >= m.points.size()) tetratree::fuzz::fail("an index out of range");
  });
  return 0;
}
