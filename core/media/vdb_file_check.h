// Checks the framing of an OpenVDB file before OpenVDB reads it. OpenVDB trusts every length
// and offset it reads (a truncated file made it copy a length read from garbage and hang), so
// pivol walks the header, the file and grid metadata, every grid descriptor and every float
// grid's tree node by node (vdb_tree_check.h), and checks each length, count and offset against
// the file's size and each node's chunk of values against the values the node holds.
#pragma once
#include <string>

namespace pivol {

// Throws std::runtime_error saying what is damaged and at which byte, for a file OpenVDB could
// not read safely: not a VDB file, a format this build does not read, a file written without
// grid offsets, any length, count or offset that runs past the end of the file or its grid, or a
// node whose values are not the size it needs.
void check_vdb_file_structure(const std::string& path);

}  // namespace pivol
