#include "core/base/path_identity.h"

#include <filesystem>

namespace pivol {

namespace fs = std::filesystem;

bool same_file(const std::string& a, const std::string& b) {
    std::error_code ec;
    if (fs::exists(a, ec) && fs::exists(b, ec)) return fs::equivalent(a, b, ec) && !ec;
    const fs::path ca = fs::weakly_canonical(fs::absolute(a, ec), ec);
    const fs::path cb = fs::weakly_canonical(fs::absolute(b, ec), ec);
    return ca == cb;
}

std::optional<std::string> replaced_file_problem(const std::string& path, const std::vector<RoleOfFile>& files) {
    for (const RoleOfFile& f : files)
        if (!f.path.empty() && same_file(path, f.path))
            return "\"" + path + "\" is " + f.role + "; writing it would replace that";
    return std::nullopt;
}

}  // namespace pivol
