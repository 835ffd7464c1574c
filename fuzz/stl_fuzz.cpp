// libFuzzer harness: the STL reader (read_mesh on a .stl file) either
// returns a valid mesh or throws InputError (fuzz_support.h).
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  tetratree::fuzz::read_mesh_or_reject(data, size, ".stl");
  return 0;
}
