// Temporary-then-rename writes.
#include "core/base/atomic_file.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace pivol {

namespace fs = std::filesystem;

std::string temporary_path_beside(const std::string& path) {
    const fs::path p(path);
    // Appended piece by piece: GCC 12 warns (-Wrestrict, a false positive) on the one-line sum.
    std::string name = ".";
    name += p.filename().string();
    name += ".tmp";
    name += std::to_string(getpid());
    name += p.extension().string();
    return (p.parent_path() / name).string();
}

void replace_with_temporary(const std::string& temporary, const std::string& path) {
    std::error_code ec;
    fs::rename(temporary, path, ec);
    if (ec) {
        fs::remove(temporary, ec);
        throw std::runtime_error("cannot move the finished file to \"" + path + "\": " + ec.message());
    }
}

void write_text_atomically(const std::string& path, const std::string& text) {
    const std::string tmp = temporary_path_beside(path);
    {
        std::ofstream out(tmp, std::ios::binary);
        if (!(out << text) || !out.flush()) {
            std::error_code ec;
            fs::remove(tmp, ec);
            throw std::runtime_error("cannot write \"" + path + "\"");
        }
    }
    replace_with_temporary(tmp, path);
}

}  // namespace pivol
