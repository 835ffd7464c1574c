// A vector whose resize leaves trivial elements uninitialised (default-
// initialised, not zero-filled), for the driver's large arrays: a zero fill
// is one thread writing, and page-faulting, the whole array before the
// parallel loop that fills it; without it each thread first touches its own
// range. Every element must be written before it is read.
#pragma once
#include <memory>
#include <new>
#include <utility>
#include <vector>

namespace tetratree::detail {

template <class T>
struct DefaultInitAllocator : std::allocator<T> {
  template <class U>
  struct rebind {
    using other = DefaultInitAllocator<U>;
  };
  DefaultInitAllocator() = default;
  template <class U>
  DefaultInitAllocator(const DefaultInitAllocator<U>&) noexcept {}
  template <class U>
  void construct(U* p) {
    ::new (static_cast<void*>(p)) U;  // default-initialised: no zero fill
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

template <class T>
using UninitVector = std::vector<T, DefaultInitAllocator<T>>;

}  // namespace tetratree::detail
