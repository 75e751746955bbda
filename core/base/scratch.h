// Per-task scratch: the lists and traced paths a sample needs while it runs, kept with their
// capacity from one sample to the next, so that a warm render allocates nothing per sample. The
// render loop makes one per task and passes it beside the SampleStream (pbrt-v4 passes its
// ScratchBuffer so; Tungsten gives each thread a tracer of its own), so what a thread owns is in
// the arguments, not hidden in function-static thread_local buffers.
//
// A function that needs a buffer leases one; the lease gives it back when it ends, so a recursion
// (a chain of refracted rays, a ray gathered from a gathered ray) holds a buffer of its own at
// every depth. Leases are scoped objects, ending in the reverse order of their start: a lease is
// then two counter steps. A leased object is in whatever state its last user left it: its user
// clears what it fills.
#pragma once
#include <atomic>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <vector>

#include "core/base/cache_line_vector.h"

namespace pivol {

class Scratch {
    // Each object on cache lines of its own, as each pool's counter: two threads' scratch objects
    // side by side on the heap would bounce every write between their cores
    // (cache_line_vector.h).
    template <typename T>
    struct alignas(k_cache_line_bytes) Slot {
        T value;
    };
    // One type's objects: those below `in_use` are leased, the rest wait, warm.
    template <typename T>
    struct alignas(k_cache_line_bytes) Pool {
        std::vector<std::unique_ptr<Slot<T>>> items;
        size_t in_use = 0;
    };

public:
    template <typename T>
    class Lease {
    public:
        explicit Lease(Pool<T>& pool) : m_pool(pool) {
            if (pool.in_use == pool.items.size()) [[unlikely]]
                pool.items.push_back(std::make_unique<Slot<T>>());
            m_item = &pool.items[pool.in_use++]->value;
        }
        Lease(const Lease&) = delete;
        Lease& operator=(const Lease&) = delete;
        // Leases end in the reverse order of their start (they are scoped objects), so the one
        // ending is the last one taken; one that is not would leave its object marked free while
        // another lease still holds it, which is a bug to stop at, not an image to compute.
        ~Lease() {
            if (&m_pool.items[m_pool.in_use - 1]->value != m_item) [[unlikely]] {
                std::fputs("pivol: internal error: a scratch lease ended out of order\n", stderr);
                std::abort();
            }
            --m_pool.in_use;
        }
        T& operator*() const { return *m_item; }
        T* operator->() const { return m_item; }

    private:
        Pool<T>& m_pool;
        T* m_item;
    };

    Scratch() = default;
    Scratch(const Scratch&) = delete;
    Scratch& operator=(const Scratch&) = delete;

    // A T of this scratch's (a new one the first time, or while every earlier one is leased).
    template <typename T>
    Lease<T> take() {
        return Lease<T>(pool<T>());
    }

private:
    struct AnyPool {
        virtual ~AnyPool() = default;
    };
    template <typename T>
    struct TypedPool : AnyPool {
        Pool<T> pool;
    };
    // Each type's pool sits at an index assigned before main (a variable template's initialiser),
    // the same in every Scratch: finding it is a load, with no guard to check.
    static size_t next_slot() {
        static std::atomic<size_t> count{0};
        return count++;
    }
    template <typename T>
    static inline const size_t k_slot = next_slot();
    template <typename T>
    Pool<T>& pool() {
        const size_t i = k_slot<T>;
        if (i >= m_pools.size()) [[unlikely]]
            m_pools.resize(i + 1);
        if (!m_pools[i]) [[unlikely]]
            m_pools[i] = std::make_unique<TypedPool<T>>();
        return static_cast<TypedPool<T>&>(*m_pools[i]).pool;
    }
    std::vector<std::unique_ptr<AnyPool>> m_pools;
};

}  // namespace pivol
