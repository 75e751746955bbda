#include "core/base/input_file.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace pivol {

namespace fs = std::filesystem;

std::optional<std::string> input_file_problem(const std::string& path) {
    std::error_code ec;
    const fs::file_status status = fs::status(path, ec);
    if (status.type() == fs::file_type::not_found) return "does not exist";
    if (ec) return "cannot be reached: " + ec.message();
    if (status.type() == fs::file_type::directory) return "is a folder, not a file";
    if (status.type() != fs::file_type::regular) return "is not a regular file (a device, FIFO or socket)";
    std::ifstream in(path, std::ios::binary);
    if (!in) return std::string("cannot be read: ") + std::strerror(errno);
    return std::nullopt;
}

}  // namespace pivol
