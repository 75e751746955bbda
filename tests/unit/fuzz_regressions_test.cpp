// Replays every input kept in tests/fuzz/regressions/ (crashers found by `make fuzz`, and
// hostile inputs written by hand): each must parse or fail with the documented error type.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/fuzz/untrusted_input.h"

using namespace pivol;
namespace fs = std::filesystem;

namespace {
// Under AddressSanitizer or ThreadSanitizer, OpenVDB's request for a buffer of a garbage size
// aborts in the sanitizer's allocator instead of throwing std::bad_alloc (which pivol turns into
// exit 2), so the files named for that case are replayed only in builds without them.
bool aborts_under_a_sanitizer_allocator(const fs::path& file) {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
    return file.filename().string().find("size_garbage") != std::string::npos;
#else
    (void)file;
    return false;
#endif
}
}  // namespace

TEST(FuzzRegressions, EveryKeptInputFailsCleanly) {
    int replayed = 0;
    for (const auto& e : fs::directory_iterator(PIVOL_SOURCE_DIR "/tests/fuzz/regressions")) {
        if (aborts_under_a_sanitizer_allocator(e.path())) continue;
        std::ifstream in(e.path(), std::ios::binary);
        std::stringstream ss;
        ss << in.rdbuf();
        const std::string ext = e.path().extension().string();
        const fuzz::InputKind kind = ext == ".ply"    ? fuzz::InputKind::ply
                                     : ext == ".obj"  ? fuzz::InputKind::obj
                                     : ext == ".vdb"  ? fuzz::InputKind::vdb
                                     : ext == ".exr"  ? fuzz::InputKind::exr
                                     : ext == ".pbrt" ? fuzz::InputKind::pbrt
                                                      : fuzz::InputKind::scene;
        fuzz::process_untrusted(kind, ss.str());
        ++replayed;
    }
    EXPECT_GE(replayed, 13);
}
