// Checks the tree of one float grid of an OpenVDB file, node by node, before OpenVDB reads it.
// OpenVDB 10 reads a node's values into a buffer of the node's size but copies as many bytes as
// the file's chunk header says (io/Compression.cc, an uncompressed chunk): a damaged header
// writes past the buffer and the process dies (found by `make fuzz`). This walk reads the same
// bytes as OpenVDB (tree/RootNode.h, InternalNode.h and LeafNode.h readTopology and
// readBuffers, io/Compression.h readCompressedValues) and checks every chunk's size against
// the values its node holds.
#pragma once
#include <cstdint>
#include <string>

#include "core/media/vdb_bounded_reader.h"

namespace pivol {

// The tree of grid `where` (a Tree_float_5_4_3, with its values stored as half floats if
// `half`), `in` at the start of its topology; its voxel blocks lie from `blocks` to `end`.
// `compression`: the grid's flags (io/Compression.h). Throws std::runtime_error naming what is
// damaged.
void check_float_tree(BoundedReader& in, const std::string& where, bool half, uint32_t compression, uint64_t blocks,
                      uint64_t end);

}  // namespace pivol
