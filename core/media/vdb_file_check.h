// Checks the framing of an OpenVDB file before OpenVDB reads it. OpenVDB trusts every length
// and offset it reads (a truncated file made it copy a length read from garbage and hang), so
// pivol walks the header, the file and grid metadata, every grid descriptor and the start of
// every grid itself, and checks each length, count and offset against the file's size.
#pragma once
#include <string>

namespace pivol {

// Throws std::runtime_error saying what is damaged and at which byte, for a file OpenVDB could
// not read safely: not a VDB file, a format this build does not read, a file written without
// grid offsets, or any length, count or offset that runs past the end of the file or its grid.
void check_vdb_file_structure(const std::string& path);

}  // namespace pivol
