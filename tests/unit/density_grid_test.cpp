// The sparse density grid (core/media/density_grid.h) against known answers: a plain trilinear
// interpolation of the same voxels, OpenVDB's own trilinear sampler on a file written here,
// closed-form integrals, and the memory its bricks must take.
#include "core/media/density_grid.h"

#include <gtest/gtest.h>
#include <openvdb/openvdb.h>
#include <openvdb/tools/Interpolation.h>

#include "core/base/rng.h"
#include "core/media/grid_density.h"
#include "core/media/grid_sources.h"
#include "tests/unit/test_scenes.h"

using namespace pivol;

namespace {
// Voxels x fastest, with a zero outer layer as every DensityGrid has; a few empty regions so
// that some bricks are missing and lookups cross from stored bricks into empty ones.
struct DenseVoxels {
    glm::ivec3 dims;
    std::vector<float> values;

    float at(int i, int j, int k) const {
        if (i < 0 || j < 0 || k < 0 || i >= dims.x || j >= dims.y || k >= dims.z) return 0.0f;
        return values[(size_t(k) * dims.y + j) * dims.x + i];
    }
    // Trilinear interpolation between the voxels at integer coordinates, written out plainly.
    double trilinear(const Vec3& p) const {
        const glm::ivec3 i0(glm::floor(p));
        const Vec3 w = p - Vec3(i0);
        double sum = 0.0;
        for (int c = 0; c < 8; ++c) {
            const int dx = c & 1, dy = (c >> 1) & 1, dz = (c >> 2) & 1;
            sum += (dx ? w.x : 1 - w.x) * (dy ? w.y : 1 - w.y) * (dz ? w.z : 1 - w.z) *
                   at(i0.x + dx, i0.y + dy, i0.z + dz);
        }
        return sum;
    }
};

DenseVoxels random_voxels(glm::ivec3 dims, uint64_t seed) {
    DenseVoxels v{dims, std::vector<float>(size_t(dims.x) * dims.y * dims.z, 0.0f)};
    SampleStream s(seed);
    for (int k = 1; k < dims.z - 1; ++k)
        for (int j = 1; j < dims.y - 1; ++j)
            for (int i = 1; i < dims.x - 1; ++i)
                if (i < 10 || i > 26 || j > 14)  // a hole of empty bricks in the middle
                    v.values[(size_t(k) * dims.y + j) * dims.x + i] = float(s.next());
    return v;
}

// A point near a brick face (multiples of 8 in index space) on one random axis, else anywhere.
Vec3 random_point(SampleStream& s, const glm::ivec3& dims) {
    Vec3 p = Vec3(s.next() * (dims.x + 2) - 1, s.next() * (dims.y + 2) - 1, s.next() * (dims.z + 2) - 1);
    const int axis = int(s.next() * 4);
    if (axis < 3) p[axis] = 8.0 * std::floor(s.next() * dims[axis] / 8.0) + (s.next() - 0.5) * 1e-3;
    return p;
}

Mat4 identity() { return Mat4(1.0); }
}  // namespace

TEST(DensityGrid, SparseLookupEqualsTrilinearInterpolationOfTheVoxels) {
    const DenseVoxels v = random_voxels(glm::ivec3(37, 20, 29), 3);
    const DensityGrid grid(v.dims, v.values, identity());
    SampleStream s(5);
    for (int n = 0; n < 200000; ++n) {
        const Vec3 p = random_point(s, v.dims);
        ASSERT_NEAR(grid.lookup_index(p), v.trilinear(p), 1e-6) << p.x << " " << p.y << " " << p.z;
    }
    for (int k = 0; k < v.dims.z; ++k)  // exactly on every voxel, brick faces and aprons included
        for (int j = 0; j < v.dims.y; ++j)
            for (int i = 0; i < v.dims.x; ++i) {
                ASSERT_EQ(grid.voxel({i, j, k}), v.at(i, j, k));
                ASSERT_EQ(grid.lookup_index(Vec3(i, j, k)), v.at(i, j, k));
            }
}

TEST(DensityGrid, EmptyBricksCostNoMemory) {
    // 201^3 voxels are 200^3 cells: an index of 25^3 bricks, 4 bytes each, the one brick of
    // zeros that every empty brick shares and 4^3 region maxima; a stored brick is 9^3 voxels
    // and its majorant.
    const glm::ivec3 dims(201);
    const size_t brick_bytes = (9 * 9 * 9 + 1) * 4, index_bytes = 25 * 25 * 25 * 4 + brick_bytes + 4 * 4 * 4 * 4;
    std::vector<float> values(size_t(dims.x) * dims.y * dims.z, 0.0f);
    const auto at = [&](int i, int j, int k) -> float& { return values[(size_t(k) * dims.y + j) * dims.x + i]; };
    const DensityGrid empty(dims, values, identity());
    EXPECT_EQ(empty.stored_bricks(), 0u);
    EXPECT_EQ(empty.memory_bytes(), index_bytes);
    at(100, 51, 77) = 1.0f;  // inside one brick, away from its faces
    const DensityGrid one(dims, values, identity());
    EXPECT_EQ(one.stored_bricks(), 1u);
    EXPECT_EQ(one.memory_bytes(), index_bytes + brick_bytes);
    at(100, 51, 77) = 0.0f;
    at(104, 48, 72) = 0.5f;  // on a brick corner: the corner voxel of 8 bricks
    const DensityGrid corner(dims, values, identity());
    EXPECT_EQ(corner.stored_bricks(), 8u);
    EXPECT_EQ(corner.memory_bytes(), index_bytes + 8 * brick_bytes);
    EXPECT_DOUBLE_EQ(corner.lookup_index(Vec3(103.5, 48, 72)), 0.25);
    EXPECT_DOUBLE_EQ(corner.lookup_index(Vec3(104.5, 48, 72)), 0.25);
}

TEST(DensityGrid, MajorantBoundsTheDensityAlongRandomRays) {
    const DenseVoxels v = random_voxels(glm::ivec3(37, 20, 29), 11);
    const auto grid = std::make_shared<DensityGrid>(v.dims, v.values, identity());
    const GridDensity field(grid, "test", 0.0);
    SampleStream s(13);
    for (int r = 0; r < 2000; ++r) {
        const Vec3 o = random_point(s, v.dims) * 1.5 - Vec3(v.dims) * 0.25;
        const Vec3 d = glm::normalize(Vec3(s.next() - 0.5, s.next() - 0.5, s.next() - 0.5));
        double covered = 0.0, last = 0.0;
        field.for_each_majorant({o, d}, 0.0, 100.0, [&](const MajorantSegment& seg, DensityAlongRay density) {
            EXPECT_GE(seg.t0, last - 1e-9);
            last = seg.t1;
            covered += seg.t1 - seg.t0;
            for (int i = 0; i <= 16; ++i) {
                const double t = seg.t0 + (seg.t1 - seg.t0) * i / 16.0;
                EXPECT_LE(v.trilinear(o + t * d), seg.max_density + 1e-6);
                EXPECT_NEAR(density(t), v.trilinear(o + t * d), 1e-6);
            }
            return true;
        });
        double t0, t1;  // the segments cover the whole crossing of the index box
        if (grid->index_bounds().intersect(o, d, t0, t1) && t1 > 0.0 && t0 < 100.0) {
            EXPECT_NEAR(covered, std::min(t1, 100.0) - std::max(t0, 0.0), 1e-6);
        }
    }
}

TEST(DensityGrid, WalksAcrossEmptyRegionsKeepTheBoundAndTheIntegral) {
    // 50^3 bricks (7^3 regions of 8^3 bricks) with a few boxes of density: most of a ray's
    // walk skips whole empty regions, and must still bound the density wherever it is non-zero.
    const glm::ivec3 dims(401);
    const glm::ivec3 boxes[][2] = {{{40, 50, 60}, {47, 52, 75}},     {{200, 200, 200}, {200, 200, 200}},
                                   {{128, 64, 320}, {140, 64, 340}}, {{300, 10, 150}, {330, 40, 151}},
                                   {{63, 255, 191}, {64, 256, 192}}, {{380, 390, 5}, {399, 399, 20}}};
    const auto grid = std::make_shared<DensityGrid>(
        dims, identity(),
        [&](VoxelVisitor visit) {
            float v = 0.3f;
            for (const auto& box : boxes) visit(box[0], box[1], v += 0.1f);
        },
        "the test grid");
    const GridDensity field(grid, "test", 0.0);
    SampleStream s(19);
    int crossing_density = 0;
    for (int r = 0; r < 3000; ++r) {
        // Aimed at a box corner, so that most rays meet density after crossing empty regions.
        const glm::ivec3& target = boxes[r % 6][r % 2];
        const Vec3 o(s.next() * 401, s.next() * 401, s.next() * 401);
        const Vec3 d = glm::normalize(Vec3(target) + Vec3(s.next(), s.next(), s.next()) - 0.5 - o);
        double covered = 0.0, last = 0.0, t_last = 0.0;
        field.for_each_majorant({o, d}, 0.0, 1000.0, [&](const MajorantSegment& seg, DensityAlongRay density) {
            EXPECT_GE(seg.t0, last - 1e-9);
            last = t_last = seg.t1;
            covered += seg.t1 - seg.t0;
            for (int i = 0; i <= 64; ++i) {
                const double rho = density(seg.t0 + (seg.t1 - seg.t0) * i / 64.0);
                EXPECT_LE(rho, seg.max_density + 1e-6);
                crossing_density += rho > 0.0;
            }
            return true;
        });
        double t0, t1;
        ASSERT_TRUE(grid->index_bounds().intersect(o, d, t0, t1));
        EXPECT_NEAR(covered, t1 - std::max(t0, 0.0), 1e-6);
        const int steps = 4000;  // the exact integral against a fine midpoint sum
        double sum = 0.0;
        for (int i = 0; i < steps; ++i) sum += grid->lookup_index(o + (t1 * (i + 0.5) / steps) * d);
        EXPECT_NEAR(field.integral({o, d}, 0.0, t1), sum * t1 / steps, 2e-3 * (1.0 + sum * t1 / steps));
    }
    EXPECT_GT(crossing_density, 3000);  // the rays did meet the boxes
}

TEST(DensityGrid, IntegralIsExactAcrossBricks) {
    // Trilinear interpolation reproduces a linear field exactly, so away from the zero outer
    // layer the integral along a segment is its length times the density at its midpoint.
    const glm::ivec3 dims(40, 30, 35);
    std::vector<float> values(size_t(dims.x) * dims.y * dims.z, 0.0f);
    const auto linear = [](const Vec3& p) { return 1.0 + 0.1 * p.x + 0.2 * p.y + 0.05 * p.z; };
    for (int k = 1; k < dims.z - 1; ++k)
        for (int j = 1; j < dims.y - 1; ++j)
            for (int i = 1; i < dims.x - 1; ++i)
                values[(size_t(k) * dims.y + j) * dims.x + i] = float(linear({i, j, k}));
    const GridDensity field(std::make_shared<DensityGrid>(dims, values, identity()), "test", 0.0);
    SampleStream s(17);
    for (int r = 0; r < 200; ++r) {
        const Vec3 a(1 + s.next() * 37, 1 + s.next() * 27, 1 + s.next() * 32);
        const Vec3 b(1 + s.next() * 37, 1 + s.next() * 27, 1 + s.next() * 32);
        const double length = glm::length(b - a);
        const Ray ray{a, (b - a) / length};
        EXPECT_NEAR(field.integral(ray, 0.0, length), length * linear(0.5 * (a + b)), 1e-4 * length);
    }
    // One voxel of value 2: its tent reaches one voxel beyond it on each side, so the integral
    // through its centre along x is 2 (one voxel of length), wherever the bricks cut it.
    for (const int x : {5, 8, 15, 16, 17}) {
        std::fill(values.begin(), values.end(), 0.0f);
        values[(size_t(9) * dims.y + 8) * dims.x + x] = 2.0f;
        const GridDensity one(std::make_shared<DensityGrid>(dims, values, identity()), "test", 0.0);
        EXPECT_NEAR(one.integral({Vec3(-3, 8, 9), Vec3(1, 0, 0)}, 0.0, 60.0), 2.0, 1e-12) << x;
    }
}

namespace {
// A VDB file with a non-trivial transform, scattered voxels, a voxel on the active bounding
// box's corner and an active tile (a constant 8^3 leaf's worth, as OpenVDB prunes them).
openvdb::FloatGrid::Ptr convention_grid() {
    openvdb::initialize();
    auto grid = openvdb::FloatGrid::create(0.0f);
    grid->setName("density");
    auto xf = openvdb::math::Transform::createLinearTransform(0.5);
    xf->postTranslate(openvdb::Vec3d(0.25, -1.0, 3.0));
    grid->setTransform(xf);
    auto acc = grid->getAccessor();
    SampleStream s(23);
    for (int n = 0; n < 300; ++n)
        acc.setValue(openvdb::Coord(-5 + int(s.next() * 20), 3 + int(s.next() * 12), -9 + int(s.next() * 14)),
                     float(s.next()));
    acc.setValue(openvdb::Coord(-6, 2, -10), 0.75f);
    grid->tree().addTile(1, openvdb::Coord(8, 8, 0), 0.6f, /*active=*/true);  // voxels [8,16)^2 x [0,8)
    return grid;
}
}  // namespace

TEST(DensityGrid, VdbLookupEqualsOpenVdbTrilinearSamplingAtTheSameWorldPoint) {
    // OpenVDB's index space has voxel centres at integer coordinates; its BoxSampler is the
    // trilinear interpolation between them (pbrt-v4's NanoVDB medium does the same with
    // SampleFromVoxels). pivol must give the same density at every world point, in the active
    // box and within a voxel outside it, where the trilinear density falls to the background.
    const auto vdb = convention_grid();
    ASSERT_EQ(vdb->tree().activeTileCount(), 1u);
    const std::string path = test::temp_path("convention.vdb");
    openvdb::io::File(path).write({vdb});
    const auto grid = load_vdb_density(path, "density", identity(), BadVoxelPolicy::reject, "s.json", "/media/0");
    const openvdb::CoordBBox box = vdb->evalActiveVoxelBoundingBox();
    const openvdb::Vec3d lo = box.min().asVec3d() - 1.5, extent = box.max().asVec3d() - box.min().asVec3d() + 3.0;
    SampleStream s(29);
    for (int n = 0; n < 100000; ++n) {
        const openvdb::Vec3d index = lo + openvdb::Vec3d(s.next(), s.next(), s.next()) * extent;
        const openvdb::Vec3d world = vdb->transform().indexToWorld(index);
        const double expected = openvdb::tools::BoxSampler::sample(vdb->tree(), index);
        ASSERT_NEAR(grid->lookup_world(Vec3(world.x(), world.y(), world.z())), expected, 1e-6)
            << index << " -> " << world;
    }
    // A voxel centre maps to its stored value: (-6, 2, -10) sits at 0.25 + 0.5 * (-6), ...
    EXPECT_NEAR(grid->lookup_world(Vec3(0.25 - 3.0, -1.0 + 1.0, 3.0 - 5.0)), 0.75, 1e-6);
    EXPECT_NEAR(grid->lookup_world(Vec3(0.25 + 5.0, -1.0 + 5.0, 3.0 + 2.0)), 0.6, 1e-6);  // in the tile
}

TEST(DensityGrid, VdbIntegralAcrossTheActiveBoxFacesMatchesOpenVdbSampling) {
    // Rays that enter and leave through the active box's faces: the density ramps down to zero
    // over the voxel outside the box, and that ramp belongs in the integral.
    const auto vdb = convention_grid();
    const std::string path = test::temp_path("convention_integral.vdb");
    openvdb::io::File(path).write({vdb});
    const GridDensity field(load_vdb_density(path, "density", identity(), BadVoxelPolicy::reject, "s.json", "/media/0"),
                            "test", 0.0);
    SampleStream s(31);
    for (int r = 0; r < 20; ++r) {
        const openvdb::Vec3d a_index(-12, 2 + s.next() * 14, -11 + s.next() * 18),
            b_index(20, 2 + s.next() * 14, -11 + s.next() * 18);
        const openvdb::Vec3d a = vdb->transform().indexToWorld(a_index), b = vdb->transform().indexToWorld(b_index);
        const double length = (b - a).length();
        const openvdb::Vec3d dir = (b - a) / length;
        const int steps = 200000;
        double expected = 0.0;  // a fine midpoint sum of OpenVDB's trilinear density
        for (int i = 0; i < steps; ++i) {
            const openvdb::Vec3d p = a + dir * (length * (i + 0.5) / steps);
            expected += openvdb::tools::BoxSampler::sample(vdb->tree(), vdb->transform().worldToIndex(p));
        }
        expected *= length / steps;
        const Ray ray{Vec3(a.x(), a.y(), a.z()), Vec3(dir.x(), dir.y(), dir.z())};
        EXPECT_NEAR(field.integral(ray, 0.0, length), expected, 1e-5 * (1.0 + expected));
    }
}
