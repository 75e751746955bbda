// Triangle meshes: loading (OBJ, PLY), vertex welding, and the closedness check that a mesh
// bounding a medium must pass (every edge shared by exactly two triangles, consistently
// oriented), so that rays can never leak through the boundary.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "core/base/math.h"

namespace pivol {

struct TriangleMesh {
    std::vector<Vec3> positions;
    std::vector<glm::uvec3> triangles;
    // Texture coordinates at each triangle's corners, in the triangles' order (so that welding
    // vertices along a seam keeps both sides' coordinates), or empty: the mesh has none.
    std::vector<std::array<Vec2, 3>> corner_uvs;
    bool has_uvs() const { return !corner_uvs.empty(); }
    // The coordinates at barycentric (b1, b2) of triangle `t` (corner 0 has weight 1 - b1 - b2).
    Vec2 uv_at(size_t t, double b1, double b2) const {
        const std::array<Vec2, 3>& c = corner_uvs[t];
        return (1.0 - b1 - b2) * c[0] + b1 * c[1] + b2 * c[2];
    }
    size_t memory_bytes() const {
        return positions.size() * sizeof(Vec3) + triangles.size() * sizeof(glm::uvec3) +
               corner_uvs.size() * sizeof(std::array<Vec2, 3>);
    }
};

// OBJ (tinyobjloader) or PLY (ASCII or binary, our reader), chosen by the file extension.
// Throws InputError naming `scene_file` and `pointer` (the scene field that named the mesh).
TriangleMesh load_mesh(const std::string& path, const std::string& scene_file, const std::string& pointer);
TriangleMesh load_ply(const std::string& path);  // throws std::runtime_error
TriangleMesh read_ply(std::istream& in);         // the same from a stream
TriangleMesh load_obj(const std::string& path);  // throws std::runtime_error
TriangleMesh read_obj(std::istream& in);         // the same from a stream (materials ignored)

// Throws std::runtime_error for a face index past the vertices or a non-finite position; the
// readers call it, so every mesh they return is safe to index.
void validate_mesh(const TriangleMesh& mesh);

// Merges vertices at identical positions and drops triangles with a repeated vertex.
void weld_vertices(TriangleMesh& mesh);

struct MeshTopology {
    std::vector<std::pair<unsigned, unsigned>> open_edges;          // used by one triangle
    std::vector<std::pair<unsigned, unsigned>> non_manifold_edges;  // by more than two
    std::vector<std::pair<unsigned, unsigned>> misoriented_edges;   // two triangles, same direction
    bool closed() const { return open_edges.empty() && non_manifold_edges.empty() && misoriented_edges.empty(); }
};
MeshTopology analyse_topology(const TriangleMesh& mesh);

double signed_volume(const TriangleMesh& mesh);
double surface_area(const TriangleMesh& mesh);

// Welds, checks closedness (InputError listing the offending edges) and turns the triangles
// so their normals face outwards. Degenerate (zero-area) triangles stay in the topology but
// can never be hit. `mesh_name` ("mesh \"torus.obj\"") starts the messages, `role` says what
// needs the mesh closed ("a medium", "a dielectric").
void prepare_medium_boundary(TriangleMesh& mesh, const std::string& scene_file, const std::string& pointer,
                             const std::string& mesh_name, const std::string& role = "a medium");

TriangleMesh make_box_mesh(const Vec3& lo, const Vec3& hi);

}  // namespace pivol
