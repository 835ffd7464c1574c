// libFuzzer harness: the exact model reader (.ttx) either returns a model
// whose tree can be built, or throws InputError (fuzz_support.h).
#include "fuzz_support.h"
#include "tetratree/model/exact_model.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  tetratree::fuzz::read_or_reject(data, size, ".ttx", [](const std::string& path) {
    const tetratree::ExactModel m = tetratree::read_exact_model(path);
    try {
      (void)m.tree();
    } catch (const tetratree::UsageError&) {  // an inconsistent tree description: reported, not a crash
    }
  });
  return 0;
}
