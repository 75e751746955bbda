// Replays every input kept in tests/fuzz/regressions/ (crashers found by `make fuzz`, and
// hostile inputs written by hand): each must parse or fail with the documented error type.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/mesh.h"
#include "core/scene.h"

using namespace pivol;
namespace fs = std::filesystem;

TEST(FuzzRegressions, EveryKeptInputFailsCleanly) {
    int replayed = 0;
    for (const auto& e : fs::directory_iterator(PIVOL_SOURCE_DIR "/tests/fuzz/regressions")) {
        std::ifstream in(e.path(), std::ios::binary);
        std::stringstream ss;
        ss << in.rdbuf();
        if (e.path().extension() == ".ply") {
            std::istringstream ply(ss.str());
            try {  // the same steps as tests/fuzz/fuzz_ply.cpp
                TriangleMesh mesh = read_ply(ply);
                weld_vertices(mesh);
                analyse_topology(mesh);
            } catch (const std::runtime_error&) {
            }
        } else {
            try {
                parse_scene(ss.str(), e.path().string());
            } catch (const InputError&) {
            }
        }
        ++replayed;
    }
    EXPECT_GE(replayed, 4);
}
