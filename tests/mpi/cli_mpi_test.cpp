// `mpiexec -n N pivol render`: the image of any number of ranks is the single process's, bit
// for bit (one pass, progressive passes, a --samples part, feature buffers); an interrupted job keeps its whole
// state in OUT.partial.exr and resumes under another rank count to the uninterrupted image; a
// rank that cannot load its scene, or dies, ends the job with nothing written; compare shares
// its reference render. Registered only where pivol is built with MPI and mpiexec exists
// (tests/CMakeLists.txt).
#include <gtest/gtest.h>

#include <filesystem>

#include "apps/film_state.h"
#include "core/image/image_io.h"
#include "tests/unit/cli_harness.h"
#include "tests/unit/test_scenes.h"

using namespace pivol;
using namespace pivol::test;
namespace fs = std::filesystem;

namespace {

const std::string k_mpiexec = PIVOL_MPIEXEC;

RunResult run_mpi(int ranks, const std::string& args) {
    return run_shell(k_mpiexec + " -n " + std::to_string(ranks) + " " + PIVOL_BINARY + " " + args + " 2>&1");
}

size_t occurrences(const std::string& text, const std::string& word) {
    size_t n = 0;
    for (size_t at = text.find(word); at != std::string::npos; at = text.find(word, at + 1)) ++n;
    return n;
}

// The mean and the variance of the mean, pixel for pixel (the headers differ: times, threads).
void expect_same_image(const std::string& image, const std::string& reference) {
    EXPECT_EQ(read_exr(image).rgb, read_exr(reference).rgb) << image << " differs from " << reference;
    EXPECT_EQ(read_exr(image, "variance.").rgb, read_exr(reference, "variance.").rgb) << image;
}

struct MpiFixture {
    std::string dir = temp_path("mpi");
    std::string scene = dir + "/scene.json";
    // 40x24 in 8-pixel tiles: 15 tiles, enough to be shared by three ranks.
    std::string size = " -D film/width=40 -D film/height=24 --tile-size 8 --no-png";
    MpiFixture() {
        fs::create_directories(dir);
        write_text(scene, tiny_scene(dir + "/unused.exr", R"(, "integrator":{"type":"volpath"})"));
    }
    std::string out(const std::string& name) const { return dir + "/" + name + ".exr"; }
    std::string single(const std::string& name, const std::string& args) const {
        const RunResult r = run_pivol("render " + scene + size + " -q -o " + out(name) + " " + args);
        EXPECT_EQ(r.exit_code, 0) << r.output;
        return out(name);
    }
};

// A job (rendering with --snapshots 0.001) in the background, signalled by `signal` (shell
// commands; $job is mpiexec's process id) a second after its first pass is done: once its
// snapshot exists, every rank is rendering, however slowly a loaded machine started them.
RunResult run_interrupted(const std::string& job, const std::string& snapshot, const std::string& signal,
                          const std::string& log) {
    fs::remove(snapshot);
    return run_shell(job + " > " + log + " 2>&1 & job=$!; for i in $(seq 600); do [ -e " + snapshot +
                     " ] && break; sleep 0.1; done; sleep 1; " + signal + "; wait $job");
}

}  // namespace

TEST(CliMpi, AnyNumberOfRanksRendersTheSingleProcessImageBitForBit) {
    const MpiFixture f;
    const std::string whole = f.single("whole", "--spp 7");
    for (int ranks : {2, 3}) {
        const std::string name = "ranks" + std::to_string(ranks);
        const RunResult r = run_mpi(ranks, "render " + f.scene + f.size + " --spp 7 -o " + f.out(name));
        ASSERT_EQ(r.exit_code, 0) << r.output;
        expect_same_image(f.out(name), whole);
        // Rank 0 alone prints and writes; its statistics say how the work was shared.
        EXPECT_EQ(occurrences(r.output, "wrote "), 1u) << r.output;
        EXPECT_EQ(occurrences(r.output, "Render: "), 1u) << r.output;
        EXPECT_NE(r.output.find("MPI: " + std::to_string(ranks) + " ranks"), std::string::npos) << r.output;
        EXPECT_NE(r.output.find(" 6720 samples taken"), std::string::npos) << "40x24x7 over all ranks\n" << r.output;
    }
    // Progressive passes (1, 1, 2, 3 spp), each handed out anew from every pixel's next index.
    ASSERT_EQ(
        run_mpi(3, "render " + f.scene + f.size + " -q --time-budget 1000 --spp 7 -o " + f.out("passes")).exit_code, 0);
    expect_same_image(f.out("passes"), whole);
    // A --samples part rendered by 2 ranks holds the very state a single process's does (every
    // sum, error term and count: the images above, floats, would not show a lost error term),
    // and merges with a part rendered alone into the whole image.
    ASSERT_EQ(run_mpi(2, "render " + f.scene + f.size + " -q --samples 3:7 -o " + f.out("part2")).exit_code, 0);
    EXPECT_TRUE(read_film_state(f.out("part2")).film == read_film_state(f.single("alone2", "--samples 3:7")).film);
    const std::string part1 = f.single("part1", "--samples 0:3");
    ASSERT_EQ(run_pivol("merge " + part1 + " " + f.out("part2") + " -o " + f.out("merged")).exit_code, 0);
    expect_same_image(f.out("merged"), whole);
}

// The feature buffers travel with the pixels: a part rendered by 3 ranks with --aovs holds the
// single process's film state, feature sums included (Film's == compares them).
TEST(CliMpi, FeatureBuffersAreTheSingleProcessesBitForBit) {
    const MpiFixture f;
    ASSERT_EQ(run_mpi(3, "render " + f.scene + f.size + " -q --aovs --samples 0:5 -o " + f.out("aovs3")).exit_code, 0);
    const StoredFilm ranks = read_film_state(f.out("aovs3")),
                     alone = read_film_state(f.single("aovs1", "--aovs --samples 0:5"));
    ASSERT_TRUE(ranks.film.has_features());
    EXPECT_TRUE(ranks.film == alone.film);
}

TEST(CliMpi, TheVdbCloudRendersAlikeOnThreeRanksOfOneThread) {
    const std::string dir = temp_path("mpi_cloud"), scene = std::string(PIVOL_SOURCE_DIR) + "/scenes/cloud_vdb.json";
    fs::create_directories(dir);
    const std::string args = "render " + scene + " --width 48 --height 36 --spp 2 --no-png -q -o ";
    ASSERT_EQ(run_pivol(args + dir + "/one.exr").exit_code, 0);
    const RunResult r = run_mpi(3, args + dir + "/three.exr --threads 1");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    expect_same_image(dir + "/three.exr", dir + "/one.exr");
}

// mpiexec hands a SIGINT it gets to every rank. Its own exit status then is MPICH's: hydra
// 4.0.2 returns 0 or 130 at random, even for a ten-line C program whose ranks all exit with 130,
// so the exit code is checked where the signal reaches a rank directly.
TEST(CliMpi, AnInterruptedJobResumesOnAnotherRankCountToTheUninterruptedImage) {
    const MpiFixture f;
    const std::string exr = f.out("interrupted"), partial = f.dir + "/interrupted.partial.exr";
    const std::string snapshot = f.dir + "/interrupted_0.001s.exr", log = f.dir + "/job.log";
    write_text(exr, "precious");
    const std::string render = "render " + f.scene + f.size + " -o " + exr;
    auto job = [&](int ranks) {
        return k_mpiexec + " -n " + std::to_string(ranks) + " " + PIVOL_BINARY + " " + render +
               " --time-budget 1000 --snapshots 0.001 -q";
    };
    run_interrupted(job(2), snapshot, "kill -INT $job", log);
    EXPECT_NE(read_text(log).find("interrupted after"), std::string::npos) << read_text(log);
    EXPECT_EQ(read_text(exr), "precious");
    const StoredFilm held = read_film_state(partial);
    EXPECT_GT(held.film.min_taken(), 0u);

    // Resumed on 3 ranks and interrupted again by a signal to rank 2 alone: it sends what it has,
    // rank 0 stops the others, keeps what they had done of their units too, and exits with 130
    // (so mpiexec does).
    const std::string rank2 =
        "for p in $(pgrep -P $(pgrep -P $job)); do tr '\\0' '\\n' < /proc/$p/environ | "
        "grep -qx PMI_RANK=2 && kill -INT $p; done";
    const RunResult second = run_interrupted(job(3) + " --resume " + partial, snapshot, rank2, log);
    ASSERT_EQ(second.exit_code, 130) << read_text(log);
    EXPECT_NE(read_text(log).find("interrupted after"), std::string::npos) << read_text(log);
    const StoredFilm more = read_film_state(partial);
    EXPECT_GT(more.film.min_taken(), held.film.min_taken());
    const std::string target = std::to_string(more.film.max_taken() + 8);

    const RunResult resumed = run_mpi(3, render + " --spp " + target + " --resume " + partial + " -q");
    ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
    expect_same_image(exr, f.single("uninterrupted", "--spp " + target));
    EXPECT_FALSE(fs::exists(partial)) << "the partial image was left behind";
}

TEST(CliMpi, ASceneThatARankCannotLoadEndsTheJobWithNothingWritten) {
    const MpiFixture f;
    const std::string exr = f.out("precious"), bad = f.dir + "/bad.json";
    write_text(exr, "precious");
    write_text(bad, tiny_scene(exr, R"(, "integrator":{"type":"volpth"})"));
    // Every rank fails alike: one message, not one per rank.
    const RunResult all = run_mpi(2, "render " + bad + " -o " + exr);
    EXPECT_EQ(all.exit_code, 2) << all.output;
    EXPECT_EQ(occurrences(all.output, "volpth"), 1u) << all.output;
    // Only rank 1 fails (MPMD: another scene for it): rank 0 names it and the problem.
    const RunResult one = run_shell(k_mpiexec + " -n 1 " + PIVOL_BINARY + " render " + f.scene + " -o " + exr +
                                    " : -n 1 " + PIVOL_BINARY + " render " + bad + " -o " + exr + " 2>&1");
    EXPECT_EQ(one.exit_code, 2) << one.output;
    EXPECT_NE(one.output.find("on rank 1 of 2: error: " + bad), std::string::npos) << one.output;
    EXPECT_EQ(read_text(exr), "precious");
    EXPECT_FALSE(fs::exists(f.dir + "/precious.partial.exr"));
}

TEST(CliMpi, ARankThatDiesMidRenderEndsTheJobWithNothingWritten) {
    const MpiFixture f;
    const std::string exr = f.out("precious"), pid = f.dir + "/rank1.pid";
    write_text(exr, "precious");
    const std::string render = std::string(PIVOL_BINARY) + " render " + f.scene + f.size +
                               " --time-budget 1000 --snapshots 0.001 -q -o " + exr;
    // Rank 1 records its process id, then becomes pivol; a second into the render it is killed.
    const RunResult r =
        run_interrupted(k_mpiexec + " -n 1 " + render + " : -n 1 sh -c 'echo $$ > " + pid + "; exec " + render + "'",
                        f.dir + "/precious_0.001s.exr", "kill -9 $(cat " + pid + ")", f.dir + "/job.log");
    EXPECT_NE(r.exit_code, 0) << read_text(f.dir + "/job.log");
    EXPECT_EQ(read_text(exr), "precious");
    EXPECT_FALSE(fs::exists(f.dir + "/precious.partial.exr"));
}

// compare's reference is rendered by every rank; it is a whole number of passes, so one process
// replays it bit for bit with --spp set to the spp it reached. A cached one is reused by all.
TEST(CliMpi, CompareSharesItsReferenceRenderAmongTheRanks) {
    const MpiFixture f;
    const std::string out = f.dir + "/compare", size = " -D film/width=40 -D film/height=24";
    const std::string compare =
        "compare " + f.scene + size + " --integrators direct --budgets 0.2 --reference-budget 1 --out " + out;
    const RunResult r = run_mpi(2, compare);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("compare: reference: MPI: 2 ranks"), std::string::npos) << r.output;
    EXPECT_TRUE(fs::exists(out + "/report.md"));
    std::string reference;
    for (const auto& e : fs::directory_iterator(out))
        if (e.path().filename().string().rfind("reference_", 0) == 0) reference = e.path().string();
    ASSERT_FALSE(reference.empty()) << "no reference in " << out;
    const int spp = std::get<int>(read_exr(reference).metadata.at("samplesPerPixel"));
    const std::string alone = f.dir + "/alone.exr";
    ASSERT_EQ(
        run_pivol("render " + f.scene + size + " --seed 1 --spp " + std::to_string(spp) + " -q --no-png -o " + alone)
            .exit_code,
        0);
    expect_same_image(reference, alone);

    const RunResult again = run_mpi(2, compare);
    ASSERT_EQ(again.exit_code, 0) << again.output;
    EXPECT_NE(again.output.find("reusing the cached reference"), std::string::npos) << again.output;
}
