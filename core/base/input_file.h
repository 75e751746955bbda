// Whether a path can be read as an input file (a scene, mesh, grid, image): the one check every
// reader makes first, so that a folder, a device or FIFO (whose reading could block or never
// end), a loop of symbolic links or a file without read permission is a clear error naming it
// rather than a hang, a crash or a message from deep inside a library.
#pragma once
#include <optional>
#include <string>

namespace pivol {

// What is wrong ("does not exist", "is a folder", ...), or nullopt when `path` is a regular
// file that can be opened for reading.
std::optional<std::string> input_file_problem(const std::string& path);

}  // namespace pivol
