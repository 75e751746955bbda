// Locating and loading libpivol_oiio.so, and reading images through it.
#include "core/image/oiio_module.h"

#include <dlfcn.h>

#include <filesystem>
#include <memory>
#include <stdexcept>

#include "core/image/image_budget.h"

namespace pivol {

namespace {

constexpr const char* k_module_name = "libpivol_oiio.so";

// CMake builds the module into the executables' folder (build/bin), so pivol and the tests
// find it wherever the tree is.
std::string module_path() {
    std::error_code ec;
    const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    return (exe.parent_path() / k_module_name).string();
}

const PivolOiioApi* load_module(const std::string& path, std::string& why) {
    // Never unloaded: OpenImageIO keeps threads and caches for the process's lifetime.
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
        why = dlerror();
        return nullptr;
    }
    const auto entry = reinterpret_cast<const PivolOiioApi* (*)()>(dlsym(handle, "pivol_oiio_api"));
    const PivolOiioApi* api = entry ? entry() : nullptr;
    if (!api || api->abi_version != PIVOL_OIIO_ABI_VERSION) {
        why =
            "not a module of this pivol (no pivol_oiio_api of version " + std::to_string(PIVOL_OIIO_ABI_VERSION) + ")";
        return nullptr;
    }
    return api;
}

}  // namespace

const PivolOiioApi& oiio_module(const std::string& purpose) {
    static const std::string path = module_path();
    static std::string why;
    static const PivolOiioApi* const api = load_module(path, why);
    if (!api)
        throw std::runtime_error(purpose + " needs OpenImageIO, through pivol's module " + path +
                                 ", which cannot be loaded: " + why);
    return *api;
}

ImageTexels read_texels_with_oiio(const std::string& path) {
    const PivolOiioApi& oiio = oiio_module("reading \"" + path + "\" (not an EXR or PNG)");
    PivolOiioImageInfo info{};
    const std::unique_ptr<PivolOiioImage, void (*)(PivolOiioImage*)> image(oiio.open_image(path.c_str(), &info),
                                                                           oiio.close_image);
    if (!image) throw std::runtime_error(oiio.last_error());
    ImageTexels img{info.width, info.height, info.channels, {}, info.stored_type, info.is_float != 0, {}};
    for (int c = 0; c < info.channels; ++c) img.channel_names.push_back(oiio.channel_name(image.get(), c));
    check_image_fits(uint64_t(info.width), uint64_t(info.height), uint64_t(info.channels) * sizeof(float));
    img.values.resize(uint64_t(info.width) * uint64_t(info.height) * uint64_t(info.channels));
    if (!oiio.read_pixels(image.get(), img.values.data())) throw std::runtime_error(oiio.last_error());
    return img;
}

}  // namespace pivol
