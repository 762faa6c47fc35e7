// Transparent huge pages for large buffers that are written once each (a hint only: results are
// the same without it). First-touch page faults cost about 32 us per 4 KiB page on the shared
// development VM, a third of an exact view's time before these hints.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>
#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace avis {

// Asks the kernel to back the whole 2 MiB pages inside [p, p + bytes) with transparent huge pages
// when they are first written (Linux, THP in madvise mode).
inline void advise_huge(const void* p, size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    const uintptr_t huge = uintptr_t(2) << 20;
    const uintptr_t a = (uintptr_t(p) + huge - 1) & ~(huge - 1), b = (uintptr_t(p) + bytes) & ~(huge - 1);
    if (b > a) madvise(reinterpret_cast<void*>(a), b - a, MADV_HUGEPAGE);
#else
    (void)p, (void)bytes;
#endif
}

// v.reserve(n) with the hint on the new buffer.
template <class T>
void reserve_huge(std::vector<T>& v, size_t n) {
    v.reserve(n);
    advise_huge(v.data(), v.capacity() * sizeof(T));
}

// Makes room for `extra` more elements, doubling the capacity (with the hint) when it is short.
template <class T>
void grow_huge(std::vector<T>& v, size_t extra) {
    if (v.size() + extra > v.capacity()) reserve_huge(v, std::max(2 * v.capacity(), v.size() + extra));
}

}  // namespace avis
