// No integrator (nor the feature buffers' first hit) allocates per camera sample: allocation on the per-sample path is
// a shared hot spot (the allocator's locks and caches) that keeps threads from scaling. Counted here by replacing the
// global operator new for this test binary: a render of 4 spp must allocate no more than one of 1 spp of the same
// scene: a task's scratch (core/base/scratch.h) is filled by its first samples and reused by the rest.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <new>

#include "tests/unit/render_harness.h"

namespace {
std::atomic<uint64_t> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
    ++g_allocations;
    if (void* p = std::malloc(size ? size : 1)) return p;
    throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
// The nothrow forms forward to the counted one, as the standard's defaults do. They must be
// replaced too: under AddressSanitizer the sanitizer's runtime supplies nothrow forms that do not
// forward, so std::stable_sort's buffer and std::ios_base's word array (where OpenVDB keeps its
// stream metadata) would come from the sanitizer's operator new and go back through std::free
// above, an alloc-dealloc-mismatch in every test of this binary that reaches them.
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
    try {
        return operator new(size);
    } catch (const std::bad_alloc&) {
        return nullptr;
    }
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept { return operator new(size, std::nothrow); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
// The aligned forms (the cache-line scratch buffers, core/base/cache_line_vector.h), counted too.
void* operator new(std::size_t size, std::align_val_t alignment) {
    ++g_allocations;
    const std::size_t a = std::size_t(alignment), bytes = (std::max<std::size_t>(size, 1) + a - 1) / a * a;
    if (void* p = std::aligned_alloc(a, bytes)) return p;
    throw std::bad_alloc();
}
void* operator new(std::size_t size, std::align_val_t alignment, const std::nothrow_t&) noexcept {
    try {
        return operator new(size, alignment);
    } catch (const std::bad_alloc&) {
        return nullptr;
    }
}
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }

using namespace pivol;
using namespace pivol::test;

namespace {
uint64_t allocations_of_render(const PreparedScene& session, int spp) {
    Film film(session->scene().film.width, session->scene().film.height, session->scene().film.aovs);
    RenderOptions o;
    o.spp = spp;
    o.progress = false;
    const uint64_t before = g_allocations.load();
    session->render(o, film);
    return g_allocations.load() - before;
}
}  // namespace

TEST(Allocation, NoIntegratorAllocatesPerSample) {
    const std::string scenes = std::string(PIVOL_SOURCE_DIR) + "/scenes/";
    const struct {
        const char* scene;
        const char* integrator;
        std::vector<std::string> overrides;
    } cases[] = {{"cloud_envmap.json", "pi-wkb", {}},
                 {"cloud_sky.json", "mc-raymarch", {}},
                 {"cloud_sky.json", "volpath", {}},
                 {"skin_torus.json", "volpath", {}},
                 {"skin_torus.json", "volpath", {"film/aovs=true"}},                // the feature buffers' first hits
                 {"skin_torus.json", "hybrid", {"integrator/grid_resolution=32"}},  // a quick solve
                 {"skin_torus.json", "mc-diffusion", {"integrator/grid_resolution=32"}},
                 {"milk_glass.json", "volpath", {}},
                 {"milk_glass.json", "mc-diffusion", {"integrator/grid_resolution=32"}},
                 {"milk_sphere.json", "direct", {}},
                 {"milk_sphere.json", "diffusion", {"integrator/grid_resolution=32"}}};
    for (const auto& c : cases) {
        std::vector<std::string> overrides = c.overrides;
        overrides.insert(overrides.end(), {"film/width=16", "film/height=12"});
        const PreparedScene session =
            std::make_unique<RenderSession>(load_scene(scenes + c.scene, overrides, c.integrator));
        session->prepare();
        allocations_of_render(session, 1);  // the first render's one-off allocations (oneTBB's threads)
        const uint64_t one = allocations_of_render(session, 1), four = allocations_of_render(session, 4);
        // The render loop's own allocations (tiles, threads) do not depend on the sample count.
        EXPECT_LE(four, one + 8) << c.scene << " " << c.integrator << ": " << one << " for 1 spp, " << four
                                 << " for 4 spp";
    }
}
