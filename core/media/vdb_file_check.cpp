// The walk over an OpenVDB file's framing. The layout (OpenVDB 10, io/Archive.cc, io/File.cc,
// io/GridDescriptor.cc, MetaMap.cc, math/Transform.cc, tree/RootNode.h): a header; the file's
// metadata; a grid count; then per grid a descriptor (unique name, type, instance parent, and
// the offsets of the grid, its voxel blocks and its end), followed by the grid itself
// (compression flags, grid metadata, transform, topology, blocks). Lengths are little-endian
// uint32, offsets int64, as OpenVDB writes them on every platform it supports.
#include "core/media/vdb_file_check.h"

#include <openvdb/version.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>

#include "core/media/vdb_bounded_reader.h"
#include "core/media/vdb_tree_check.h"

namespace pivol {

namespace {

constexpr int64_t k_vdb_magic = 0x56444220;
constexpr uint32_t k_oldest_version = 222;  // per-grid compression flags (OpenVDB 3 and later)

// The value sizes of OpenVDB's fixed-size metadata types (Metadata.h); other types carry
// their own length, which is checked against the file.
uint32_t fixed_metadata_size(const std::string& type) {
    static const std::map<std::string, uint32_t> sizes = {{"bool", 1},   {"int32", 4},  {"int64", 8},  {"float", 4},
                                                          {"double", 8}, {"vec2i", 8},  {"vec2s", 8},  {"vec2d", 16},
                                                          {"vec3i", 12}, {"vec3s", 12}, {"vec3d", 24}, {"vec4i", 16},
                                                          {"vec4s", 16}, {"vec4d", 32}, {"mat4s", 64}, {"mat4d", 128}};
    const auto it = sizes.find(type);
    return it == sizes.end() ? 0 : it->second;
}

// io::DelayedLoadMetadata (type "__delayedload") is parsed by OpenVDB from counts of its own:
// a leaf count, then a mask and a table of compressed sizes, each stored raw or compressed.
void check_delayed_load_metadata(BoundedReader& in, uint32_t bytes, const std::string& what) {
    if (bytes == 0) return;
    const uint64_t end = in.position() + bytes;
    auto within = [&](uint64_t n, const std::string& part) {
        if (n > end - in.position())
            throw std::runtime_error(what + ": " + part + " at byte " + std::to_string(in.position()) +
                                     " runs past the metadata's own length");
    };
    within(8, "the leaf count");
    const uint32_t leaves = in.read<uint32_t>(what);
    // Every leaf has at least a 64-byte value mask in the file, so a count beyond the file's
    // size is garbage (and would make OpenVDB allocate for it).
    if (leaves > in.size()) throw std::runtime_error(what + " claims " + std::to_string(leaves) + " leaves");
    const uint32_t mask_bytes = in.read<uint32_t>(what);
    const uint64_t mask_stored = mask_bytes > 0 ? mask_bytes : uint64_t(leaves);
    within(mask_stored + 4, "the leaf mask");
    in.skip(mask_stored, what);
    const uint32_t sizes_bytes = in.read<uint32_t>(what);
    if (sizes_bytes != UINT32_MAX) {
        const uint64_t sizes_stored = sizes_bytes > 0 ? sizes_bytes : uint64_t(leaves) * 8;
        within(sizes_stored, "the compressed sizes");
        in.skip(sizes_stored, what);
    }
    in.seek(end, what);
}

void check_metadata(BoundedReader& in, const std::string& owner) {
    const uint32_t count = in.read<uint32_t>("the metadata count of " + owner);
    for (uint32_t i = 0; i < count; ++i) {
        const std::string item = "metadata item " + std::to_string(i) + " of " + owner;
        const std::string name = in.read_string("the name of " + item);
        const std::string type = in.read_string("the type of " + item + " (\"" + name + "\")");
        const uint32_t bytes = in.read<uint32_t>("the size of " + item + " (\"" + name + "\")");
        const uint32_t fixed = fixed_metadata_size(type);
        if (fixed != 0 && bytes != fixed)
            throw std::runtime_error(item + " (\"" + name + "\", " + type + ") says it holds " + std::to_string(bytes) +
                                     " bytes; that type has " + std::to_string(fixed));
        in.need(bytes, item + " (\"" + name + "\")");
        if (type == "__delayedload")
            check_delayed_load_metadata(in, bytes, item);
        else
            in.skip(bytes, item);
    }
}

// The bytes each linear map of math/Maps.h stores after its type name.
uint64_t map_payload_bytes(const std::string& type, const std::string& grid) {
    static const std::map<std::string, uint64_t> sizes = {{"AffineMap", 128},
                                                          {"UnitaryMap", 128},
                                                          {"ScaleMap", 120},
                                                          {"UniformScaleMap", 120},
                                                          {"TranslationMap", 24},
                                                          {"ScaleTranslateMap", 144},
                                                          {"UniformScaleTranslateMap", 144}};
    const auto it = sizes.find(type);
    if (it == sizes.end())
        throw std::runtime_error("grid \"" + grid + "\" has transform type \"" + type +
                                 "\", which is unknown or not linear (pivol reads linear transforms only)");
    return it->second;
}

// One grid: compression flags, metadata, transform and, for float trees that are not instances
// of another grid, the tree.
void check_grid(BoundedReader& in, const std::string& grid, const std::string& type, bool instance, uint64_t blocks,
                uint64_t end) {
    const std::string where = "grid \"" + grid + "\"";
    const uint32_t compression = in.read<uint32_t>("the compression flags of " + where);
    if (compression > 7)  // zip, active mask, blosc (io/Compression.h)
        throw std::runtime_error(where + " has unknown compression flags " + std::to_string(compression));
    check_metadata(in, where);
    const std::string map = in.read_string("the transform type of " + where);
    in.skip(map_payload_bytes(map, grid), "the transform of " + where);
    if (instance || (type != "Tree_float_5_4_3" && type != "Tree_float_5_4_3_HalfFloat")) return;
    check_float_tree(in, where, type == "Tree_float_5_4_3_HalfFloat", compression, blocks, end);
}

void check_header(BoundedReader& in) {
    if (in.read<int64_t>("the magic number") != k_vdb_magic)
        throw std::runtime_error("not a VDB file (wrong magic number)");
    const uint32_t version = in.read<uint32_t>("the file format version");
    if (version < k_oldest_version || version > openvdb::OPENVDB_FILE_VERSION)
        throw std::runtime_error("file format version " + std::to_string(version) +
                                 " is not supported (this build reads " + std::to_string(k_oldest_version) + " to " +
                                 std::to_string(openvdb::OPENVDB_FILE_VERSION) + ")");
    in.skip(8, "the library version");
    if (in.read<char>("the grid-offsets flag") == 0)
        throw std::runtime_error(
            "the file was written as a stream, without grid offsets; re-save it with OpenVDB's "
            "io::File (or vdb_print/vdb_tool) to render it");
    in.skip(36, "the file's UUID");
    check_metadata(in, "the file");
}

}  // namespace

void check_vdb_file_structure(const std::string& path) {
    BoundedReader in(path);
    check_header(in);
    const int32_t grids = in.read<int32_t>("the grid count");
    // A descriptor takes at least 3 length words and 3 offsets.
    if (grids < 0 || uint64_t(grids) * 36 > in.size() - in.position())
        throw std::runtime_error("the grid count " + std::to_string(grids) + " does not fit in the file");
    for (int32_t g = 0; g < grids; ++g) {
        const std::string descriptor = "grid descriptor " + std::to_string(g);
        const std::string name = in.read_string("the name in " + descriptor);
        const std::string type = in.read_string("the type of grid \"" + name + "\"");
        const std::string parent = in.read_string("the instance parent of grid \"" + name + "\"");
        const auto grid_pos = in.read<int64_t>("the offset of grid \"" + name + "\"");
        const auto block_pos = in.read<int64_t>("the block offset of grid \"" + name + "\"");
        const auto end_pos = in.read<int64_t>("the end offset of grid \"" + name + "\"");
        if (!(int64_t(in.position()) <= grid_pos && grid_pos <= block_pos && block_pos <= end_pos))
            throw std::runtime_error("grid \"" + name + "\" has inconsistent offsets (grid " +
                                     std::to_string(grid_pos) + ", blocks " + std::to_string(block_pos) + ", end " +
                                     std::to_string(end_pos) + ")");
        if (uint64_t(end_pos) > in.size())
            throw std::runtime_error("grid \"" + name + "\" ends at byte " + std::to_string(end_pos) +
                                     " but the file has " + std::to_string(in.size()) + " bytes (truncated?)");
        in.seek(uint64_t(grid_pos), "the offset of grid \"" + name + "\"");
        in.set_end(uint64_t(end_pos));
        check_grid(in, name, type, !parent.empty(), uint64_t(block_pos), uint64_t(end_pos));
        in.set_end(in.size());
        in.seek(uint64_t(end_pos), "the end offset of grid \"" + name + "\"");
    }
}

}  // namespace pivol
