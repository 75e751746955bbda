// The progress display: one bar for a whole progressive run (one end of line, however many
// passes), plain lines when it is not drawn on a terminal, the share of the time budget as
// the progress of a budgeted run, and nothing when disabled.
#include "core/render/progress.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <thread>

using namespace pivol;

namespace {

// Runs `passes` passes of `tiles` tiles through a Progress writing to a temporary file and
// returns what it wrote.
std::string drawn(ProgressStyle style, const ProgressGoal& goal, int passes, double line_seconds,
                  double seconds_per_tile = 0.0) {
    std::FILE* f = std::tmpfile();
    {
        Progress p(goal, style, f, line_seconds);
        int spp = goal.spp_from;
        for (int pass = 0; pass < passes; ++pass, ++spp) {
            p.begin_pass(spp, spp + 1);
            for (int t = 0; t < goal.tiles; ++t) {
                std::this_thread::sleep_for(std::chrono::duration<double>(seconds_per_tile));
                p.tile_done();
            }
        }
        p.finish(spp);
    }
    std::rewind(f);
    std::string out;
    for (int c; (c = std::fgetc(f)) != EOF;) out += char(c);
    std::fclose(f);
    return out;
}

}  // namespace

TEST(Progress, OneBarForAllPasses) {
    const std::string out = drawn(ProgressStyle::bar, {4, 0, 8, 0.0}, 8, 0.0, 0.03);
    EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
    EXPECT_GT(std::count(out.begin(), out.end(), '\r'), 2) << out;
    const std::string last = out.substr(out.rfind('\r'));
    EXPECT_NE(last.find("100.0%"), std::string::npos) << last;
    EXPECT_NE(last.find("8/8 spp"), std::string::npos) << last;
}

TEST(Progress, PlainLinesOffATerminal) {
    const std::string out = drawn(ProgressStyle::lines, {2, 0, 4, 0.0}, 4, 0.0);
    EXPECT_EQ(out.find('\r'), std::string::npos) << out;
    EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 8) << out;  // interval 0: every tile
    EXPECT_NE(out.find("progress: 50%, 2/4 spp"), std::string::npos) << out;
    // At the usual interval a short run prints nothing at all.
    EXPECT_EQ(drawn(ProgressStyle::lines, {2, 0, 4, 0.0}, 4, Progress::k_line_seconds), "");
}

TEST(Progress, ABudgetedRunMeasuresTheTimeSpent) {
    // 1 tile per pass, 0.05 s each, 4 passes of a 0.4 s budget: half of it spent.
    const std::string out = drawn(ProgressStyle::lines, {1, 0, 1 << 24, 0.4}, 4, 0.0, 0.05);
    const std::string last = out.substr(out.rfind("progress:"));
    EXPECT_NE(last.find(", 4 spp"), std::string::npos) << last;
    EXPECT_NE(last.find("of 0.4 s"), std::string::npos) << last;
    const double percent = std::stod(last.substr(10));
    EXPECT_GE(percent, 45.0) << last;
    EXPECT_LE(percent, 90.0) << last;  // generous: a loaded machine sleeps longer
}

TEST(Progress, ResumedRunsCountFromWhereTheyStood) {
    const std::string out = drawn(ProgressStyle::lines, {1, 6, 8, 0.0}, 1, 0.0);
    EXPECT_NE(out.find("progress: 50%, 7/8 spp"), std::string::npos) << out;
}

TEST(Progress, NothingWhenDisabled) { EXPECT_EQ(drawn(ProgressStyle::none, {4, 0, 8, 0.0}, 8, 0.0), ""); }
