// The walk over a float tree: the root's tiles and children, each internal node's masks and
// values and children, each leaf's value mask, then the leaves' voxel blocks in the same order.
#include "core/media/vdb_tree_check.h"

#include <array>
#include <bit>
#include <stdexcept>
#include <vector>

namespace pivol {

namespace {

// io/Compression.h.
constexpr uint32_t k_zip = 0x1, k_active_mask = 0x2, k_blosc = 0x4;
// readCompressedValues' per-node flags: which inactive values and selection mask follow.
enum NodeMetadata : int8_t {
    no_mask_or_inactive_values = 0,
    no_mask_and_minus_background = 1,
    no_mask_and_one_inactive_value = 2,
    mask_and_no_inactive_values = 3,
    mask_and_one_inactive_value = 4,
    mask_and_two_inactive_values = 5,
    no_mask_and_all_values = 6,
};

constexpr int k_leaf_log2 = 3;

struct TreeWalk {
    BoundedReader& in;
    const std::string& where;
    bool half;
    uint32_t compression;
    std::vector<uint16_t> leaf_active_counts;  // in the order of the voxel blocks
    std::vector<uint64_t> words;               // the mask being read

    // A node mask of 2^(3 log2dim) bits: its count of bits on (which bits does not matter here:
    // the counts say how many children follow and how many values a chunk holds).
    uint64_t read_mask(int log2dim, const char* what) {
        words.resize((uint64_t(1) << (3 * log2dim)) / 64);
        in.read_bytes(words.data(), words.size() * 8, [&] { return std::string(what) + " in " + where; });
        uint64_t on = 0;
        for (uint64_t w : words) on += uint64_t(std::popcount(w));
        return on;
    }

    // readCompressedValues for a node of `count` values, `active` of them on in its value mask.
    void node_values(uint64_t count, uint64_t active, const char* node) {
        const auto values = [&] { return std::string("values of ") + node + " in " + where; };
        const auto the = [&](const char* part) { return [&values, part] { return part + values(); }; };
        const int8_t metadata = in.read<int8_t>(the("the compression metadata of the "));
        if (metadata < no_mask_or_inactive_values || metadata > no_mask_and_all_values)
            throw std::runtime_error("the compression metadata of the " + values() + " is " +
                                     std::to_string(int(metadata)) + ", which OpenVDB does not write (damaged)");
        if (metadata == no_mask_and_one_inactive_value || metadata == mask_and_one_inactive_value ||
            metadata == mask_and_two_inactive_values)
            in.skip(metadata == mask_and_two_inactive_values ? 8 : 4, the("the inactive values of the "));
        if (metadata >= mask_and_no_inactive_values && metadata <= mask_and_two_inactive_values)
            in.skip(count / 8, the("the selection mask of the "));
        const uint64_t stored = (compression & k_active_mask) && metadata != no_mask_and_all_values ? active : count;
        if (half && stored == 0) return;  // OpenVDB's half reader reads nothing then
        const uint64_t bytes = stored * (half ? 2 : 4);
        if (!(compression & (k_zip | k_blosc))) return in.skip(bytes, the("the "));
        // A chunk: its size, negative for values stored uncompressed, which must then be the node's.
        const int64_t chunk = in.read<int64_t>(the("the chunk size of the "));
        if (chunk > 0) return in.skip(uint64_t(chunk), the("the compressed "));
        const uint64_t raw = uint64_t(0) - uint64_t(chunk);
        if (raw != bytes)
            throw std::runtime_error("the " + values() + " are an uncompressed chunk of " + std::to_string(raw) +
                                     " bytes where the node holds " + std::to_string(bytes) + " (damaged)");
        in.skip(raw, the("the "));
    }

    // InternalNode::readTopology of 2^log2dim nodes a side (5, then 4), and its children.
    void internal_node(int log2dim) {
        const char* node = log2dim == 5 ? "an upper internal node" : "a lower internal node";
        const uint64_t children = read_mask(log2dim, "the child mask of an internal node");
        const uint64_t active = read_mask(log2dim, "the value mask of an internal node");
        node_values(uint64_t(1) << (3 * log2dim), active, node);
        for (uint64_t c = 0; c < children; ++c) {
            if (log2dim == 5)
                internal_node(4);
            else
                leaf_active_counts.push_back(uint16_t(read_mask(k_leaf_log2, "the value mask of a leaf")));
        }
    }
};

}  // namespace

void check_float_tree(BoundedReader& in, const std::string& where, bool half, uint32_t compression, uint64_t blocks,
                      uint64_t end) {
    in.set_end(blocks);  // the topology lies before the voxel blocks
    in.read<int32_t>("the buffer count of " + where);
    in.read<float>("the background value of " + where);
    const uint64_t tiles = in.read<uint32_t>("the root tile count of " + where);
    const uint64_t children = in.read<uint32_t>("the root child count of " + where);
    // A root tile is a coordinate, a value and an active flag; a child starts with its coordinate.
    in.need(tiles * (12 + 4 + 1) + children * 12,
            "the " + std::to_string(tiles) + " root tiles and " + std::to_string(children) + " children of " + where);
    in.skip(tiles * (12 + 4 + 1), "the root tiles of " + where);
    TreeWalk walk{in, where, half, compression, {}, {}};
    // OpenVDB keeps the root's children in a map ordered by origin and reads their voxel blocks
    // in that order: children out of that order, or two at one origin, would pair blocks with
    // the wrong leaves.
    std::array<int32_t, 3> previous{};
    for (uint64_t c = 0; c < children; ++c) {
        std::array<int32_t, 3> origin;
        in.read_bytes(origin.data(), sizeof(origin), "the origin of a root child of " + where);
        if (c > 0 && !(previous < origin))  // lexicographic, as openvdb::Coord's operator<
            throw std::runtime_error("the root children of " + where +
                                     " are not in the order of their origins, or two share one (damaged)");
        previous = origin;
        walk.internal_node(5);
    }
    in.set_end(end);
    in.seek(blocks, "the voxel blocks of " + where);
    for (uint16_t active : walk.leaf_active_counts) {
        if (walk.read_mask(k_leaf_log2, "the value mask of a leaf's voxel block") != active)
            throw std::runtime_error("a leaf's value mask in the voxel blocks of " + where +
                                     " differs from its mask in the topology (damaged)");
        walk.node_values(uint64_t(1) << (3 * k_leaf_log2), active, "a leaf");
    }
}

}  // namespace pivol
