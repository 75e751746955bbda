// Helpers that build small scenes in code for tests: a medium, boundaries, lights.
#pragma once
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "core/media/constant_density.h"
#include "core/scene/scene.h"

namespace pivol::test {

inline Medium homogeneous_medium(const std::string& name, RGB sigma_a, RGB sigma_s, double g = 0.0) {
    const PhaseFunction phase = g == 0.0 ? PhaseFunction(IsotropicPhase{}) : PhaseFunction(HenyeyGreensteinPhase{g});
    return Medium(name, phase, {sigma_a, sigma_s}, std::make_shared<ConstantDensity>());
}

// Adds a shape bounding medium `medium` and its region.
inline void add_bounded_shape(Scene& s, Shape shape, int medium) {
    shape.interior_medium = medium;
    if (shape.type == ShapeType::sphere)
        shape.bounds = {shape.center - Vec3(shape.radius), shape.center + Vec3(shape.radius)};
    else
        for (const Vec3& p : shape.mesh.positions) shape.bounds.expand(p);
    s.shapes.push_back(shape);
    s.regions.push_back({medium, int(s.shapes.size()) - 1, s.shapes.back().bounds});
}

inline Shape sphere_shape(Vec3 c, double r) {
    Shape s;
    s.type = ShapeType::sphere;
    s.center = c;
    s.radius = r;
    return s;
}

inline Shape mesh_shape(TriangleMesh m) {
    Shape s;
    s.type = ShapeType::mesh;
    s.mesh = std::move(m);
    return s;
}

// A convex polyhedron approximating the unit sphere: an octahedron subdivided `levels` times.
inline TriangleMesh icosphere(int levels) {
    TriangleMesh m;
    m.positions = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    m.triangles = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
    for (int l = 0; l < levels; ++l) {
        std::vector<glm::uvec3> tris;
        std::map<std::pair<unsigned, unsigned>, unsigned> mid;
        auto midpoint = [&](unsigned a, unsigned b) {
            const auto key = std::make_pair(std::min(a, b), std::max(a, b));
            auto it = mid.find(key);
            if (it != mid.end()) return it->second;
            m.positions.push_back(glm::normalize(m.positions[a] + m.positions[b]));
            return mid[key] = unsigned(m.positions.size() - 1);
        };
        for (const auto& t : m.triangles) {
            const unsigned a = midpoint(t.x, t.y), b = midpoint(t.y, t.z), c = midpoint(t.z, t.x);
            tris.insert(tris.end(), {{t.x, a, c}, {a, t.y, b}, {c, b, t.z}, {a, b, c}});
        }
        m.triangles = tris;
    }
    return m;
}

// A file in this test process's own scratch folder, removed when the process ends. One folder
// per process, because test runs of other build trees (the sanitizer builds) and other tests of
// a parallel ctest run at the same time: a shared folder let one run's files appear in another's.
inline std::string temp_path(const std::string& name) {
    struct Scratch {
        std::filesystem::path dir =
            std::filesystem::temp_directory_path() / ("pivol_tests_" + std::to_string(getpid()));
        Scratch() { std::filesystem::create_directories(dir); }
        ~Scratch() {
            std::error_code ec;
            std::filesystem::remove_all(dir, ec);
        }
    };
    static const Scratch scratch;
    return (scratch.dir / name).string();
}

inline void write_text(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

// The .json files in the given folders of the source tree (e.g. "/scenes"), sorted.
inline std::vector<std::string> scene_files(std::initializer_list<const char*> folders) {
    std::vector<std::string> out;
    for (const char* dir : folders)
        for (const auto& e : std::filesystem::directory_iterator(std::string(PIVOL_SOURCE_DIR) + dir))
            if (e.path().extension() == ".json") out.push_back(e.path().string());
    std::sort(out.begin(), out.end());
    return out;
}

// A gtest parameter name from a file's stem ("hg_g_0.99" -> "hg_g_0_99").
inline std::string test_name_of_file(const ::testing::TestParamInfo<std::string>& info) {
    std::string name = std::filesystem::path(info.param).stem().string();
    for (char& c : name)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    return name;
}

}  // namespace pivol::test
