// system/huge_pages.h: the GLIBC_TUNABLES value, and the CLI started again
// with malloc on huge pages where the kernel leaves them to the program,
// with the same output either way.
#include "tetratree/system/huge_pages.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <nlohmann/json.hpp>

#include "../test_support.h"

namespace tetratree {
namespace {

using test::slurp;

// Sets an environment variable for the scope of a test (the CLI runs inherit
// it), and puts back what was there.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) had_ = true, old_ = old;
    if (value) setenv(name, value, 1);
    else unsetenv(name);
  }
  ~ScopedEnv() {
    if (had_) setenv(name_, old_.c_str(), 1);
    else unsetenv(name_);
  }

 private:
  const char* name_;
  bool had_ = false;
  std::string old_;
};

TEST(HugePages, TheTunableIsAddedToWhatIsThere) {
  const std::string heap =
      ":glibc.malloc.top_pad=33554432:glibc.malloc.mmap_threshold=33554432:glibc.malloc.trim_threshold=1073741824";
  EXPECT_EQ(tunables_with_huge_pages(nullptr), "glibc.malloc.hugetlb=1" + heap);
  EXPECT_EQ(tunables_with_huge_pages(""), "glibc.malloc.hugetlb=1" + heap);
  EXPECT_EQ(tunables_with_huge_pages("glibc.malloc.arena_max=2"), "glibc.malloc.arena_max=2:glibc.malloc.hugetlb=1" + heap);
  // A name that only begins like it is another tunable.
  EXPECT_EQ(tunables_with_huge_pages("glibc.malloc.hugetlbx=3"), "glibc.malloc.hugetlbx=3:glibc.malloc.hugetlb=1" + heap);
}

TEST(HugePages, TheUsersOwnHeapSettingsAreKept) {
  EXPECT_EQ(tunables_with_huge_pages("glibc.malloc.top_pad=0"),
            "glibc.malloc.top_pad=0:glibc.malloc.hugetlb=1:glibc.malloc.mmap_threshold=33554432:"
            "glibc.malloc.trim_threshold=1073741824");
  EXPECT_EQ(tunables_with_huge_pages("glibc.malloc.trim_threshold=0:glibc.malloc.mmap_threshold=65536"),
            "glibc.malloc.trim_threshold=0:glibc.malloc.mmap_threshold=65536:glibc.malloc.hugetlb=1:"
            "glibc.malloc.top_pad=33554432");
}

TEST(HugePages, TheUsersOwnSettingIsKept) {
  EXPECT_EQ(tunables_with_huge_pages("glibc.malloc.hugetlb=0"), std::nullopt);
  EXPECT_EQ(tunables_with_huge_pages("glibc.malloc.hugetlb=2"), std::nullopt);
  EXPECT_EQ(tunables_with_huge_pages("glibc.malloc.arena_max=2:glibc.malloc.hugetlb=0"), std::nullopt);
}

TEST(HugePages, TheProcessReportsItsOwnTunable) {
  {
    ScopedEnv e("GLIBC_TUNABLES", "glibc.malloc.arena_max=2:glibc.malloc.hugetlb=1");
    EXPECT_TRUE(malloc_uses_huge_pages());
  }
  {
    ScopedEnv e("GLIBC_TUNABLES", "glibc.malloc.hugetlb=0");
    EXPECT_FALSE(malloc_uses_huge_pages());
  }
  {
    ScopedEnv e("GLIBC_TUNABLES", nullptr);
    EXPECT_FALSE(malloc_uses_huge_pages());
  }
}

TEST(HugePages, KernelModeIsOneOfTheKernelsWords) {
  const std::string m = kernel_huge_page_mode();
  EXPECT_TRUE(m == "always" || m == "madvise" || m == "never" || m == "unknown") << m;
}

// The CLI re-executes itself with the tunable where the kernel's mode is
// "madvise" (and nothing is preloaded, and this is not a sanitizer build);
// TETRATREE_HUGE_PAGES=0 keeps it as started. The outputs are the same bytes.
TEST(HugePages, TheCliStartsAgainWithHugePagesAndWritesTheSameOutput) {
  ScopedEnv tunables("GLIBC_TUNABLES", nullptr);
  ScopedEnv preload("LD_PRELOAD", nullptr);
  const std::string dir = test::scratch_dir("huge_pages_cli");
  const std::string mesh = test::repo_mesh_dir() + "/sphere966.off";
  bool sanitized = false;
#if defined(__SANITIZE_ADDRESS__)
  sanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
  sanitized = true;
#endif
#endif
  std::string ply[2];
  for (int off = 0; off < 2; ++off) {
    ScopedEnv choice("TETRATREE_HUGE_PAGES", off ? "0" : nullptr);
    const std::string out = dir + "/out" + std::to_string(off) + ".ply", stats = dir + "/s" + std::to_string(off) + ".json";
    const test::RunResult r = test::run_cli({"remesh", mesh, "--depth", "3", "-o", out, "--stats", stats});
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(slurp(stats));
    const bool expected = !off && !sanitized && kernel_huge_page_mode() == "madvise";
    EXPECT_EQ(j.at("memory").at("huge_pages").get<bool>(), expected) << j.at("memory").dump();
    EXPECT_EQ(j.at("memory").at("kernel_huge_page_mode").get<std::string>(), kernel_huge_page_mode());
    ply[off] = slurp(out);
  }
  EXPECT_FALSE(ply[0].empty());
  EXPECT_EQ(ply[0], ply[1]);
}

}  // namespace
}  // namespace tetratree
