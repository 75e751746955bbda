// Transmittance: analytic (homogeneous) vs quadrature vs ratio tracking on grids; majorant
// bounds; VDB loading and bad-voxel handling.
#include "core/media/transmittance.h"

#include <gtest/gtest.h>
#include <openvdb/openvdb.h>

#include "core/base/error.h"
#include "core/media/constant_density.h"
#include "core/media/grid_density.h"
#include "core/media/grid_sources.h"
#include "tests/unit/test_scenes.h"

using namespace pivol;

namespace {
// n^3 grid (plus zero padding) over world [0, n]^3 whose density is f(index).
Medium grid_medium(int n, const std::function<double(int, int, int)>& f, RGB sigma_t_unit) {
    const int m = n + 2;
    std::vector<float> v(size_t(m) * m * m, 0.0f);
    for (int k = 1; k <= n; ++k)
        for (int j = 1; j <= n; ++j)
            for (int i = 1; i <= n; ++i) v[(size_t(k) * m + j) * m + i] = float(f(i, j, k));
    // index i sits at world i - 1 + 0.5, so voxel centres fill [0, n]^3
    const Mat4 xf = glm::translate(Mat4(1.0), Vec3(-0.5));
    auto grid = std::make_shared<DensityGrid>(glm::ivec3(m), std::move(v), xf);
    return Medium("grid", PhaseFunction(), {sigma_t_unit * 0.25, sigma_t_unit * 0.75},
                  std::make_shared<GridDensity>(std::move(grid), "test", 0.0));
}
}  // namespace

TEST(Transmittance, HomogeneousIsAnalytic) {
    const Medium m = test::homogeneous_medium("h", RGB(0.5, 1, 2), RGB(1.5, 1, 0));
    const Ray r{Vec3(0), glm::normalize(Vec3(1, 2, 3))};
    const RGB tau = optical_depth(m, r, 0.5, 3.0);
    EXPECT_DOUBLE_EQ(tau.r, 2.0 * 2.5);
    EXPECT_DOUBLE_EQ(tau.g, 2.0 * 2.5);
    EXPECT_DOUBLE_EQ(tau.b, 2.0 * 2.5);
    SampleStream s(1);
    EXPECT_NEAR(ratio_tracking_transmittance(m, r, 0.5, 3.0, s).r, std::exp(-5.0), 1e-15);
}

TEST(Transmittance, ConstantGridEqualsHomogeneous) {
    const Medium g = grid_medium(
        16, [](int, int, int) { return 1.0; }, RGB(0.3, 0.6, 1.2));
    const Ray r{Vec3(2, 3, -5), glm::normalize(Vec3(0.2, 0.1, 1))};
    // Inside the voxel centres (t from ~7 to ~17) the trilinear density is exactly 1.
    const double t0 = 7.5, t1 = 10.0;
    const RGB tau = optical_depth(g, r, t0, t1);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(tau[c], RGB(0.3, 0.6, 1.2)[c] * (t1 - t0), 1e-9);
    SampleStream s(7);
    RGB sum, sum_sq;
    const int n = 20000;
    for (int i = 0; i < n; ++i) {
        const RGB t = ratio_tracking_transmittance(g, r, t0, t1, s);
        sum += t;
        sum_sq += t * t;
    }
    for (int c = 0; c < 3; ++c) {
        const double mean = sum[c] / n, se = std::sqrt(std::max(sum_sq[c] / n - mean * mean, 1e-20) / n);
        EXPECT_NEAR(mean, std::exp(-tau[c]), 4 * se + 1e-12) << c;
    }
}

TEST(Transmittance, QuadratureIsExactForLinearDensity) {
    // Density = i (the index): trilinear reproduces it, so tau = integral of a linear function.
    const Medium g = grid_medium(
        12, [](int i, int, int) { return double(i); }, RGB(1.0));
    const Ray r{Vec3(1, 5.2, 5.7), glm::normalize(Vec3(1, 0.1, 0))};
    const double t0 = 0.5, t1 = 9.0;
    // world x -> index x + 0.5 - ... : index = x + 0.5; density(index) = index
    double exact = 0.0;
    const int n = 100000;
    for (int i = 0; i < n; ++i) exact += (r.at(t0 + (i + 0.5) * (t1 - t0) / n).x + 0.5) * (t1 - t0) / n;
    EXPECT_NEAR(optical_depth(g, r, t0, t1).r, exact, 1e-6 * exact);
}

TEST(Transmittance, RatioTrackingMatchesQuadratureOnTheCloud) {
    const auto cloud = load_vdb_density(PIVOL_SOURCE_DIR "/scenes/cloud.vdb", "density", Mat4(1.0),
                                        BadVoxelPolicy::reject, "t.json", "/media/0");
    const Medium m("cloud", PhaseFunction(), {RGB(0.2), RGB(19.8)}, std::make_shared<GridDensity>(cloud, "test", 0.0));
    const Ray rays[] = {{Vec3(-2, 0, 0), Vec3(1, 0, 0)},
                        {Vec3(0.1, -2, 0.2), glm::normalize(Vec3(0.1, 1, 0.05))},
                        {Vec3(-1.5, -1.5, -1.5), glm::normalize(Vec3(1, 1, 1))}};
    SampleStream s(3);
    for (const Ray& r : rays) {
        const double T = std::exp(-optical_depth(m, r, 0.0, 10.0).r);
        double sum = 0.0, sum_sq = 0.0;
        const int n = 4000;
        for (int i = 0; i < n; ++i) {
            const double t = ratio_tracking_transmittance(m, r, 0.0, 10.0, s).r;
            sum += t;
            sum_sq += t * t;
        }
        const double mean = sum / n, se = std::sqrt(std::max(sum_sq / n - mean * mean, 0.0) / n);
        EXPECT_NEAR(mean, T, 4 * se + 1e-6);
        EXPECT_GT(T, 0.0);
        EXPECT_LT(T, 1.0);
    }
}

TEST(Transmittance, MajorantBoundsTheDensity) {
    const auto cloud = load_vdb_density(PIVOL_SOURCE_DIR "/scenes/cloud.vdb", "density", Mat4(1.0),
                                        BadVoxelPolicy::reject, "t.json", "/media/0");
    SampleStream s(9);
    const Vec3 ext = cloud->index_bounds().extent();
    for (int i = 0; i < 100000; ++i) {
        const Vec3 p = Vec3(s.next(), s.next(), s.next()) * ext;
        const glm::ivec3 c =
            glm::clamp(glm::ivec3(p / cloud->majorant_cell_size()), glm::ivec3(0), cloud->majorant_dims() - 1);
        ASSERT_GE(cloud->majorant(c.x, c.y, c.z) + 1e-6, cloud->lookup_index(p));
    }
}

namespace {
// The contract every density field keeps along a ray: majorant segments in order, inside the
// asked interval, each bounding the density on it (equal to it where tight), and the integral
// equal to a fine midpoint sum of the density.
void expect_field_contract(const DensityField& field, const Ray& ray, double t0, double t1) {
    double last_end = t0, integral = 0.0;
    int segments = 0;
    SampleStream s(17);
    field.for_each_majorant(ray, t0, t1, [&](const MajorantSegment& seg, DensityAlongRay density) {
        EXPECT_GE(seg.t0, last_end - 1e-12);
        EXPECT_LT(seg.t0, seg.t1);
        EXPECT_LE(seg.t1, t1 + 1e-12);
        for (int i = 0; i < 64; ++i) {
            const double t = seg.t0 + s.next() * (seg.t1 - seg.t0);
            EXPECT_NEAR(density(t), field.at(ray.at(t)), 1e-9);
            EXPECT_GE(seg.max_density + 1e-6, density(t));
            if (seg.tight) {
                EXPECT_DOUBLE_EQ(density(t), seg.max_density);
            }
        }
        const int n = 2000;
        for (int i = 0; i < n; ++i)
            integral += density(seg.t0 + (i + 0.5) * (seg.t1 - seg.t0) / n) * (seg.t1 - seg.t0) / n;
        last_end = seg.t1;
        ++segments;
        return true;
    });
    EXPECT_GT(segments, 0);
    EXPECT_NEAR(field.integral(ray, t0, t1), integral, 1e-4 * (1.0 + integral));
}
}  // namespace

TEST(DensityField, ConstantAndGridFieldsKeepTheContract) {
    const Ray ray{Vec3(-2, 0.1, -0.2), glm::normalize(Vec3(1, 0.05, 0.1))};
    expect_field_contract(ConstantDensity(), ray, 0.5, 3.0);
    const auto cloud = load_vdb_density(PIVOL_SOURCE_DIR "/scenes/cloud.vdb", "density", Mat4(1.0),
                                        BadVoxelPolicy::reject, "t.json", "/media/0");
    const GridDensity grid(cloud, "test", 0.0);
    expect_field_contract(grid, ray, 0.0, 10.0);
    EXPECT_GT(grid.integral(ray, 0.0, 10.0), 0.1);  // the ray crosses the cloud
    EXPECT_FALSE(grid.uniform());
    EXPECT_TRUE(ConstantDensity().uniform());
    EXPECT_TRUE(grid.own_bounds().has_value());
    EXPECT_FALSE(ConstantDensity().own_bounds().has_value());
}

namespace {
std::string write_vdb(const std::string& name, const std::vector<std::pair<openvdb::Coord, float>>& voxels) {
    openvdb::initialize();
    auto grid = openvdb::FloatGrid::create(0.0f);
    grid->setName("density");
    grid->setTransform(openvdb::math::Transform::createLinearTransform(0.5));
    auto acc = grid->getAccessor();
    for (const auto& [c, v] : voxels) acc.setValue(c, v);
    const std::string path = test::temp_path(name);
    openvdb::io::File(path).write({grid});
    return path;
}
std::string load_error(const std::string& path, const std::string& grid = "density") {
    try {
        load_vdb_density(path, grid, Mat4(1.0), BadVoxelPolicy::reject, "s.json", "/media/0/file");
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}
}  // namespace

TEST(Vdb, VoxelValuesAndTransformSurviveLoading) {
    const std::string path = write_vdb("two.vdb", {{openvdb::Coord(2, 3, 4), 0.8f}, {openvdb::Coord(3, 3, 4), 0.4f}});
    const auto g =
        load_vdb_density(path, "density", glm::translate(Mat4(1.0), Vec3(10, 0, 0)), BadVoxelPolicy::reject, "s", "/");
    // Voxel (2,3,4) has its centre at world 0.5*(2,3,4), then moved by +10 in x.
    EXPECT_NEAR(g->lookup_world(Vec3(11.0, 1.5, 2.0)), 0.8, 1e-6);
    EXPECT_NEAR(g->lookup_world(Vec3(11.25, 1.5, 2.0)), 0.6, 1e-6);  // trilinear halfway
    EXPECT_EQ(g->lookup_world(Vec3(0, 0, 0)), 0.0);
    EXPECT_EQ(g->nonzero_voxels(), 2u);
}

TEST(Vdb, BadVoxelsAreRejectedWithCountAndPosition) {
    const std::string path = write_vdb("bad.vdb", {{openvdb::Coord(1, 1, 1), 0.5f},
                                                   {openvdb::Coord(5, 6, 7), std::numeric_limits<float>::quiet_NaN()},
                                                   {openvdb::Coord(6, 6, 7), -1.0f}});
    const std::string msg = load_error(path);
    EXPECT_NE(msg.find("s.json: /media/0/file: grid \"density\""), std::string::npos) << msg;
    EXPECT_NE(msg.find("has 2 NaN, infinite or negative voxels, the first at (5, 6, 7)"), std::string::npos) << msg;
    const auto clamped = load_vdb_density(path, "density", Mat4(1.0), BadVoxelPolicy::clamp, "s", "/");
    EXPECT_EQ(clamped->max_value(), 0.5f);
}

TEST(Vdb, MissingGridListsTheGridsPresent) {
    const std::string path = write_vdb("one.vdb", {{openvdb::Coord(0), 1.0f}});
    EXPECT_NE(load_error(path, "smoke").find("has no grid named \"smoke\"; grids present: density"), std::string::npos);
    test::write_text(test::temp_path("corrupt.vdb"), "not a vdb at all");
    EXPECT_NE(load_error(test::temp_path("corrupt.vdb"))
                  .find("is damaged or unsupported: not a VDB file (wrong magic number)"),
              std::string::npos);
}

TEST(Vdb, EmptyGridIsAnEmptyMedium) {
    const std::string path = write_vdb("empty.vdb", {});
    const auto g = load_vdb_density(path, "density", Mat4(1.0), BadVoxelPolicy::reject, "s", "/");
    EXPECT_EQ(g->max_value(), 0.0);
    EXPECT_EQ(g->lookup_world(Vec3(0.0)), 0.0);
}
