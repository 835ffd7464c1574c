#include "tetratree/system/huge_pages.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <fstream>

#if defined(__linux__)
#include <sys/auxv.h>
#include <unistd.h>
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
  const std::string add = std::string(kTunable) + "=1";
  if (!current || !*current) return add;
  return std::string(current) + ":" + add;
}

bool malloc_uses_huge_pages() {
  const auto v = tunable_value(std::getenv("GLIBC_TUNABLES"), kTunable);
  return v && !v->empty() && *v != "0";
}

void reexec_with_huge_pages(char** argv) {
#if defined(__linux__) && defined(__GLIBC__) && !defined(TETRATREE_SANITIZED)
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
