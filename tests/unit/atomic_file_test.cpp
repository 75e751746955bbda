// Temporary-then-rename writes: the whole text lands, nothing is left beside it, and a write
// that cannot complete leaves the target as it was.
#include "core/base/atomic_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/unit/test_scenes.h"

using namespace pivol;
namespace fs = std::filesystem;

namespace {
std::string read_all(const std::string& path) {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

fs::path fresh_folder(const std::string& name) {
    const fs::path dir = test::temp_path("atomic_" + name);
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}
}  // namespace

TEST(AtomicFile, ReplacesTheTargetAndLeavesNothingBeside) {
    const fs::path dir = fresh_folder("replace");
    const std::string target = (dir / "report.md").string();
    write_text_atomically(target, "first\n");
    write_text_atomically(target, "second, longer\n");
    EXPECT_EQ(read_all(target), "second, longer\n");
    int files = 0;
    for (const auto& e : fs::directory_iterator(dir)) {
        ++files;
        EXPECT_EQ(e.path().filename(), "report.md");
    }
    EXPECT_EQ(files, 1);
    const std::string tmp = temporary_path_beside(target);
    EXPECT_EQ(fs::path(tmp).parent_path(), dir);
    EXPECT_EQ(fs::path(tmp).extension(), ".md");  // writers pick the format by extension
    EXPECT_EQ(fs::path(tmp).filename().string()[0], '.');
}

TEST(AtomicFile, AFailedWriteLeavesTheTargetAsItWas) {
    const fs::path dir = fresh_folder("fail");
    // A folder where the file should go: the rename cannot replace it.
    fs::create_directories(dir / "results.csv" / "inside");
    EXPECT_THROW(write_text_atomically((dir / "results.csv").string(), "x"), std::runtime_error);
    EXPECT_TRUE(fs::is_directory(dir / "results.csv" / "inside"));
    int files = 0;
    for (const auto& e : fs::directory_iterator(dir)) files += e.is_regular_file();
    EXPECT_EQ(files, 0);  // the temporary is gone too
    // A folder that does not exist: nothing is written anywhere.
    EXPECT_THROW(write_text_atomically((dir / "missing" / "a.txt").string(), "x"), std::runtime_error);
}
