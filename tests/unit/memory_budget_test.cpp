// The memory budget: sizes on the command line, refusal under a cap, and that every estimate
// made before an allocation equals the memory the build log then reports for it.
#include "core/base/memory_budget.h"

#include <gtest/gtest.h>

#include "core/base/error.h"
#include "core/media/density_grid.h"
#include "core/media/grid_sources.h"
#include "integrators/light_cache/light_cache.h"

using namespace pivol;

TEST(MemoryBudget, ParsesSizesWithBinaryUnits) {
    EXPECT_EQ(parse_byte_size("100000"), 100000u);
    EXPECT_EQ(parse_byte_size("512M"), 512ull << 20);
    EXPECT_EQ(parse_byte_size("8G"), 8ull << 30);
    EXPECT_EQ(parse_byte_size("8GiB"), 8ull << 30);
    EXPECT_EQ(parse_byte_size("8gb"), 8ull << 30);
    EXPECT_EQ(parse_byte_size("1.5T"), 3ull << 39);
    EXPECT_EQ(parse_byte_size("64k"), 64ull << 10);
    for (const char* bad : {"", "abc", "-1", "0", "8X", "8GG", "1e30T", "nan"})
        EXPECT_FALSE(parse_byte_size(bad)) << bad;
}

TEST(MemoryBudget, RefusesWhatExceedsTheCapWithTheFigures) {
    set_memory_limit(1ull << 30);
    EXPECT_NO_THROW(check_memory("a small buffer", 1 << 20));
    try {
        check_memory("the test's buffer", 2ull << 30);
        ADD_FAILURE() << "2 GiB passed a 1 GiB cap";
    } catch (const InputError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("the test's buffer needs 2.0 GiB, but only "), std::string::npos) << m;
        EXPECT_NE(m.find("remain under --max-memory 1.0 GiB"), std::string::npos) << m;
    }
    set_memory_limit(0);
    EXPECT_GT(memory_available(), 1ull << 20);
    EXPECT_LT(memory_available(), 1ull << 50);
}

TEST(MemoryBudget, GridsTooLargeForTheCapAreRefusedBeforeAllocation) {
    // 1001^3 voxels of 1.0: an index of 125^3 bricks (7.8 MB) and every brick stored (5.7 GB).
    set_memory_limit(1ull << 30);
    const glm::ivec3 dims(1001);
    try {
        DensityGrid(
            dims, Mat4(1.0), [&](VoxelVisitor visit) { visit(glm::ivec3(1), dims - 2, 1.0f); }, "the test grid");
        ADD_FAILURE() << "a grid of 5.7 GB was built under a cap of 1 GiB";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find(
                      "the test grid: its 1953125 bricks of 8^3 voxels holding non-zero voxels needs 5.3 GiB"),
                  std::string::npos)
            << e.what();
    }
    set_memory_limit(0);
}

TEST(MemoryBudget, LightCacheEstimatesEqualTheReportedMemory) {
    for (const Bounds3 bounds : {Bounds3{Vec3(-1.0), Vec3(1.0)}, Bounds3{Vec3(0.0), Vec3(3.0, 0.2, 1.0)}})
        for (int resolution : {2, 17, 64}) {
            const LightCache cache(bounds, resolution, [](const Vec3&, Scratch&) { return RGB(0.5); });
            EXPECT_EQ(LightCache::estimate_bytes(bounds, resolution), cache.memory_bytes());
        }
}
