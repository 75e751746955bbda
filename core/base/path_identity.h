// Whether a file a command is about to write is one it reads or writes already: the check that
// keeps `--png scene.json` from replacing the scene, or `diff --out` from replacing the image it
// judges.
#pragma once
#include <optional>
#include <string>
#include <vector>

namespace pivol {

// True when `a` and `b` name one file: the same file when both exist (through symbolic or hard
// links), otherwise the same absolute path once what exists of it is resolved.
bool same_file(const std::string& a, const std::string& b);

// A file a command reads or writes, and what it is to the user ("the scene file").
struct RoleOfFile {
    std::string path, role;
};

// Why writing `path` is refused: "\"PATH\" is ROLE; writing it would replace that", for the first
// of `files` that is the same file; nullopt when none is.
std::optional<std::string> replaced_file_problem(const std::string& path, const std::vector<RoleOfFile>& files);

}  // namespace pivol
