// core/pages: large arrays on transparent huge pages; see pages.h.
#include "core/pages.h"

#include <sys/mman.h>

#include <cstdlib>
#include <new>

namespace zs {
namespace {
constexpr size_t kHugePage = size_t{2} << 20;
}

void* allocate_pages(size_t bytes) {
  if (bytes < kHugePage) return ::operator new(bytes);
  const size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
  void* pages = std::aligned_alloc(kHugePage, rounded);
  if (pages == nullptr) throw std::bad_alloc();
  // Advice only: where the kernel has no huge pages the memory is still good.
  (void)madvise(pages, rounded, MADV_HUGEPAGE);
  return pages;
}

void release_pages(void* pages, size_t bytes) noexcept {
  if (bytes < kHugePage)
    ::operator delete(pages);
  else
    std::free(pages);
}

}  // namespace zs
