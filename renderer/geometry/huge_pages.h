#pragma once
// Memory for the BVH's large arrays, on transparent huge pages where Linux gives them. A fresh
// array of 4 KiB pages costs one page fault per page on first touch: 14,000 faults for the
// dragon's 57 MB tree, a sixth of its build time in a virtual machine. Blocks of 2 MiB or more
// are aligned to 2 MiB and marked MADV_HUGEPAGE (in the kernel's default "madvise" mode only
// marked memory gets huge pages; Embree marks its BVH the same way). Elsewhere, or where the
// kernel declines, this is an ordinary aligned allocation.
#include <cstddef>
#include <cstdlib>
#include <new>
#include <utility>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace ptcr {

inline constexpr size_t kHugePageBytes = size_t(2) << 20;

/// `bytes` aligned to `align` (a power of two); blocks of at least kHugePageBytes are aligned to
/// it and advised onto huge pages. Release with huge_page_free.
inline void* huge_page_alloc(size_t bytes, size_t align) {
    const bool huge = bytes >= kHugePageBytes;
    size_t a = huge ? kHugePageBytes : align;
    if (a < alignof(std::max_align_t)) a = alignof(std::max_align_t);
    if (bytes > size_t(-1) - a) throw std::bad_alloc();
    const size_t rounded = (bytes + a - 1) / a * a;  // aligned_alloc wants a multiple of the alignment
    void* p = std::aligned_alloc(a, rounded > 0 ? rounded : a);
    if (!p) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    if (huge) (void)madvise(p, rounded, MADV_HUGEPAGE);  // a hint: refused, the block keeps 4 KiB pages
#endif
    return p;
}

inline void huge_page_free(void* p) { std::free(p); }

/// A std::vector allocator on huge_page_alloc. resize() default-initializes the new elements
/// (trivial types stay uninitialized): for arrays the caller fills completely.
template <class T>
struct HugePageAllocator {
    using value_type = T;
    HugePageAllocator() = default;
    template <class U>
    HugePageAllocator(const HugePageAllocator<U>&) {}
    T* allocate(size_t n) {
        if (n > size_t(-1) / sizeof(T)) throw std::bad_array_new_length();
        return static_cast<T*>(huge_page_alloc(n * sizeof(T), alignof(T)));
    }
    void deallocate(T* p, size_t) { huge_page_free(p); }
    template <class U>
    void construct(U* p) { ::new (static_cast<void*>(p)) U; }
    template <class U, class... A>
    void construct(U* p, A&&... a) { ::new (static_cast<void*>(p)) U(std::forward<A>(a)...); }
    template <class U>
    bool operator==(const HugePageAllocator<U>&) const { return true; }
    template <class U>
    bool operator!=(const HugePageAllocator<U>&) const { return false; }
};

}  // namespace ptcr
