// Mesh file readers: OBJ through tinyobjloader; PLY (ascii, binary_little_endian,
// binary_big_endian) with our own reader, since Debian has no packaged PLY library for C++.
#include <tiny_obj_loader.h>

#include <bit>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "core/scene/mesh.h"

namespace pivol {

TriangleMesh load_obj(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error("cannot open file");
    return read_obj(in);
}

namespace {
// tinyobjloader reads a coordinate it cannot parse ("nan", "inf", "1e999", "x") as 0, which
// would silently move the vertex: every `v` line is checked here first, each coordinate (x, y,
// z, an optional w or r, g, b) a complete, finite number.
void check_obj_vertex_lines(const std::string& text) {
    std::istringstream lines(text);
    std::string line;
    size_t line_number = 0, vertex = 0;
    while (std::getline(lines, line)) {
        ++line_number;
        std::istringstream tokens(line);
        std::string keyword, token;
        if (!(tokens >> keyword) || keyword != "v") continue;
        int coordinate = 0;
        while (tokens >> token && token[0] != '#') {
            char* end = nullptr;
            const double value = std::strtod(token.c_str(), &end);
            if (*end != '\0' || !std::isfinite(value))
                throw std::runtime_error("line " + std::to_string(line_number) + ": vertex " + std::to_string(vertex) +
                                         ", coordinate " + std::to_string(coordinate) + " is \"" + token +
                                         "\", not a finite number");
            ++coordinate;
        }
        if (coordinate < 3)
            throw std::runtime_error("line " + std::to_string(line_number) + ": vertex " + std::to_string(vertex) +
                                     " has " + std::to_string(coordinate) + " coordinates, not 3");
        ++vertex;
    }
}
}  // namespace

TriangleMesh read_obj(std::istream& in) {
    std::stringstream text;
    text << in.rdbuf();
    check_obj_vertex_lines(text.str());
    tinyobj::ObjReader reader;
    tinyobj::ObjReaderConfig config;
    config.triangulate = true;
    if (!reader.ParseFromString(text.str(), "", config))
        throw std::runtime_error(reader.Error().empty() ? "cannot parse OBJ" : reader.Error());
    TriangleMesh mesh;
    const auto& v = reader.GetAttrib().vertices;
    for (size_t i = 0; i + 2 < v.size(); i += 3) mesh.positions.emplace_back(v[i], v[i + 1], v[i + 2]);
    const auto& vt = reader.GetAttrib().texcoords;
    // Texture coordinates when every corner has them ("f v/vt"); none when some corner lacks one.
    bool every_corner_textured = !vt.empty();
    for (const auto& shape : reader.GetShapes()) {
        const auto& idx = shape.mesh.indices;
        for (size_t i = 0; i + 2 < idx.size(); i += 3) {
            glm::uvec3 t;
            std::array<Vec2, 3> uv;
            for (int k = 0; k < 3; ++k) {
                if (idx[i + k].vertex_index < 0) throw std::runtime_error("a face has an invalid vertex index");
                t[k] = unsigned(idx[i + k].vertex_index);
                const int j = idx[i + k].texcoord_index;
                if (j < 0 || size_t(2 * j + 1) >= vt.size()) {
                    every_corner_textured = false;
                    continue;
                }
                uv[k] = Vec2(vt[2 * size_t(j)], vt[2 * size_t(j) + 1]);
            }
            mesh.triangles.push_back(t);
            mesh.corner_uvs.push_back(uv);
        }
    }
    if (!every_corner_textured) mesh.corner_uvs.clear();
    validate_mesh(mesh);
    return mesh;
}

namespace {

enum class PlyFormat { ascii, binary_le, binary_be };

struct PlyProperty {
    std::string name, type, count_type;  // count_type non-empty for lists
};
struct PlyElement {
    std::string name;
    size_t count = 0;
    std::vector<PlyProperty> properties;
};

size_t type_size(const std::string& t) {
    if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
    if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
    if (t == "int" || t == "uint" || t == "float" || t == "int32" || t == "uint32" || t == "float32") return 4;
    if (t == "double" || t == "float64") return 8;
    throw std::runtime_error("unknown PLY property type \"" + t + "\"");
}

class PlyValueReader {
public:
    PlyValueReader(std::istream& in, PlyFormat format) : m_in(in), m_format(format) {}
    double read(const std::string& type) {
        if (m_format == PlyFormat::ascii) {
            double v;
            if (!(m_in >> v)) throw std::runtime_error("the PLY data ends early or holds a non-number");
            return v;
        }
        const size_t n = type_size(type);
        unsigned char b[8];
        if (!m_in.read(reinterpret_cast<char*>(b), std::streamsize(n)))
            throw std::runtime_error("the PLY data ends early");
        const bool swap = (m_format == PlyFormat::binary_be) == (std::endian::native == std::endian::little);
        if (swap) std::reverse(b, b + n);
        auto as = [&](auto x) {
            std::memcpy(&x, b, sizeof x);
            return double(x);
        };
        if (type == "char" || type == "int8") return as(int8_t());
        if (type == "uchar" || type == "uint8") return as(uint8_t());
        if (type == "short" || type == "int16") return as(int16_t());
        if (type == "ushort" || type == "uint16") return as(uint16_t());
        if (type == "int" || type == "int32") return as(int32_t());
        if (type == "uint" || type == "uint32") return as(uint32_t());
        if (type == "float" || type == "float32") return as(float());
        return as(double());
    }

private:
    std::istream& m_in;
    PlyFormat m_format;
};

std::vector<PlyElement> read_ply_header(std::istream& in, PlyFormat& format) {
    std::string line;
    if (!std::getline(in, line) || line.rfind("ply", 0) != 0)
        throw std::runtime_error("not a PLY file (no \"ply\" magic)");
    std::vector<PlyElement> elements;
    bool have_format = false;
    while (std::getline(in, line)) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        std::istringstream ls(line);
        std::string word;
        ls >> word;
        if (word == "format") {
            std::string f;
            ls >> f;
            if (f == "ascii")
                format = PlyFormat::ascii;
            else if (f == "binary_little_endian")
                format = PlyFormat::binary_le;
            else if (f == "binary_big_endian")
                format = PlyFormat::binary_be;
            else
                throw std::runtime_error("unknown PLY format \"" + f + "\"");
            have_format = true;
        } else if (word == "element") {
            PlyElement e;
            long long count = -1;
            ls >> e.name >> count;
            if (count < 0 || count > (1ll << 31)) throw std::runtime_error("bad element count in PLY header: " + line);
            e.count = size_t(count);
            elements.push_back(e);
        } else if (word == "property") {
            if (elements.empty()) throw std::runtime_error("PLY property before any element");
            PlyProperty p;
            std::string t;
            ls >> t;
            if (t == "list")
                ls >> p.count_type >> p.type >> p.name;
            else {
                p.type = t;
                ls >> p.name;
            }
            type_size(p.type);
            if (!p.count_type.empty()) type_size(p.count_type);
            elements.back().properties.push_back(p);
        } else if (word == "end_header") {
            if (!have_format) throw std::runtime_error("PLY header has no format line");
            return elements;
        }
    }
    throw std::runtime_error("PLY header has no end_header");
}

// A header can claim two billion elements in a file of a few bytes: refuse counts the data
// cannot hold (each property takes at least its type's size, or two characters in ASCII), so
// the work and memory of reading stay bounded by the file's size. A vertex element must have
// x, y and z.
void check_element_counts(std::istream& in, const std::vector<PlyElement>& elements, PlyFormat format) {
    const std::streampos start = in.tellg();
    in.seekg(0, std::ios::end);
    const double remaining = double(in.tellg() - start);
    in.seekg(start);
    double needed = 0.0;
    for (const PlyElement& e : elements) {
        double per_element = 0.0;
        for (const PlyProperty& p : e.properties)
            per_element +=
                format == PlyFormat::ascii ? 2.0 : double(type_size(p.count_type.empty() ? p.type : p.count_type));
        needed += per_element * double(e.count);
        if (e.name == "vertex" && e.count > 0) {
            int xyz = 0;
            for (const PlyProperty& p : e.properties)
                xyz += p.count_type.empty() && (p.name == "x" || p.name == "y" || p.name == "z");
            if (xyz != 3) throw std::runtime_error("the PLY vertex element lacks x, y or z");
        }
    }
    if (needed > remaining + 1.0)
        throw std::runtime_error("the PLY header announces more data than the file holds (" +
                                 std::to_string(long(needed)) + " bytes at least, " + std::to_string(long(remaining)) +
                                 " present)");
}

}  // namespace

TriangleMesh load_ply(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error("cannot open file");
    return read_ply(in);
}

TriangleMesh read_ply(std::istream& in) {
    PlyFormat format = PlyFormat::ascii;
    const std::vector<PlyElement> elements = read_ply_header(in, format);
    check_element_counts(in, elements, format);
    PlyValueReader reader(in, format);
    TriangleMesh mesh;
    // Per-vertex texture coordinates, under any of the names PLY writers use.
    const auto is_u = [](const std::string& n) { return n == "u" || n == "s" || n == "texture_u" || n == "texture_s"; };
    const auto is_v = [](const std::string& n) { return n == "v" || n == "t" || n == "texture_v" || n == "texture_t"; };
    bool has_u = false, has_v = false;
    for (const PlyElement& e : elements)
        for (const PlyProperty& prop : e.properties)
            if (e.name == "vertex" && prop.count_type.empty()) {
                has_u = has_u || is_u(prop.name);
                has_v = has_v || is_v(prop.name);
            }
    std::vector<Vec2> vertex_uvs;
    for (const PlyElement& e : elements) {
        if (e.properties.empty()) continue;  // nothing stored: skip without looping over the count
        for (size_t i = 0; i < e.count; ++i) {
            Vec3 p(0.0);
            Vec2 uv(0.0);
            for (const PlyProperty& prop : e.properties) {
                if (!prop.count_type.empty()) {
                    const double n = reader.read(prop.count_type);
                    if (n < 0 || n > 1e6) throw std::runtime_error("bad list length in PLY data");
                    std::vector<unsigned> idx;
                    for (int k = 0; k < int(n); ++k) {
                        const double v = reader.read(prop.type);
                        if (v < 0 || v >= 4294967295.0)
                            throw std::runtime_error("negative or huge vertex index in PLY face");
                        idx.push_back(unsigned(v));
                    }
                    if (e.name == "face" && (prop.name == "vertex_indices" || prop.name == "vertex_index"))
                        for (size_t k = 2; k < idx.size(); ++k) mesh.triangles.emplace_back(idx[0], idx[k - 1], idx[k]);
                    continue;
                }
                const double v = reader.read(prop.type);
                if (!std::isfinite(v))
                    throw std::runtime_error("element \"" + e.name + "\" " + std::to_string(i) + ", property \"" +
                                             prop.name + "\" is " + std::to_string(v) + ", not a finite number");
                if (e.name == "vertex") {
                    if (prop.name == "x")
                        p.x = v;
                    else if (prop.name == "y")
                        p.y = v;
                    else if (prop.name == "z")
                        p.z = v;
                    else if (is_u(prop.name))
                        uv.x = v;
                    else if (is_v(prop.name))
                        uv.y = v;
                }
            }
            if (e.name == "vertex") {
                mesh.positions.push_back(p);
                vertex_uvs.push_back(uv);
            }
        }
    }
    if (has_u && has_v)
        for (const glm::uvec3& t : mesh.triangles)
            if (std::max({t.x, t.y, t.z}) < vertex_uvs.size())  // else validate_mesh names the face
                mesh.corner_uvs.push_back({vertex_uvs[t.x], vertex_uvs[t.y], vertex_uvs[t.z]});
    validate_mesh(mesh);
    return mesh;
}

}  // namespace pivol
