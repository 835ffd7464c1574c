// libFuzzer harness: the model reader (read_model, io/model_io.h) on a .ttx
// file either returns a model or throws InputError (fuzz_support.h).
#include "fuzz_support.h"
#include "tetratree/io/model_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  tetratree::fuzz::read_or_reject(data, size, ".ttb", [](const std::string& path) {
    const tetratree::Model m = tetratree::read_model(path);
    for (const auto& t : m.triangles)
      for (auto v : t)
        if (v >= m.exact_points.size()) tetratree::fuzz::fail("an index out of range");
  });
  return 0;
}
