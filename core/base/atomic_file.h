// Output files are written beside their target under a hidden temporary name and renamed over
// it only when complete (rename is atomic within one file system), so a failed or interrupted
// write never leaves a partial file where a user's file was.
#pragma once
#include <string>

namespace pivol {

// ".NAME.tmpPID.EXT" in the target's folder: the extension still tells a writer the format.
std::string temporary_path_beside(const std::string& path);
// Renames the finished temporary over `path`; on failure removes it and throws naming `path`.
void replace_with_temporary(const std::string& temporary, const std::string& path);
// The whole of `text` to `path`, or an exception and `path` as it was.
void write_text_atomically(const std::string& path, const std::string& text);

}  // namespace pivol
