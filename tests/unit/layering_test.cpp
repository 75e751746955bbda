// The architecture of docs/architecture.md, enforced: each folder includes only itself and the layers
// below it (core/base <- core/image <- core/media <- core/scene <- core/render <- accel <-
// integrators <- apps), so that, for example, no medium learns about scenes or integrators.
// Inside integrators/ the sub-folders are layers too, in the order of k_integrator_layers: a loop
// between two of them (pi-wkb and the diffusion family once included each other) breaks it.
// And what a thread owns is in the arguments: no hidden per-thread buffers in accel/ or
// integrators/ (core/base/scratch.h). And only the scene loader knows which kinds of light and
// of opaque surface there are.
#include <gtest/gtest.h>

#include <algorithm>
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
    {"core/denoise", {"core/base", "core/denoise"}},
    {"core/media", {"core/base", "core/image", "core/media"}},
    {"core/scene", {"core/base", "core/image", "core/media", "core/scene"}},
    {"core/render", {"core/base", "core/image", "core/media", "core/scene", "core/render"}},
    {"accel", {"core", "accel"}},
    {"apps", {"core", "accel", "integrators", "apps"}},
};

// integrators/'s own layers, lowest first; each includes core, accel and the layers before it.
// The files directly in integrators/ (volpath, mc-diffusion and mc-raymarch, and the registry)
// come last.
const std::vector<std::string> k_integrator_layers = {
    "integrators/interface",            // the Integrator interface, its parameters, its preparation
    "integrators/path",                 // what paths share: specular chains, environment light, manifold NEE
    "integrators/light_cache",          // optical depth to each light
    "integrators/walk",                 // the unbiased volume walk and where it may end early
    "integrators/multiple_scattering",  // the multiply-scattered phase function, the regime criterion
    "integrators/direct",               // single scattering, which the approximations build on
    "integrators/diffusion",            // the diffusion BSSRDF, its solvers, the diffusion integrator
    "integrators/pi_wkb",               // the path integral (pi-wkb, hybrid)
    "integrators",
};

bool under(const std::string& path, const std::string& folder) { return path.rfind(folder + "/", 0) == 0; }

// The folder a source file sits in, relative to the root.
std::string folder_of(const std::string& file) { return fs::path(file).parent_path().generic_string(); }

// What a folder's files may include: files under any of `trees`, or directly in one of `folders`.
struct Allowed {
    std::vector<std::string> trees;
    std::vector<std::string> folders;
    bool admits(const std::string& target) const {
        for (const std::string& tree : trees)
            if (under(target, tree)) return true;
        return std::find(folders.begin(), folders.end(), folder_of(target)) != folders.end();
    }
};

// What the files of `folder` may include; nothing when it is in no layer.
Allowed allowed_for(const std::string& folder) {
    const auto layer = std::find(k_integrator_layers.begin(), k_integrator_layers.end(), folder);
    if (layer != k_integrator_layers.end()) return {{"core", "accel"}, {k_integrator_layers.begin(), layer + 1}};
    if (under(folder, "integrators")) return {};  // a sub-folder the order does not name
    // The most specific rule: core/media/x.h takes core/media's, apps/mpi/x.h takes apps'.
    const std::vector<std::string>* best = nullptr;
    size_t best_length = 0;
    for (const auto& [rule_folder, trees] : k_allowed)
        if ((folder == rule_folder || under(folder, rule_folder)) && rule_folder.size() > best_length) {
            best = &trees;
            best_length = rule_folder.size();
        }
    if (!best) return {};
    return {*best, {}};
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
            const Allowed allowed = allowed_for(folder_of(file));
            ASSERT_FALSE(allowed.trees.empty()) << file << " is in no layer of the architecture";
            ++files;
            std::ifstream in(entry.path());
            std::string line;
            for (int number = 1; std::getline(in, line); ++number) {
                std::smatch m;
                if (!std::regex_search(line, m, include_line)) continue;
                const std::string target = m[1];
                EXPECT_TRUE(allowed.admits(target))
                    << file << ":" << number << " includes " << target << ", which is not in a layer below it";
            }
        }
    EXPECT_GT(files, 50);
}

// A function-static thread_local buffer is state that no caller can see or give: the scratch that
// the render loop passes beside the SampleStream (core/base/scratch.h) holds them instead.
TEST(Layering, NoThreadLocalBuffersInAccelOrIntegrators) {
    const fs::path root = PIVOL_SOURCE_DIR;
    const std::regex thread_local_use(R"re(^[^/]*\bthread_local\b)re");  // code, not a comment
    int files = 0;
    for (const char* top : {"accel", "integrators"})
        for (const auto& entry : fs::recursive_directory_iterator(root / top)) {
            const std::string ext = entry.path().extension().string();
            if (ext != ".h" && ext != ".cpp") continue;
            ++files;
            std::ifstream in(entry.path());
            std::string line;
            for (int number = 1; std::getline(in, line); ++number)
                EXPECT_FALSE(std::regex_search(line, thread_local_use))
                    << fs::relative(entry.path(), root).generic_string() << ":" << number
                    << " keeps a thread_local; lease it from the Scratch instead";
        }
    EXPECT_GT(files, 30);
}

// A light or an opaque material is one file plus its line in the scene loader
// (docs/architecture.md): nothing else names a kind of light or of opaque surface, so that no
// integrator can treat one apart from the rest.
TEST(Layering, OnlyTheLoaderKnowsTheKindsOfLightAndOpaqueSurface) {
    const fs::path root = PIVOL_SOURCE_DIR;
    const std::regex kind_include(R"re(^\s*#\s*include\s+"core/scene/(lights/|materials/diffuse))re");
    int files = 0;
    for (const char* top : {"core", "accel", "integrators", "apps", "python"})
        for (const auto& entry : fs::recursive_directory_iterator(root / top)) {
            const std::string ext = entry.path().extension().string();
            const std::string name = fs::relative(entry.path(), root).generic_string();
            if ((ext != ".h" && ext != ".cpp") || name == "core/scene/scene_loader.cpp") continue;
            ++files;
            std::ifstream in(entry.path());
            std::string line;
            for (int number = 1; std::getline(in, line); ++number)
                EXPECT_FALSE(std::regex_search(line, kind_include))
                    << name << ":" << number << " includes a kind of light or opaque surface; ask its interface "
                    << "(core/scene/light.h, core/scene/opaque_surface.h) instead";
        }
    EXPECT_GT(files, 100);
}
