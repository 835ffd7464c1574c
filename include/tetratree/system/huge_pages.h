// Transparent huge pages for the process's heap.
//
// Why: on a virtual machine the first touch of a 4 KiB page is a nested page
// fault. On the AMD EPYC test host it costs about 8 µs (measured by touching
// 64 MiB of fresh anonymous memory), which made the page faults about half
// of a 75,000-triangle remesh at depth 4. glibc (2.35 and later) backs
// malloc's heap with 2 MiB pages when its tunable glibc.malloc.hugetlb=1 is
// set: one fault per 2 MiB, and about 0.4 µs per 4 KiB of memory touched.
// glibc reads tunables only when a process starts, so the only way to
// switch it on from inside a program is to start the program again with it.
//
// glibc madvises only heap growth of 2 MiB or more, and serves blocks above
// its mmap threshold (128 KiB at first) with their own mappings, so a small
// run's memory (a few MiB, grown 128 KiB at a time) stayed on 4 KiB pages.
// Three more tunables go with it: the heap grows 32 MiB at a time
// (top_pad), blocks up to 32 MiB come from the heap (mmap_threshold), and
// the heap is given back only when 1 GiB at its top is free
// (trim_threshold), so memory freed by one phase is reused by the next
// instead of faulted in again. elephant.off at depth 1 (5,558 triangles):
// 5.5 ms in remesh with the huge-page tunable alone, 2.3-2.6 ms with the
// four. The heap's first partial 2 MiB (where its random start falls) would
// stay on 4 KiB pages: it is skipped (align_heap_to_huge_pages), so that the
// run's memory is on huge pages from its first block. Page faults of that
// run: 704 with the huge-page tunable alone, about 200 with all of it, as
// many as `tetratree --version` takes.
//
// The CLI and the benchmark programs call reexec_with_huge_pages first in
// main(). A program that links the library can do the same, or set
// GLIBC_TUNABLES=glibc.malloc.hugetlb=1 in its environment. Results do not
// depend on it: only where the memory comes from changes.
#pragma once
#include <cstddef>
#include <optional>
#include <string>

namespace tetratree {

// The kernel's transparent-huge-page mode, the bracketed word of
// /sys/kernel/mm/transparent_hugepage/enabled ("always", "madvise",
// "never"), or "unknown" when that file cannot be read.
std::string kernel_huge_page_mode();

// The GLIBC_TUNABLES value that adds glibc.malloc.hugetlb=1 to `current`
// (null or empty: no tunables yet), and the heap tunables above that
// `current` does not set; or nullopt when `current` already sets
// glibc.malloc.hugetlb (to any value: the user's choice is kept).
std::optional<std::string> tunables_with_huge_pages(const char* current);

// Whether the running process's malloc was started with
// glibc.malloc.hugetlb set to a non-zero value (from GLIBC_TUNABLES).
bool malloc_uses_huge_pages();

// In a process whose malloc runs with the tunables above: takes one block
// from the heap's top up to the next 2 MiB boundary, when the heap reaches a
// whole huge page past it, and keeps it (never touched: address space, not
// memory). Returns its size, or 0 when nothing was taken (also on a second
// call). reexec_with_huge_pages calls it in the re-executed process.
std::size_t align_heap_to_huge_pages();

// Re-executes the running program (/proc/self/exe, the same argv, the
// environment plus the tunable) when that helps and is safe; returns
// otherwise, and also when the exec fails (the environment restored).
// It re-executes only when all of these hold:
//  - Linux with glibc, not a setuid/setgid run, not a sanitizer build;
//  - the kernel's mode is "madvise" ("always" gives the heap huge pages
//    already, "never" cannot);
//  - LD_PRELOAD is unset or empty (valgrind, heaptrack or a preloaded
//    allocator would be dropped by the exec);
//  - TETRATREE_HUGE_PAGES is not "0" (the user's switch);
//  - GLIBC_TUNABLES does not already set glibc.malloc.hugetlb (which is
//    also what stops a second re-execution).
// When malloc already runs with glibc.malloc.hugetlb set (the re-executed
// process, or the user's own setting), it aligns the heap instead.
// Cost: one more exec and dynamic link, about 2 ms.
void reexec_with_huge_pages(char** argv);

}  // namespace tetratree
