// Output under failure, end to end: a full disk and a folder that turns read-only while pivol
// renders end with exit 1 and the reason, keep the earlier image and leave no temporary file;
// several processes rendering to one output leave exactly one complete image. The file system
// cases mount a small tmpfs of their own, which needs root (CI runs as root); elsewhere they
// are skipped and say why.
#include <gtest/gtest.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>
#include <vector>

#include "core/image/image_io.h"
#include "tests/unit/cli_harness.h"
#include "tests/unit/test_scenes.h"

using namespace pivol;
namespace fs = std::filesystem;

namespace {

// A tmpfs of `size` mounted on a fresh folder for the test's lifetime.
class SmallFileSystem {
public:
    SmallFileSystem(const std::string& name, const std::string& size) : m_dir(test::temp_path(name)) {
        fs::create_directories(m_dir);
        m_mounted = mount("tmpfs", m_dir.c_str(), "tmpfs", 0, ("size=" + size).c_str()) == 0;
    }
    ~SmallFileSystem() {
        if (m_mounted) umount2(m_dir.c_str(), MNT_DETACH);
    }
    bool mounted() const { return m_mounted; }
    bool make_read_only() { return mount("tmpfs", m_dir.c_str(), "tmpfs", MS_REMOUNT | MS_RDONLY, nullptr) == 0; }
    std::string path(const std::string& name) const { return (fs::path(m_dir) / name).string(); }
    std::vector<std::string> entries() const {
        std::vector<std::string> names;
        for (const auto& e : fs::directory_iterator(m_dir)) names.push_back(e.path().filename().string());
        std::sort(names.begin(), names.end());
        return names;
    }

private:
    std::string m_dir;
    bool m_mounted = false;
};

// The earlier image a failed render must leave as it was.
void write_earlier_image(const std::string& path) {
    const std::vector<float> grey(4 * 4 * 3, 0.5f);
    write_exr(path, 4, 4, {{"", &grey}}, {});
}

}  // namespace

TEST(OutputFailure, FullDiskExitsOneKeepsTheEarlierImageAndLeavesNoTemporary) {
    SmallFileSystem disk("full_disk", "64k");
    if (!disk.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here (needs root)";
    const std::string exr = disk.path("image.exr"), scene = test::temp_path("full_disk.json");
    write_earlier_image(exr);
    const std::string earlier = test::read_text(exr);
    // Noise compresses badly: 256 x 256 pixels of float mean and variance need far more than 64 KiB.
    test::write_text(scene, test::tiny_scene(exr));
    const test::RunResult r = test::run_pivol("render " + scene + " --width 256 --height 256 --spp 1 -q");
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("cannot write \"" + exr + "\""), std::string::npos) << r.output;
    EXPECT_EQ(test::read_text(exr), earlier);
    EXPECT_EQ(disk.entries(), std::vector<std::string>{"image.exr"});
}

TEST(OutputFailure, FolderTurningReadOnlyMidRenderExitsOneAndKeepsTheEarlierImage) {
    SmallFileSystem folder("read_only_later", "16m");
    if (!folder.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here (needs root)";
    const std::string exr = folder.path("image.exr"), scene = test::temp_path("read_only_later.json");
    write_earlier_image(exr);
    const std::string earlier = test::read_text(exr);
    test::write_text(scene, test::tiny_scene(exr));
    // A progressive render of 8 s whose snapshot after 1 s shows that it has started; then the
    // folder becomes read-only, before the final image is written.
    test::RunResult r;
    std::thread render(
        [&] { r = test::run_pivol("render " + scene + " --width 32 --height 24 --snapshots 1,8 -t 1 -q"); });
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (!fs::exists(folder.path("image_1s.exr")) && std::chrono::steady_clock::now() < give_up)
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    EXPECT_TRUE(folder.make_read_only());
    render.join();
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("Read-only file system"), std::string::npos) << r.output;
    EXPECT_EQ(test::read_text(exr), earlier);
    EXPECT_EQ(folder.entries(), (std::vector<std::string>{"image.exr", "image_1s.exr"}));
}

TEST(OutputFailure, ConcurrentRendersToOneOutputLeaveExactlyOneCompleteImage) {
    const std::string dir = test::temp_path("concurrent");
    fs::create_directories(dir);
    const std::string exr = dir + "/image.exr";
    std::vector<pid_t> children;
    for (int seed = 1; seed <= 4; ++seed) {
        const std::string scene = dir + "/scene" + std::to_string(seed) + ".json";
        test::write_text(scene, test::tiny_scene(exr));
        const pid_t pid = fork();
        ASSERT_GE(pid, 0);
        if (pid == 0) {
            const std::string seed_arg = std::to_string(seed);
            execl(PIVOL_BINARY, PIVOL_BINARY, "render", scene.c_str(), "--width", "96", "--height", "64", "--spp", "16",
                  "--seed", seed_arg.c_str(), "-t", "1", "-q", static_cast<char*>(nullptr));
            _exit(127);
        }
        children.push_back(pid);
    }
    for (pid_t pid : children) {
        int status = 0;
        waitpid(pid, &status, 0);
        EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    }
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir))
        if (e.path().extension() == ".exr" || e.path().filename().string().starts_with("."))
            names.push_back(e.path().filename().string());
    EXPECT_EQ(names, std::vector<std::string>{"image.exr"});
    // Complete: it reads back whole, with every pixel of one of the renders.
    const ImageRGB image = read_exr(exr);
    EXPECT_EQ(image.width, 96);
    EXPECT_EQ(image.height, 64);
    const int seed = std::get<int>(image.metadata.at("pivol:seed"));
    EXPECT_GE(seed, 1);
    EXPECT_LE(seed, 4);
    EXPECT_EQ(std::get<int>(image.metadata.at("samplesPerPixel")), 16);
}
