// `pivol diff` for scripts: --tolerance on the RMSE fails the command (exit 1), --out writes
// image - reference as an EXR, and stderr warns when the images come from different scenes
// or one of them is an 8-bit preview.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/base/json_reader.h"
#include "core/image/image_io.h"
#include "tests/unit/cli_harness.h"
#include "tests/unit/test_scenes.h"

using namespace pivol;
using namespace pivol::test;
namespace fs = std::filesystem;

namespace {

// Two renders of one scene (same pivol:sceneOnlyHash) at different spp, one of another scene, and
// an 8-bit preview of the first.
struct DiffInputs {
    std::string low, high, other, preview;
};

const DiffInputs& inputs() {
    static const DiffInputs in = [] {
        const std::string scene = temp_path("diff.json");
        write_text(scene, tiny_scene(temp_path("unused.exr")));
        DiffInputs d{temp_path("low.exr"), temp_path("high.exr"), temp_path("other.exr"), temp_path("low.png")};
        const std::string render = "render " + scene + " -q ";
        EXPECT_EQ(run_pivol(render + "--spp 1 -o " + d.low + " --png " + d.preview).exit_code, 0);
        EXPECT_EQ(run_pivol(render + "--spp 8 -o " + d.high).exit_code, 0);
        EXPECT_EQ(run_pivol(render + "--spp 8 -D media/0/g=0.2 -o " + d.other).exit_code, 0);
        return d;
    }();
    return in;
}

double rmse_of(const RunResult& json_run) {
    const std::string out = json_run.output.substr(json_run.output.find('{'));
    return Json::parse(out.substr(0, out.find('\n')))["rmse"].get<double>();
}

}  // namespace

TEST(CliDiff, ToleranceOnTheRmseDecidesTheExitCode) {
    const DiffInputs& in = inputs();
    const std::string diff = "diff " + in.low + " " + in.high;
    const double rmse = rmse_of(run_pivol(diff + " --json"));
    ASSERT_GT(rmse, 0.0);
    const RunResult within = run_pivol(diff + " --tolerance " + std::to_string(rmse * 2));
    EXPECT_EQ(within.exit_code, 0) << within.output;
    EXPECT_EQ(within.output.find("warning"), std::string::npos) << "same scene, float images:\n" << within.output;
    const RunResult beyond = run_pivol(diff + " --tolerance " + std::to_string(rmse / 2) + " --json");
    EXPECT_EQ(beyond.exit_code, 1) << beyond.output;
    EXPECT_NE(beyond.output.find("is not within the tolerance"), std::string::npos) << beyond.output;
    EXPECT_NE(beyond.output.find("\"within_tolerance\": false"), std::string::npos) << beyond.output;
    EXPECT_EQ(run_pivol("diff " + in.low + " " + in.low + " --tolerance 0").exit_code, 0);  // equal: RMSE 0
    EXPECT_EQ(run_pivol(diff + " --tolerance -1").exit_code, 2);
}

TEST(CliDiff, OutWritesTheSignedDifference) {
    const DiffInputs& in = inputs();
    const std::string out = temp_path("diffs/low_minus_high.exr");
    const RunResult r = run_pivol("diff " + in.low + " " + in.high + " --out " + out);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const ImageRGB d = read_exr(out), a = read_exr(in.low), b = read_exr(in.high);
    ASSERT_EQ(d.rgb.size(), a.rgb.size());
    for (size_t i = 0; i < d.rgb.size(); ++i) ASSERT_EQ(d.rgb[i], a.rgb[i] - b.rgb[i]) << i;
    const RunResult png = run_pivol("diff " + in.low + " " + in.high + " --out " + temp_path("d.png"));
    EXPECT_EQ(png.exit_code, 2) << png.output;
    EXPECT_NE(png.output.find(".exr"), std::string::npos) << png.output;
}

TEST(CliDiff, WarnsAboutOtherScenesAndEightBitImages) {
    const DiffInputs& in = inputs();
    const RunResult scenes = run_pivol("diff " + in.high + " " + in.other);
    EXPECT_EQ(scenes.exit_code, 0) << scenes.output;
    EXPECT_NE(scenes.output.find("warning: the images were rendered from different scenes"), std::string::npos)
        << scenes.output;
    // Another integrator and seed on the same scene is what diff is for: no warning.
    const std::string volpath = temp_path("volpath.exr");
    ASSERT_EQ(run_pivol("render " + temp_path("diff.json") + " -q --integrator volpath --seed 3 --spp 2 -o " + volpath)
                  .exit_code,
              0);
    const RunResult same_scene = run_pivol("diff " + volpath + " " + in.high);
    EXPECT_EQ(same_scene.output.find("warning"), std::string::npos) << same_scene.output;
    const RunResult preview = run_pivol("diff " + in.preview + " " + in.low);
    EXPECT_EQ(preview.exit_code, 0) << preview.output;
    EXPECT_NE(preview.output.find("warning: " + in.preview + " stores uint8 integers, not floats"), std::string::npos)
        << preview.output;
}
