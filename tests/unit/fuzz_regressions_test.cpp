// Replays every input kept in tests/fuzz/regressions/ (crashers found by `make fuzz`, and
// hostile inputs written by hand): each must parse or fail with the documented error type.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/fuzz/untrusted_input.h"

using namespace pivol;
namespace fs = std::filesystem;

TEST(FuzzRegressions, EveryKeptInputFailsCleanly) {
    int replayed = 0;
    for (const auto& e : fs::directory_iterator(PIVOL_SOURCE_DIR "/tests/fuzz/regressions")) {
        std::ifstream in(e.path(), std::ios::binary);
        std::stringstream ss;
        ss << in.rdbuf();
        const std::string ext = e.path().extension().string();
        const fuzz::InputKind kind = ext == ".ply"   ? fuzz::InputKind::ply
                                     : ext == ".obj" ? fuzz::InputKind::obj
                                     : ext == ".vdb" ? fuzz::InputKind::vdb
                                                     : fuzz::InputKind::scene;
        fuzz::process_untrusted(kind, ss.str());
        ++replayed;
    }
    EXPECT_GE(replayed, 6);
}
