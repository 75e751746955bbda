// `render --samples A:B` and `pivol merge`: parts of one image, rendered as separate processes
// and merged in any order, give the image of one run over all their samples, bit for bit; parts
// that do not belong together are refused with exit 2, naming the file and the field.
#include <gtest/gtest.h>

#include "core/image/image_io.h"
#include "tests/unit/cli_harness.h"
#include "tests/unit/test_scenes.h"

using namespace pivol;

namespace {

struct MergeFixture {
    std::string dir = test::temp_path("merge");
    std::string scene = dir + "/scene.json";
    MergeFixture() {
        std::filesystem::create_directories(dir);
        test::write_text(scene, test::tiny_scene(dir + "/unused.exr", R"(, "integrator":{"type":"volpath"})"));
    }
    std::string render(const std::string& name, const std::string& args) const {
        const std::string out = dir + "/" + name + ".exr";
        const test::RunResult r = test::run_pivol("render " + scene + " --no-png -q -o " + out + " " + args);
        EXPECT_EQ(r.exit_code, 0) << r.output;
        return out;
    }
};

}  // namespace

TEST(CliMerge, PartsMergeIntoTheSingleRunImageBitForBit) {
    const MergeFixture f;
    const std::string whole = f.render("whole", "--spp 9");
    const std::string a = f.render("a", "--samples 0:2"), b = f.render("b", "--samples 2:6"),
                      c = f.render("c", "--samples 6:9");
    const std::string merged = f.dir + "/merged.exr";
    const test::RunResult r = test::run_pivol("merge " + c + " " + a + " " + b + " -o " + merged);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const ImageRGB m = read_exr(merged), w = read_exr(whole);
    EXPECT_EQ(m.rgb, w.rgb) << "the merged mean differs from one run's";
    EXPECT_EQ(read_exr(merged, "variance.").rgb, read_exr(whole, "variance.").rgb);
    EXPECT_EQ(std::get<std::string>(m.metadata.at("pivol:samples")), "0:9");
    EXPECT_EQ(std::get<int>(m.metadata.at("samplesPerPixel")), 9);
    // A merge keeps its state: merging it with a further part works like merging the parts.
    const std::string d = f.render("d", "--samples 9:11"), whole11 = f.render("whole11", "--spp 11");
    ASSERT_EQ(test::run_pivol("merge " + merged + " " + d + " -o " + f.dir + "/again.exr").exit_code, 0);
    EXPECT_EQ(read_exr(f.dir + "/again.exr").rgb, read_exr(whole11).rgb);
}

TEST(CliMerge, PartsThatDoNotBelongTogetherAreRefused) {
    const MergeFixture f;
    const std::string a = f.render("a", "--samples 0:2"), b = f.render("b", "--samples 1:3");
    const std::string other_seed = f.render("seed", "--samples 2:4 --seed 5");
    const std::string whole = f.render("whole", "--spp 2");
    const std::string out = f.dir + "/out.exr";
    struct Case {
        std::string parts, output, expected;
    };
    const std::string c = f.render("c", "--samples 2:4");
    for (const Case& k : {Case{a + " " + b, out, b + ": pivol:samples: samples 1:3 overlap"},
                          Case{a + " " + other_seed, out, other_seed + ": pivol:sceneHash"},  // the seed is part of it
                          Case{a + " " + whole, out, whole + ": "},
                          Case{a + " " + f.dir + "/missing.exr", out, "missing.exr: the part does not exist"},
                          Case{a + " " + c, f.dir + "/x.png", "must end in .exr"}}) {
        const test::RunResult r = test::run_pivol("merge " + k.parts + " -o " + k.output);
        EXPECT_EQ(r.exit_code, 2) << k.parts << "\n" << r.output;
        EXPECT_NE(r.output.find(k.expected), std::string::npos) << r.output;
    }
    EXPECT_FALSE(std::filesystem::exists(out)) << "a refused merge wrote its output";
    EXPECT_EQ(test::run_pivol("render " + f.scene + " --samples 3:3").exit_code, 2);
    EXPECT_EQ(test::run_pivol("render " + f.scene + " --samples 0:4 --spp 4").exit_code, 2);
}

// tools/slurm_render.sh end to end, with a stand-in for sbatch that runs each job at once (the
// array's tasks in turn, then the merge): the merged image equals one run's.
TEST(CliMerge, TheSlurmArrayScriptReproducesOneRun) {
    const MergeFixture f;
    const std::string bin = f.dir + "/bin";
    std::filesystem::create_directories(bin);
    test::write_text(bin + "/sbatch", R"(#!/usr/bin/env bash
# sbatch stand-in: runs the job now; --array=A-B runs tasks A..B in turn.
first=0 last=-1
while [ $# -gt 0 ]; do
    case $1 in
        --export=*) IFS=, read -ra kv <<< "${1#--export=}"; for x in "${kv[@]}"; do [ "$x" = ALL ] || export "$x"; done ;;
        --array=*) r=${1#--array=}; first=${r%-*}; last=${r#*-} ;;
        --*) ;;
        *) break ;;
    esac
    shift
done
if [ "$last" -ge 0 ]; then
    for ((i = first; i <= last; i++)); do SLURM_ARRAY_TASK_ID=$i bash "$@" || exit 1; done
else
    bash "$@" > /dev/null || exit 1
fi
echo 4242
)");
    std::filesystem::permissions(bin + "/sbatch", std::filesystem::perms::owner_all);
    const std::string out = f.dir + "/slurm.exr";
    const test::RunResult r =
        test::run_shell("cd " PIVOL_SOURCE_DIR " && PATH=" + bin +
                        ":$PATH PIVOL=" PIVOL_BINARY " tools/slurm_render.sh " + f.scene + " " + out + " 7 3 2>&1");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const std::string whole = f.render("whole", "--spp 7");
    ASSERT_TRUE(std::filesystem::exists(out)) << r.output;
    EXPECT_EQ(read_exr(out).rgb, read_exr(whole).rgb);
    EXPECT_EQ(std::get<std::string>(read_exr(out).metadata.at("pivol:samples")), "0:7");
}
