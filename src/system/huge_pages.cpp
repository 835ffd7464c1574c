#include "tetratree/system/huge_pages.h"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>

#if defined(__linux__)
#include <sys/auxv.h>
#include <unistd.h>
#endif
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define TETRATREE_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
#define TETRATREE_SANITIZED 1
#endif
#endif

namespace tetratree {

namespace {
constexpr const char* kTunable = "glibc.malloc.hugetlb";

// The heap's growth and release, set with the huge pages unless the user set
// them (see the header): the heap grows 32 MiB at a time, blocks up to
// 32 MiB (glibc's largest mmap threshold on 64 bits) come from it, and it
// gives memory back only when 1 GiB at its top is free.
constexpr const char* kHeapTunables[][2] = {{"glibc.malloc.top_pad", "33554432"},
                                            {"glibc.malloc.mmap_threshold", "33554432"},
                                            {"glibc.malloc.trim_threshold", "1073741824"}};

// The value of tunable `name` in a GLIBC_TUNABLES string (name=value pairs
// separated by ':'), or nullopt.
std::optional<std::string> tunable_value(const char* tunables, const char* name) {
  if (!tunables) return std::nullopt;
  const std::string s = tunables, key = std::string(name) + "=";
  for (std::size_t at = 0; at <= s.size();) {
    const std::size_t end = std::min(s.find(':', at), s.size());
    if (s.compare(at, key.size(), key) == 0 && at + key.size() <= end) return s.substr(at + key.size(), end - at - key.size());
    at = end + 1;
  }
  return std::nullopt;
}
}  // namespace

std::string kernel_huge_page_mode() {
  std::ifstream f("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string line;
  if (!std::getline(f, line)) return "unknown";
  const std::size_t open = line.find('['), close = line.find(']');
  if (open == std::string::npos || close == std::string::npos || close < open) return "unknown";
  return line.substr(open + 1, close - open - 1);
}

std::optional<std::string> tunables_with_huge_pages(const char* current) {
  if (tunable_value(current, kTunable)) return std::nullopt;
  std::string s = current && *current ? std::string(current) + ":" : std::string();
  s += std::string(kTunable) + "=1";
  for (const auto& t : kHeapTunables)
    if (!tunable_value(current, t[0])) s += std::string(":") + t[0] + "=" + t[1];
  return s;
}

bool malloc_uses_huge_pages() {
  const auto v = tunable_value(std::getenv("GLIBC_TUNABLES"), kTunable);
  return v && !v->empty() && *v != "0";
}

std::size_t align_heap_to_huge_pages() {
#if defined(__linux__) && defined(__GLIBC__) && !defined(TETRATREE_SANITIZED)
  static void* gap = nullptr;
  if (gap) return 0;
  constexpr std::uintptr_t kHuge = std::uintptr_t(2) << 20;
  // The main arena's top chunk ends at the program break; keepcost is its size.
  const std::uintptr_t end = reinterpret_cast<std::uintptr_t>(sbrk(0));
  const std::uintptr_t top = end - mallinfo2().keepcost;
  const std::uintptr_t up = (top + kHuge - 1) & ~(kHuge - 1);
  // Only when the heap reaches past the boundary by a whole huge page (the
  // heap grew by top_pad): otherwise the block would grow it on 4 KiB pages.
  if (up - top < 64 || up + kHuge > end) return 0;
  // A chunk of user size n takes n + 8 rounded up to 16 bytes: this one ends
  // at the boundary. It is never touched beyond its header, so it costs
  // address space, not memory, and it is kept for the process's life. (A
  // free chunk elsewhere may serve it instead: then nothing is aligned.)
  gap = std::malloc(up - top - 8);
  return gap ? up - top : 0;
#else
  return 0;
#endif
}

void reexec_with_huge_pages(char** argv) {
#if defined(__linux__) && defined(__GLIBC__) && !defined(TETRATREE_SANITIZED)
  if (malloc_uses_huge_pages()) {
    align_heap_to_huge_pages();
    return;
  }
  if (!argv || !argv[0] || getauxval(AT_SECURE)) return;
  const char* off = std::getenv("TETRATREE_HUGE_PAGES");
  if (off && std::strcmp(off, "0") == 0) return;
  const char* preload = std::getenv("LD_PRELOAD");
  if (preload && *preload) return;
  const char* old = std::getenv("GLIBC_TUNABLES");
  const std::optional<std::string> value = tunables_with_huge_pages(old);
  if (!value || kernel_huge_page_mode() != "madvise") return;
  const std::optional<std::string> saved = old ? std::optional<std::string>(old) : std::nullopt;
  if (setenv("GLIBC_TUNABLES", value->c_str(), 1) != 0) return;
  execv("/proc/self/exe", argv);
  // The exec failed (no /proc, the binary replaced...): carry on as started.
  if (saved) setenv("GLIBC_TUNABLES", saved->c_str(), 1);
  else unsetenv("GLIBC_TUNABLES");
#else
  (void)argv;
#endif
}

}  // namespace tetratree
