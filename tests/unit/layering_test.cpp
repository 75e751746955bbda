// The architecture of the README, enforced: each folder includes only itself and the layers
// below it (core/base <- core/image, core/media <- core/scene <- core/render <- accel <-
// integrators <- apps), so that, for example, no medium learns about scenes or integrators.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

// Folder -> the folders its files may include from (besides system and third-party headers).
const std::map<std::string, std::vector<std::string>> k_allowed = {
    {"core/base", {"core/base"}},
    {"core/image", {"core/base", "core/image"}},
    {"core/media", {"core/base", "core/media"}},
    {"core/scene", {"core/base", "core/image", "core/media", "core/scene"}},
    {"core/render", {"core/base", "core/image", "core/media", "core/scene", "core/render"}},
    {"accel", {"core", "accel"}},
    {"integrators", {"core", "accel", "integrators"}},
    {"apps", {"core", "accel", "integrators", "apps"}},
};

bool under(const std::string& path, const std::string& folder) { return path.rfind(folder + "/", 0) == 0; }

// The most specific rule for a file: core/media/x.h takes core/media's, integrators/pi_wkb/x.h
// takes integrators'.
const std::vector<std::string>* rule_for(const std::string& file) {
    const std::vector<std::string>* best = nullptr;
    size_t best_length = 0;
    for (const auto& [folder, allowed] : k_allowed)
        if (under(file, folder) && folder.size() > best_length) {
            best = &allowed;
            best_length = folder.size();
        }
    return best;
}

}  // namespace

TEST(Layering, EveryFolderIncludesOnlyTheLayersBelowIt) {
    const fs::path root = PIVOL_SOURCE_DIR;
    const std::regex include_line(R"re(^\s*#\s*include\s+"([^"]+)")re");
    int files = 0;
    for (const char* top : {"core", "accel", "integrators", "apps"})
        for (const auto& entry : fs::recursive_directory_iterator(root / top)) {
            const std::string ext = entry.path().extension().string();
            if (ext != ".h" && ext != ".cpp") continue;
            const std::string file = fs::relative(entry.path(), root).generic_string();
            const std::vector<std::string>* allowed = rule_for(file);
            ASSERT_NE(allowed, nullptr) << file << " is in no layer of the architecture";
            ++files;
            std::ifstream in(entry.path());
            std::string line;
            for (int number = 1; std::getline(in, line); ++number) {
                std::smatch m;
                if (!std::regex_search(line, m, include_line)) continue;
                const std::string target = m[1];
                bool ok = false;
                for (const std::string& folder : *allowed) ok = ok || under(target, folder);
                EXPECT_TRUE(ok) << file << ":" << number << " includes " << target
                                << ", which is not in a layer below it";
            }
        }
    EXPECT_GT(files, 50);
}
