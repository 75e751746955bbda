// Mesh welding, topology analysis and boundary preparation.
#include "core/scene/mesh.h"

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <tuple>

#include "core/base/error.h"
#include "core/base/gzip.h"
#include "core/base/input_file.h"

namespace pivol {

TriangleMesh load_mesh(const std::string& path, const std::string& scene_file, const std::string& pointer) {
    if (const auto problem = input_file_problem(path))
        throw InputError(scene_file, pointer, "mesh file \"" + path + "\" " + *problem);
    // A gzipped mesh (".ply.gz", as pbrt-v4 scenes ship them) is named by the extension before.
    const std::filesystem::path file(path);
    const bool gzipped = file.extension() == ".gz" || file.extension() == ".GZ";
    const std::string ext = (gzipped ? file.stem() : file).extension().string();
    try {
        TriangleMesh mesh;
        const bool obj = ext == ".obj" || ext == ".OBJ", ply = ext == ".ply" || ext == ".PLY";
        if (!obj && !ply)
            throw std::runtime_error("unknown mesh format \"" + ext + "\"; expected .obj or .ply (or either .gz)");
        if (gzipped) {
            std::ifstream in(path, std::ios::binary);
            std::stringstream bytes;
            bytes << in.rdbuf();
            std::istringstream text(gunzip(bytes.str()));
            mesh = obj ? read_obj(text) : read_ply(text);
        } else {
            mesh = obj ? load_obj(path) : load_ply(path);
        }
        if (mesh.triangles.empty()) throw std::runtime_error("the mesh has no triangles");
        return mesh;
    } catch (const std::exception& e) {
        if (dynamic_cast<const InputError*>(&e)) throw;
        throw InputError(scene_file, pointer, "mesh \"" + path + "\": " + e.what());
    }
}

void validate_mesh(const TriangleMesh& mesh) {
    for (const auto& t : mesh.triangles)
        for (int k = 0; k < 3; ++k)
            if (t[k] >= mesh.positions.size())
                throw std::runtime_error("a face refers to a vertex that does not exist");
    for (size_t i = 0; i < mesh.positions.size(); ++i)
        if (!is_finite(mesh.positions[i])) throw std::runtime_error("vertex " + std::to_string(i) + " is not finite");
    if (mesh.has_uvs() && mesh.corner_uvs.size() != mesh.triangles.size())
        throw std::runtime_error("the texture coordinates do not cover every triangle");
    for (const auto& corners : mesh.corner_uvs)
        for (const Vec2& uv : corners)
            if (!std::isfinite(uv.x) || !std::isfinite(uv.y))
                throw std::runtime_error("a texture coordinate is not finite");
}

void weld_vertices(TriangleMesh& mesh) {
    std::map<std::tuple<double, double, double>, unsigned> index_of;
    std::vector<unsigned> remap(mesh.positions.size());
    std::vector<Vec3> welded;
    for (size_t i = 0; i < mesh.positions.size(); ++i) {
        const Vec3& p = mesh.positions[i];
        auto [it, inserted] = index_of.try_emplace({p.x, p.y, p.z}, unsigned(welded.size()));
        if (inserted) welded.push_back(p);
        remap[i] = it->second;
    }
    std::vector<glm::uvec3> tris;
    std::vector<std::array<Vec2, 3>> uvs;
    for (size_t i = 0; i < mesh.triangles.size(); ++i) {
        const glm::uvec3& t = mesh.triangles[i];
        const glm::uvec3 r(remap[t.x], remap[t.y], remap[t.z]);
        if (r.x == r.y || r.y == r.z || r.z == r.x) continue;
        tris.push_back(r);
        if (mesh.has_uvs()) uvs.push_back(mesh.corner_uvs[i]);
    }
    mesh.positions = std::move(welded);
    mesh.triangles = std::move(tris);
    mesh.corner_uvs = std::move(uvs);
}

MeshTopology analyse_topology(const TriangleMesh& mesh) {
    // For each undirected edge: how often it is used a->b (a < b) and b->a.
    std::map<std::pair<unsigned, unsigned>, std::pair<int, int>> uses;
    for (const auto& t : mesh.triangles)
        for (int k = 0; k < 3; ++k) {
            const unsigned a = t[k], b = t[(k + 1) % 3];
            auto& u = uses[{std::min(a, b), std::max(a, b)}];
            (a < b ? u.first : u.second) += 1;
        }
    MeshTopology topo;
    for (const auto& [edge, u] : uses) {
        const int total = u.first + u.second;
        if (total == 1)
            topo.open_edges.push_back(edge);
        else if (total > 2)
            topo.non_manifold_edges.push_back(edge);
        else if (u.first != 1)
            topo.misoriented_edges.push_back(edge);
    }
    return topo;
}

double signed_volume(const TriangleMesh& mesh) {
    double v = 0.0;
    for (const auto& t : mesh.triangles)
        v += glm::dot(mesh.positions[t.x], glm::cross(mesh.positions[t.y], mesh.positions[t.z]));
    return v / 6.0;
}

double surface_area(const TriangleMesh& mesh) {
    double a = 0.0;
    for (const auto& t : mesh.triangles) {
        const Vec3 &p = mesh.positions[t.x], &q = mesh.positions[t.y], &r = mesh.positions[t.z];
        a += glm::length(glm::cross(q - p, r - p));
    }
    return a / 2.0;
}

namespace {
std::string list_edges(const TriangleMesh& mesh, const std::vector<std::pair<unsigned, unsigned>>& edges) {
    std::string s;
    for (size_t i = 0; i < std::min<size_t>(edges.size(), 5); ++i) {
        const Vec3 &a = mesh.positions[edges[i].first], &b = mesh.positions[edges[i].second];
        char buf[160];
        std::snprintf(buf, sizeof buf, "%s(%g %g %g)-(%g %g %g)", i ? ", " : "", a.x, a.y, a.z, b.x, b.y, b.z);
        s += buf;
    }
    if (edges.size() > 5) s += ", ...";
    return s;
}
}  // namespace

void prepare_medium_boundary(TriangleMesh& mesh, const std::string& scene_file, const std::string& pointer,
                             const std::string& mesh_name, const std::string& role) {
    weld_vertices(mesh);
    const MeshTopology topo = analyse_topology(mesh);
    if (!topo.open_edges.empty())
        throw InputError(scene_file, pointer,
                         mesh_name + " bounds " + role +
                             " but is not closed: " + std::to_string(topo.open_edges.size()) + " open edges, e.g. " +
                             list_edges(mesh, topo.open_edges));
    if (!topo.non_manifold_edges.empty())
        throw InputError(
            scene_file, pointer,
            mesh_name + " bounds " + role + " but is not manifold: " + std::to_string(topo.non_manifold_edges.size()) +
                " edges shared by more than two triangles, e.g. " + list_edges(mesh, topo.non_manifold_edges));
    if (!topo.misoriented_edges.empty())
        throw InputError(scene_file, pointer,
                         mesh_name + ": its triangles are not consistently oriented: " +
                             std::to_string(topo.misoriented_edges.size()) + " edges, e.g. " +
                             list_edges(mesh, topo.misoriented_edges));
    if (signed_volume(mesh) < 0.0) {  // inverted normals: turn every triangle
        for (auto& t : mesh.triangles) std::swap(t.y, t.z);
        for (auto& c : mesh.corner_uvs) std::swap(c[1], c[2]);
    }
}

TriangleMesh make_box_mesh(const Vec3& lo, const Vec3& hi) {
    TriangleMesh m;
    for (int c = 0; c < 8; ++c) m.positions.emplace_back(c & 1 ? hi.x : lo.x, c & 2 ? hi.y : lo.y, c & 4 ? hi.z : lo.z);
    // Counter-clockwise seen from outside, so normals face outwards.
    const unsigned quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
    for (const auto& q : quads) {
        m.triangles.emplace_back(q[0], q[1], q[2]);
        m.triangles.emplace_back(q[0], q[2], q[3]);
    }
    return m;
}

}  // namespace pivol
