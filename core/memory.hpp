// Transparent huge pages for large buffers that are written once: a hint, never a change of
// results. First-touch page faults cost tens of microseconds per 4 KiB page on virtual machines,
// where they dominated loading and the sampled renderers' buffers; one 2 MiB page replaces 512.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#if __has_include(<malloc.h>)
#include <malloc.h>
#endif
#include <sys/mman.h>

namespace avis {

// Asks the kernel to back the whole 2 MiB pages inside [p, p + bytes) with huge pages when they
// are first written (Linux, THP in madvise mode); nothing elsewhere.
inline void advise_huge(const void* p, size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    const uintptr_t huge = uintptr_t(2) << 20;
    const uintptr_t a = (uintptr_t(p) + huge - 1) & ~(huge - 1), b = (uintptr_t(p) + bytes) & ~(huge - 1);
    if (b > a) madvise(reinterpret_cast<void*>(a), b - a, MADV_HUGEPAGE);
#else
    (void)p, (void)bytes;
#endif
}

// v.reserve(n), then the hint on the reserved capacity (worth it for a fresh, large reservation).
template <class T>
void reserve_huge(std::vector<T>& v, size_t n) {
    v.reserve(n);
    if (v.capacity() * sizeof(T) >= (size_t(4) << 20)) advise_huge(v.data(), v.capacity() * sizeof(T));
}

// Makes room for `extra` more elements, doubling the capacity (with the hint) when it is short.
template <class T>
void grow_huge(std::vector<T>& v, size_t extra) {
    if (v.size() + extra > v.capacity()) reserve_huge(v, std::max(2 * v.capacity(), v.size() + extra));
}

// Keeps the memory a frame frees for the next one (a process that renders many frames: avis, the
// benchmarks; never called by the library): large blocks of the main heap come from the heap
// instead of fresh mappings, and the heap is not trimmed, so the next frame's buffers reuse pages
// already faulted in (a first touch costs about 12 us per 4 KiB page on the virtual machines
// measured) instead of faulting again. Freed memory stays with the process until it exits, and
// holes left by grown vectors can raise the peak. glibc before 2.35 refuses an mmap threshold
// above 32 MiB: then 32 MiB. Call once, first thing in main.
inline void reuse_freed_memory() {
#if defined(__GLIBC__)
    if (mallopt(M_MMAP_THRESHOLD, 1 << 30) == 0) mallopt(M_MMAP_THRESHOLD, 32 << 20);
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
#endif
}

}  // namespace avis
