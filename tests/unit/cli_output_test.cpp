// `pivol render`'s outputs: -o moves the PNG preview with the EXR, --png and --no-png override
// it, the extension of -o decides what it names, and missing folders are created, or the
// error (exit 2, naming /film/output or /film/png) comes before any rendering.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/image/image_io.h"
#include "tests/unit/cli_harness.h"
#include "tests/unit/test_scenes.h"

using namespace pivol;
using namespace pivol::test;
namespace fs = std::filesystem;

namespace {

// A render of this scene takes minutes: if it fails within seconds, it failed before rendering.
const char* k_slow = " --integrator volpath --spp 1000000 -D film/width=64 -D film/height=64";

}  // namespace

// The shipped scene's film.png points into out/, relative to where pivol runs; -o elsewhere
// takes the preview along, so it works from a folder without out/ (a fresh clone).
TEST(CliOutput, OutputMovesThePreviewBesideIt) {
    const std::string dir = temp_path("fresh_clone");
    fs::create_directories(dir);
    const std::string render = "cd " + dir + " && " + PIVOL_BINARY + " render " + PIVOL_SOURCE_DIR +
                               "/scenes/milk_sphere.json --width 8 --height 6 --spp 1 -q";
    const RunResult r = run_shell(render + " -o " + dir + "/new/x.exr 2>&1");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_TRUE(fs::is_regular_file(dir + "/new/x.exr"));
    EXPECT_TRUE(fs::is_regular_file(dir + "/new/x.png"));
    EXPECT_FALSE(fs::exists(dir + "/out")) << "the scene's own preview path was used";

    const RunResult elsewhere =
        run_shell(render + " -o " + dir + "/y.exr --png " + dir + "/previews/y_preview.png 2>&1");
    ASSERT_EQ(elsewhere.exit_code, 0) << elsewhere.output;
    EXPECT_TRUE(fs::is_regular_file(dir + "/previews/y_preview.png"));
    EXPECT_FALSE(fs::exists(dir + "/y.png"));

    const RunResult none = run_shell(render + " -o " + dir + "/z.exr --no-png 2>&1");
    ASSERT_EQ(none.exit_code, 0) << none.output;
    EXPECT_TRUE(fs::is_regular_file(dir + "/z.exr"));
    EXPECT_FALSE(fs::exists(dir + "/z.png"));
    EXPECT_EQ(run_shell(render + " --png a.png --no-png 2>&1").exit_code, 2);
}

TEST(CliOutput, CreatesTheScenesOwnFolders) {
    const std::string dir = temp_path("own_folders"), scene = temp_path("own_folders.json");
    fs::remove_all(dir);
    std::string text = tiny_scene(dir + "/a/b/s.exr");
    text.insert(text.find(R"("output":)"), R"("png":")" + dir + R"(/c/s.png", )");
    write_text(scene, text);
    const RunResult r = run_pivol("render " + scene + " -q");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_TRUE(fs::is_regular_file(dir + "/a/b/s.exr"));
    EXPECT_TRUE(fs::is_regular_file(dir + "/c/s.png"));
}

TEST(CliOutput, ExtensionOfTheOutputDecidesWhatItNames) {
    const std::string dir = temp_path("by_extension"), scene = temp_path("by_extension.json");
    write_text(scene, tiny_scene(dir + "/unused.exr"));
    const RunResult png = run_pivol("render " + scene + " -o " + dir + "/p.png -q");
    ASSERT_EQ(png.exit_code, 0) << png.output;
    EXPECT_EQ(read_exr(dir + "/p.exr").width, 12);
    EXPECT_TRUE(fs::is_regular_file(dir + "/p.png"));

    const RunResult jpg = run_pivol("render " + scene + " -o " + dir + "/p.jpg" + k_slow);
    EXPECT_EQ(jpg.exit_code, 2);
    EXPECT_LT(jpg.seconds, 10.0) << "it rendered first";
    for (const char* expected : {"/film/output", "\".jpg\"", ".exr", ".png"})
        EXPECT_NE(jpg.output.find(expected), std::string::npos) << expected << "\n" << jpg.output;
    EXPECT_FALSE(fs::exists(dir + "/p.jpg"));
}

TEST(CliOutput, AFolderThatCannotBeCreatedFailsBeforeRendering) {
    const std::string file = temp_path("a_file"), scene = temp_path("uncreatable.json");
    write_text(file, "not a folder");
    write_text(scene, tiny_scene(temp_path("unused.exr")));
    for (const auto& [option, pointer] : {std::pair{" -o ", "/film/output"}, std::pair{" --png ", "/film/png"}}) {
        const RunResult r = run_pivol("render " + scene + option + file + "/sub/x.png" + k_slow);
        EXPECT_EQ(r.exit_code, 2) << r.output;
        EXPECT_LT(r.seconds, 10.0) << "it rendered first";
        EXPECT_NE(r.output.find(std::string(pointer) + ": cannot create the output folder"), std::string::npos)
            << r.output;
    }
}
