// Meshes: readers, welding, closedness, orientation; boundary intervals along rays, with no
// leaks through shared edges and vertices.
#include <gtest/gtest.h>
#include <zlib.h>

#include "accel/scene_accel.h"
#include "core/base/error.h"
#include "core/base/rng.h"
#include "core/base/sampling.h"
#include "core/base/stats.h"
#include "tests/unit/cli_harness.h"
#include "tests/unit/test_scenes.h"

using namespace pivol;
using namespace pivol::test;

TEST(Mesh, BoxIsClosedAndOutward) {
    TriangleMesh box = make_box_mesh(Vec3(-1), Vec3(2));
    EXPECT_TRUE(analyse_topology(box).closed());
    EXPECT_NEAR(signed_volume(box), 27.0, 1e-12);
}

TEST(Mesh, OpenNonManifoldAndMisorientedAreReported) {
    TriangleMesh open = make_box_mesh(Vec3(0), Vec3(1));
    open.triangles.pop_back();
    EXPECT_EQ(analyse_topology(open).open_edges.size(), 3u);

    TriangleMesh doubled = make_box_mesh(Vec3(0), Vec3(1));
    doubled.triangles.push_back(doubled.triangles[0]);
    EXPECT_EQ(analyse_topology(doubled).non_manifold_edges.size(), 3u);

    TriangleMesh flipped = make_box_mesh(Vec3(0), Vec3(1));
    std::swap(flipped.triangles[0].y, flipped.triangles[0].z);
    EXPECT_EQ(analyse_topology(flipped).misoriented_edges.size(), 3u);

    try {
        prepare_medium_boundary(open, "s.json", "/shapes/0/file", "mesh \"open.obj\"");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_NE(
            std::string(e.what()).find(
                "s.json: /shapes/0/file: mesh \"open.obj\" bounds a medium but is not closed: 3 open edges, e.g. ("),
            std::string::npos)
            << e.what();
    }
}

TEST(Mesh, InvertedNormalsAreTurnedOutward) {
    TriangleMesh inside_out = make_box_mesh(Vec3(0), Vec3(1));
    for (auto& t : inside_out.triangles) std::swap(t.y, t.z);
    prepare_medium_boundary(inside_out, "s.json", "/shapes/0", "mesh \"inside_out.obj\"");
    EXPECT_GT(signed_volume(inside_out), 0.0);
}

TEST(Mesh, WeldingJoinsSplitVerticesAndDropsDegenerates) {
    // Two triangles of a square with duplicated corner vertices plus one collapsed triangle.
    TriangleMesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    m.triangles = {{0, 1, 2}, {3, 4, 5}, {0, 3, 1}};
    weld_vertices(m);
    EXPECT_EQ(m.positions.size(), 4u);
    EXPECT_EQ(m.triangles.size(), 2u);
}

TEST(Mesh, ObjAndPlyReadersAgree) {
    const TriangleMesh box = make_box_mesh(Vec3(0), Vec3(1));
    std::string obj, ply_ascii;
    for (const Vec3& p : box.positions)
        obj += "v " + std::to_string(p.x) + " " + std::to_string(p.y) + " " + std::to_string(p.z) + "\n";
    for (const auto& t : box.triangles)
        obj += "f " + std::to_string(t.x + 1) + " " + std::to_string(t.y + 1) + " " + std::to_string(t.z + 1) + "\n";
    ply_ascii =
        "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\nproperty float z\n"
        "element face 12\nproperty list uchar int vertex_indices\nend_header\n";
    for (const Vec3& p : box.positions)
        ply_ascii += std::to_string(p.x) + " " + std::to_string(p.y) + " " + std::to_string(p.z) + "\n";
    for (const auto& t : box.triangles)
        ply_ascii += "3 " + std::to_string(t.x) + " " + std::to_string(t.y) + " " + std::to_string(t.z) + "\n";
    // Binary little-endian with double coordinates and a uint index list.
    std::string ply_bin =
        "ply\nformat binary_little_endian 1.0\nelement vertex 8\nproperty double x\nproperty double y\n"
        "property double z\nelement face 12\nproperty list uchar uint vertex_indices\nend_header\n";
    for (const Vec3& p : box.positions) ply_bin.append(reinterpret_cast<const char*>(&p), 3 * sizeof(double));
    for (const auto& t : box.triangles) {
        ply_bin.push_back(3);
        ply_bin.append(reinterpret_cast<const char*>(&t), 3 * sizeof(unsigned));
    }
    write_text(temp_path("box.obj"), obj);
    write_text(temp_path("box.ply"), ply_ascii);
    write_text(temp_path("box_bin.ply"), ply_bin);
    for (const char* name : {"box.obj", "box.ply", "box_bin.ply"}) {
        const TriangleMesh m = load_mesh(temp_path(name), "s.json", "/shapes/0/file");
        EXPECT_EQ(m.positions.size(), 8u) << name;
        EXPECT_EQ(m.triangles.size(), 12u) << name;
        EXPECT_NEAR(signed_volume(m), 1.0, 1e-6) << name;
    }
}

TEST(Mesh, CorruptFilesGiveClearErrors) {
    // 8 of the 9 numbers, padded so the byte count alone does not give it away.
    write_text(temp_path("truncated.ply"),
               "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
               "end_header\n0 1 2 3 4 5 6 7              \n");
    write_text(temp_path("overclaiming.ply"),
               "ply\nformat binary_little_endian 1.0\nelement vertex 2000000000\nproperty float x\nproperty float y\n"
               "property float z\nend_header\n0000");
    write_text(temp_path("no_xyz.ply"), "ply\nformat ascii 1.0\nelement vertex 1\nproperty float u\nend_header\n0\n");
    write_text(temp_path("garbage.ply"), "this is not a mesh");
    write_text(temp_path("bad_index.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
    write_text(temp_path("empty.obj"), "");
    write_text(temp_path("mesh.stl"), "solid");
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"truncated.ply", "ends early"},
        {"garbage.ply", "not a PLY file"},
        {"overclaiming.ply", "announces more data than the file holds"},
        {"no_xyz.ply", "lacks x, y or z"},
        {"bad_index.obj", "vertex"},
        {"empty.obj", "no triangles"},
        {"mesh.stl", "unknown mesh format"},
        {"missing.obj", "does not exist"},
    };
    for (const auto& [file, expected] : cases) {
        try {
            load_mesh(temp_path(file), "s.json", "/shapes/2/file");
            ADD_FAILURE() << file << " loaded";
        } catch (const InputError& e) {
            const std::string msg = e.what();
            EXPECT_NE(msg.find("s.json: /shapes/2/file: "), std::string::npos) << msg;
            EXPECT_NE(msg.find(expected), std::string::npos) << file << ": " << msg;
        }
    }
}

namespace {
Scene scene_with(std::vector<std::pair<Shape, int>> shapes, int media) {
    Scene s;
    for (int i = 0; i < media; ++i) s.media.push_back(homogeneous_medium("m" + std::to_string(i), RGB(0.0), RGB(1.0)));
    for (auto& [shape, medium] : shapes) add_bounded_shape(s, shape, medium);
    return s;
}
}  // namespace

TEST(Accel, IntervalsThroughSphereBoxAndNesting) {
    const Scene s = scene_with({{sphere_shape(Vec3(0), 1.0), 0},
                                {sphere_shape(Vec3(0), 0.5), 1},
                                {mesh_shape(make_box_mesh(Vec3(-1, -1, -20), Vec3(1, 1, -18))), 0}},
                               2);
    const SceneAccel accel(s);
    RayPath path;
    accel.trace({Vec3(0, 0, 5), Vec3(0, 0, -1)}, k_infinity, path);
    ASSERT_EQ(path.segments.size(), 4u);
    const double expected[4][3] = {{4, 4.5, 0}, {4.5, 5.5, 1}, {5.5, 6, 0}, {23, 25, 2}};
    for (int i = 0; i < 4; ++i) {
        EXPECT_NEAR(path.segments[i].t0, expected[i][0], 1e-5);
        EXPECT_NEAR(path.segments[i].t1, expected[i][1], 1e-5);
        EXPECT_EQ(path.segments[i].region, int(expected[i][2]));
    }
    // Origin inside both spheres: the media containing the origin are found from the exits.
    accel.trace({Vec3(0, 0, 0.1), Vec3(0, 0, 1)}, k_infinity, path);
    ASSERT_EQ(path.segments.size(), 2u);
    EXPECT_EQ(path.segments[0].region, 1);
    EXPECT_NEAR(path.segments[0].t1, 0.4, 1e-5);
    EXPECT_EQ(path.segments[1].region, 0);
    EXPECT_NEAR(path.segments[1].t1, 0.9, 1e-5);
    // A finite t_max cuts the last interval.
    accel.trace({Vec3(0, 0, 0.1), Vec3(0, 0, 1)}, 0.2, path);
    ASSERT_EQ(path.segments.size(), 1u);
    EXPECT_NEAR(path.segments[0].t1, 0.2, 1e-12);
}

TEST(Accel, RaysPastTheCrossingCapAreCountedAsCutShort) {
    // 2,100 nested spheres: a ray through their centre crosses 4,200 boundaries, past the cap.
    std::vector<std::pair<Shape, int>> shells;
    for (int i = 1; i <= 2100; ++i) shells.push_back({sphere_shape(Vec3(0), double(i)), 0});
    const Scene s = scene_with(shells, 1);
    const SceneAccel accel(s);
    RayPath path;
    reset_counters();
    accel.trace({Vec3(0, 0, 3000), Vec3(0, 0, -1)}, k_infinity, path);
    EXPECT_EQ(total_counters().truncated_rays, 1u);
    accel.trace({Vec3(0, 0, 3000), Vec3(0, 0, 1)}, k_infinity, path);  // meets none
    EXPECT_EQ(total_counters().truncated_rays, 1u);
}

TEST(Accel, NoLeaksThroughEdgesAndVertices) {
    // Rays aimed exactly at the vertices and edge midpoints of a closed convex mesh must give
    // one interval equal to the exact convex-polyhedron interval (intersection of half-spaces).
    const TriangleMesh mesh = icosphere(3);
    const Scene s = scene_with({{mesh_shape(mesh), 0}}, 1);
    const SceneAccel accel(s);
    std::vector<Vec3> targets = mesh.positions;
    for (const auto& t : mesh.triangles) targets.push_back(0.5 * (mesh.positions[t.x] + mesh.positions[t.y]));
    SampleStream rng(42);
    RayPath path;
    int checked = 0;
    for (const Vec3& target : targets)
        for (int k = 0; k < 4; ++k) {
            const Vec3 origin = 3.0 * sample_uniform_sphere(rng.next2());
            const Ray ray{origin, glm::normalize(target * 0.999 - origin)};
            double t_in = -k_infinity, t_out = k_infinity;
            for (const auto& tri : mesh.triangles) {
                const Vec3 a = mesh.positions[tri.x];
                const Vec3 n = glm::normalize(glm::cross(mesh.positions[tri.y] - a, mesh.positions[tri.z] - a));
                const double dn = glm::dot(ray.dir, n), t = glm::dot(a - ray.origin, n) / dn;
                if (dn < 0)
                    t_in = std::max(t_in, t);
                else
                    t_out = std::min(t_out, t);
            }
            accel.trace(ray, k_infinity, path);
            ASSERT_EQ(path.segments.size(), 1u) << "ray at " << target.x << " " << target.y << " " << target.z;
            EXPECT_NEAR(path.segments[0].t0, t_in, 1e-4);
            EXPECT_NEAR(path.segments[0].t1, t_out, 1e-4);
            ++checked;
        }
    EXPECT_GT(checked, 1000);
}

TEST(Accel, SceneWithoutShapesBuildsNoBvh) {
    Scene s;
    const SceneAccel accel(s);
    EXPECT_FALSE(accel.has_bvh());
    RayPath path;
    accel.trace({Vec3(0), Vec3(0, 0, 1)}, k_infinity, path);
    EXPECT_TRUE(path.segments.empty());
}

TEST(Accel, FirstShapeHitIsTheFirstOfTheShapesHits) {
    // Manifold NEE walks a mesh with first_shape_hit, which stops the Embree queries early: it
    // must find what shape_hits lists first, through other shapes on the way and from inside.
    const Scene s = scene_with({{mesh_shape(icosphere(2)), 0}, {sphere_shape(Vec3(0.3, 0, 0), 0.4), 1}}, 2);
    const SceneAccel accel(s);
    SampleStream rng(7);
    CacheLineVector<SceneAccel::SurfaceHit> hits;
    Scratch scratch;
    int found = 0;
    for (int i = 0; i < 2000; ++i) {
        const Vec3 origin = (i % 2 ? 0.5 : 3.0) * sample_uniform_sphere(rng.next2());
        const Ray ray{origin, sample_uniform_sphere(rng.next2())};
        for (int shape : {0, 1}) {
            accel.shape_hits(ray, k_infinity, shape, hits, scratch);
            const std::optional<SceneAccel::SurfaceHit> first = accel.first_shape_hit(ray, shape, scratch);
            ASSERT_EQ(first.has_value(), !hits.empty()) << i;
            if (!first) continue;
            EXPECT_EQ(first->t, hits.front().t);
            EXPECT_EQ(first->normal, hits.front().normal);
            ++found;
        }
    }
    EXPECT_GT(found, 1000);
}

// pbrt-v4 scenes ship meshes gzipped: a ".ply.gz" loads as its ".ply", and a damaged one is an
// error naming it.
TEST(Mesh, GzippedMeshesLoadAsTheirPlainFiles) {
    const std::string ply =
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
        "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
    const std::string plain = test::temp_path("tri.ply"), packed = test::temp_path("tri.ply.gz");
    test::write_text(plain, ply);
    gzFile gz = gzopen(packed.c_str(), "wb");
    gzwrite(gz, ply.data(), unsigned(ply.size()));
    gzclose(gz);
    const TriangleMesh a = load_mesh(plain, "s.json", "/shapes/0/file"),
                       b = load_mesh(packed, "s.json", "/shapes/0/file");
    ASSERT_EQ(b.triangles.size(), 1u);
    EXPECT_EQ(a.positions, b.positions);
    std::string bytes = test::read_text(packed);
    test::write_text(packed, bytes.substr(0, bytes.size() / 2));
    try {
        load_mesh(packed, "s.json", "/shapes/0/file");
        FAIL() << "a truncated .ply.gz loaded";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("tri.ply.gz\": the gzip data is damaged or cut short"), std::string::npos)
            << e.what();
    }
}
