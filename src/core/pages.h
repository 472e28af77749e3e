// core/pages: storage for large arrays on transparent huge pages. The first touch of a fresh
// page is a fault; on this project's VMs a 4 KiB fault costs microseconds, so a 32 MB array
// written once paid ~8,000 of them (bench/HISTORY.md, "Issue 16, session 8"). From 2 MiB up an
// array is 2 MiB aligned and offered to the kernel as huge pages (madvise), 512 times fewer
// faults; smaller ones come from operator new.
#pragma once

#include <cstddef>
#include <memory>
#include <utility>
#include <vector>

namespace zs {

void* allocate_pages(size_t bytes);
void release_pages(void* pages, size_t bytes) noexcept;

/// An allocator from allocate_pages that default-initialises: resize(n) leaves trivial
/// elements unset (for arrays whose every element is written before it is read).
template <class T>
struct PageAllocator : std::allocator<T> {
  template <class U>
  struct rebind {
    using other = PageAllocator<U>;
  };
  PageAllocator() = default;
  template <class U>
  PageAllocator(const PageAllocator<U>&) noexcept {}
  T* allocate(size_t n) { return static_cast<T*>(allocate_pages(n * sizeof(T))); }
  void deallocate(T* p, size_t n) noexcept { release_pages(p, n * sizeof(T)); }
  template <class U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... A>
  void construct(U* p, A&&... a) {
    ::new (static_cast<void*>(p)) U(std::forward<A>(a)...);
  }
};

/// A vector on PageAllocator: resize(n) leaves trivial elements unset.
template <class T>
using PageVector = std::vector<T, PageAllocator<T>>;

}  // namespace zs
