// `pivol compare` with awkward paths and tiny images: an output folder and a scene whose names
// hold a quote, a double quote, spaces and a backslash get their plot (gnuplot is run without a
// shell, and the scene's name is quoted inside the gnuplot script), and a 4x3 image still gives
// a complete report. Without --integrators it lists what the scene calls for.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "apps/compare_command.h"
#include "core/image/image_io.h"
#include "integrators/interface/integrator.h"
#include "tests/unit/cli_harness.h"
#include "tests/unit/test_scenes.h"

using namespace pivol;
using namespace pivol::test;
namespace fs = std::filesystem;

TEST(CliCompare, AwkwardPathsAndTinyImages) {
    const std::string dir = temp_path("it's a \"report\" \\ here"), scene = temp_path("o'neil \\ scene.json");
    fs::remove_all(dir);
    write_text(scene, tiny_scene(temp_path("unused.exr")));
    const RunResult r = run_pivol("compare " + shell_quoted(scene) + " --integrators direct,volpath --budgets 0.05 " +
                                  "--reference-budget 0.2 --width 4 --height 3 -q --out " + shell_quoted(dir));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(r.output.find("no plot"), std::string::npos) << r.output;
    for (const char* file : {"report.md", "results.csv", "strip.png", "error_vs_time.png", "error_vs_time.gp"})
        EXPECT_TRUE(fs::is_regular_file(dir + "/" + file)) << file;
    EXPECT_NE(read_text(dir + "/error_vs_time.gp").find("o''neil \\ scene.json"), std::string::npos);
    EXPECT_EQ(read_text(dir + "/report.md").find("No plot"), std::string::npos);
}

namespace {

// `pivol compare` of the tiny scene, written as NAME.json, into the folder NAME (emptied first),
// with `args`; the folder and the scene file.
struct TinyCompare {
    std::string dir, scene;
    RunResult result;
};
TinyCompare compare_tiny(const std::string& name, const std::string& args) {
    TinyCompare c{temp_path(name), temp_path(name + ".json"), {}};
    fs::remove_all(c.dir);
    write_text(c.scene, tiny_scene(temp_path("unused.exr")));
    c.result = run_pivol("compare " + c.scene + " " + args + " -q --out " + c.dir);
    return c;
}

}  // namespace

// Without --integrators compare measures the answers for translucent objects, mc-diffusion and
// mc-similarity, where an object diffuses, and leaves them out where they would be volpath again
// (nothing scatters).
TEST(CliCompare, ListsMcDiffusionByDefaultWhereAnObjectDiffuses) {
    const TinyCompare c = compare_tiny("compare_default", "--budgets 0.05 --reference-budget 0.2 --width 4 --height 3");
    ASSERT_EQ(c.result.exit_code, 0) << c.result.output;
    const std::string csv = read_text(c.dir + "/results.csv");
    for (const char* name : {"direct", "pi-wkb", "hybrid", "mc-diffusion", "mc-similarity", "volpath", "mc-raymarch"})
        EXPECT_NE(csv.find(std::string("\n") + name + ","), std::string::npos) << name << " missing:\n" << csv;

    Scene absorbing;
    absorbing.media.push_back(homogeneous_medium("ink", RGB(1.0), RGB(0.0)));
    add_bounded_shape(absorbing, sphere_shape(Vec3(0.0), 1.0), 0);
    const std::vector<std::string> names = compared_by_default(absorbing);
    EXPECT_EQ(std::count(names.begin(), names.end(), "mc-diffusion"), 0);
    EXPECT_EQ(std::count(names.begin(), names.end(), "mc-similarity"), 0);
    EXPECT_EQ(std::count(names.begin(), names.end(), "volpath"), 1);
}

// NAME+denoise is a curve of its own: the same integrator's images denoised, each budget's
// denoised EXR written with its denoiser in the header, and its time counting the denoiser's.
TEST(CliCompare, DenoisedVariantsAreCurvesOfTheirOwn) {
    const TinyCompare c = compare_tiny("compare_denoised",
                                       "--integrators volpath,volpath+denoise --budgets 0.05,0.1 "
                                       "--reference-budget 0.4 --width 24 --height 16");
    ASSERT_EQ(c.result.exit_code, 0) << c.result.output;
    const std::string csv = read_text(c.dir + "/results.csv");
    EXPECT_NE(csv.find("\nvolpath+denoise,0.1,"), std::string::npos) << "the last budget's row\n" << csv;
    const ImageRGB denoised = read_exr(c.dir + "/volpath+denoise_0.1s.exr");
    EXPECT_NE(std::get<std::string>(denoised.metadata.at("pivol:denoiser")).find("NFOR"), std::string::npos);
    EXPECT_FALSE(has_exr_channel(c.dir + "/volpath+denoise_0.1s.exr", "variance.R"))
        << "a denoised image has no variance";
    EXPECT_EQ(compare_tiny("compare_denoised", "--integrators nothing+denoise --budgets 0.05").result.exit_code, 2);
}
