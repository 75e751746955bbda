// Clearance: the distance to the nearest boundary is exact for each primitive (against dense
// sampling of the primitive) and, through the BVH, never more than the distance to any crossing
// along any ray from the point -- what lets volpath move inside that ball without tracing.
#include <gtest/gtest.h>

#include "accel/scene_accel.h"
#include "accel/surface_distance.h"
#include "core/base/rng.h"
#include "core/base/sampling.h"
#include "tests/unit/test_scenes.h"

using namespace pivol;
using namespace pivol::test;

namespace {
// The minimum distance from p to points of the triangle on a fine barycentric lattice.
double sampled_triangle_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
    const int n = 400;
    double best = k_infinity;
    for (int i = 0; i <= n; ++i)
        for (int j = 0; i + j <= n; ++j) {
            const Vec3 q = a + (b - a) * (double(i) / n) + (c - a) * (double(j) / n);
            best = std::min(best, glm::length(p - q));
        }
    return best;
}

Vec3 random_point(SampleStream& rng, double half_width) {
    return half_width * (2.0 * Vec3(rng.next(), rng.next(), rng.next()) - 1.0);
}
}  // namespace

TEST(SurfaceDistance, TriangleAgreesWithDenseSampling) {
    SampleStream rng(7);
    for (int k = 0; k < 200; ++k) {
        const Vec3 a = random_point(rng, 1.0), b = random_point(rng, 1.0);
        // Every tenth triangle degenerate: c on the line through a and b.
        const Vec3 c = k % 10 == 0 ? a + 0.3 * (b - a) : random_point(rng, 1.0);
        const Vec3 p = random_point(rng, 2.0);
        const double exact = distance_to_triangle(p, a, b, c), sampled = sampled_triangle_distance(p, a, b, c);
        // The lattice's points are at most its spacing (4 / 400 of the edge) from the nearest one.
        EXPECT_LE(exact, sampled + 1e-12) << k;
        EXPECT_NEAR(exact, sampled, 0.01) << k;
    }
}

TEST(SurfaceDistance, SphereAndBoxSurfaces) {
    EXPECT_DOUBLE_EQ(distance_to_sphere_surface(Vec3(0, 0, 0.25), Vec3(0), 1.0), 0.75);
    EXPECT_DOUBLE_EQ(distance_to_sphere_surface(Vec3(3, 0, 0), Vec3(0), 1.0), 2.0);
    const Bounds3 box{Vec3(-1, -2, -3), Vec3(1, 2, 3)};
    EXPECT_NEAR(distance_to_box_surface(Vec3(0.5, 0, 0), box), 0.5, 1e-15);  // inside: the nearest face
    EXPECT_NEAR(distance_to_box_surface(Vec3(0, 0, 2.9), box), 0.1, 1e-15);
    EXPECT_NEAR(distance_to_box_surface(Vec3(4, 6, 3), box), 5.0, 1e-15);  // outside: to the nearest edge
}

TEST(Accel, ClearanceIsTheNearestBoundaryAndNoRayCrossesOneSooner) {
    // A sphere inside an icosphere mesh, an index-matched shape without interior (no boundary at
    // all) and a far box: clearance is the brute-force nearest distance over every boundary.
    const TriangleMesh ico = icosphere(2);
    Scene s;
    s.media.push_back(homogeneous_medium("a", RGB(0.0), RGB(1.0)));
    s.media.push_back(homogeneous_medium("b", RGB(0.0), RGB(1.0)));
    add_bounded_shape(s, mesh_shape(ico), 0);
    add_bounded_shape(s, sphere_shape(Vec3(0.2, 0, 0), 0.3), 1);
    s.shapes.push_back(sphere_shape(Vec3(0, 0.5, 0), 0.1));  // inert
    const SceneAccel accel(s);
    SampleStream rng(3);
    RayPath path;
    for (int k = 0; k < 300; ++k) {
        const Vec3 p = random_point(rng, 1.2);
        double brute = distance_to_sphere_surface(p, Vec3(0.2, 0, 0), 0.3);
        for (const auto& t : ico.triangles)
            brute =
                std::min(brute, distance_to_triangle(p, ico.positions[t.x], ico.positions[t.y], ico.positions[t.z]));
        const double clear = accel.clearance(p, k_infinity);
        // Less by the float error of Embree's copy of the surfaces, never more.
        EXPECT_NEAR(clear, brute, 1e-4 * (1.0 + brute)) << k;
        EXPECT_LE(clear, brute) << k;
        const double capped = accel.clearance(p, 0.5 * brute);
        EXPECT_LE(capped, 0.5 * brute) << "the cap bounds the answer";
        EXPECT_NEAR(capped, 0.5 * brute, 1e-4 * (1.0 + brute));
        for (int d = 0; d < 8; ++d) {
            accel.trace({p, sample_uniform_sphere(rng.next2())}, k_infinity, path);
            for (const MediumSegment& seg : path.segments) {
                if (seg.t0 > 0.0) {
                    EXPECT_GE(seg.t0, clear - 1e-9);
                }
                EXPECT_GE(seg.t1, clear - 1e-9);
            }
        }
    }
}
