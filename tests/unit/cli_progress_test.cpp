// pivol render's progress end to end: a budgeted, progressive run draws one bar on a terminal
// (through `script`, which gives it one), plain lines every few seconds into a pipe, and
// nothing with -q.
#include <gtest/gtest.h>

#include <regex>
#include <sstream>
#include <vector>

#include "tests/unit/cli_harness.h"
#include "tests/unit/test_scenes.h"

using namespace pivol;
using namespace pivol::test;

namespace {

std::vector<std::string> lines_containing(const std::string& text, const std::string& word) {
    std::istringstream in(text);
    std::vector<std::string> found;
    for (std::string line; std::getline(in, line);)
        if (line.find(word) != std::string::npos) found.push_back(line);
    return found;
}

std::string volpath_scene(const std::string& name) {
    const std::string scene = temp_path(name + ".json");
    write_text(scene, tiny_scene(temp_path(name + ".exr"), R"(,"integrator":{"type":"volpath"})"));
    return scene;
}

}  // namespace

TEST(CliProgress, OneBarForAWholeBudgetedRunOnATerminal) {
    const std::string scene = volpath_scene("bar");
    const RunResult r = run_shell("script -qec \"" + std::string(PIVOL_BINARY) + " render " + scene +
                                  " --time-budget 1.5 -t 2\" /dev/null");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const std::vector<std::string> bars = lines_containing(r.output, "ETA");
    ASSERT_EQ(bars.size(), 1u) << "one bar, not one per pass:\n" << r.output;
    // The bar's last state (the terminal ends the line with \r\n): the whole budget, many spp.
    std::string last = bars[0].substr(0, bars[0].find_last_not_of('\r') + 1);
    last = last.substr(last.rfind('\r') + 1);
    std::smatch spp;
    ASSERT_TRUE(std::regex_search(last, spp, std::regex("100.0%  ([0-9]+) spp  [0-9.]+ s of 1.5 s"))) << last;
    EXPECT_GT(std::stoi(spp[1]), 4) << last;
}

TEST(CliProgress, PlainLinesWhenStderrIsNotATerminal) {
    const std::string scene = volpath_scene("lines");
    const RunResult r = run_pivol("render " + scene + " --time-budget 3.5 -t 2");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_GE(lines_containing(r.output, "progress: ").size(), 1u) << r.output;
    EXPECT_EQ(r.output.find('\r'), std::string::npos) << r.output;
    const RunResult quiet = run_pivol("render " + scene + " --time-budget 3.5 -t 2 -q");
    ASSERT_EQ(quiet.exit_code, 0) << quiet.output;
    EXPECT_EQ(quiet.output.find("progress"), std::string::npos) << quiet.output;
}
