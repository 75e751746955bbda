// A vector whose buffer has cache lines of its own: for the scratch buffers that each thread
// writes in the hot loops (a traced ray's crossings and segments, a vertex's light directions).
// As ordinary small heap blocks, two threads' buffers came out of the allocator side by side, on
// one cache line, which every write then bounced between the cores, and two threads of one
// process rendered slower than two processes (BENCHMARKS.md, "Two threads as good as two
// processes"). Aligned to the line and rounded up to whole lines, no buffer shares one.
#pragma once
#include <cstddef>
#include <cstdint>
#include <new>
#include <vector>

namespace pivol {

inline constexpr std::size_t k_cache_line_bytes = 64;

template <typename T>
struct CacheLineAllocator {
    using value_type = T;
    CacheLineAllocator() = default;
    template <typename U>
    CacheLineAllocator(const CacheLineAllocator<U>&) {}

    T* allocate(std::size_t n) {
        if (n > (std::size_t(PTRDIFF_MAX) - k_cache_line_bytes) / sizeof(T)) throw std::bad_array_new_length();
        const std::size_t bytes = (n * sizeof(T) + k_cache_line_bytes - 1) / k_cache_line_bytes * k_cache_line_bytes;
        return static_cast<T*>(::operator new(bytes, std::align_val_t(k_cache_line_bytes)));
    }
    void deallocate(T* p, std::size_t) { ::operator delete(p, std::align_val_t(k_cache_line_bytes)); }
    template <typename U>
    bool operator==(const CacheLineAllocator<U>&) const {
        return true;
    }
};

template <typename T>
using CacheLineVector = std::vector<T, CacheLineAllocator<T>>;

}  // namespace pivol
