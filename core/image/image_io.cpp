// What every format shares: atomic writes, the choice of reader by a file's first bytes, the
// sRGB preview; the formats themselves are in exr_file.cpp, png_file.cpp and the OpenImageIO
// module.
#include "core/image/image_io.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <stdexcept>

#include "core/base/atomic_file.h"
#include "core/base/input_file.h"
#include "core/image/exr_file.h"
#include "core/image/oiio_module.h"
#include "core/image/png_file.h"

namespace pivol {

std::string metadata_text(const ImageMetadata& meta, const std::string& key) {
    const auto it = meta.find(key);
    if (it == meta.end()) return "";
    if (const auto* s = std::get_if<std::string>(&it->second)) return *s;
    if (const auto* i = std::get_if<int>(&it->second)) return std::to_string(*i);
    return std::to_string(std::get<float>(it->second));
}

namespace fs = std::filesystem;

namespace {

// `write(temporary)` makes the file; on any failure the temporary goes and the target stays
// as it was.
template <typename Write>
void write_atomically(const std::string& path, Write&& write) {
    const std::string tmp = temporary_path_beside(path);
    try {
        write(tmp);
    } catch (const std::exception& e) {
        std::error_code ec;
        fs::remove(tmp, ec);
        throw std::runtime_error("cannot write \"" + path + "\": " + e.what());
    }
    replace_with_temporary(tmp, path);
}

enum class FileFormat { exr, png, other };

FileFormat format_of(const std::string& path) {
    static constexpr unsigned char k_exr[] = {0x76, 0x2f, 0x31, 0x01};
    static constexpr unsigned char k_png[] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    unsigned char head[8] = {};
    std::ifstream file(path, std::ios::binary);
    if (!file) throw std::runtime_error("cannot read \"" + path + "\": " + std::strerror(errno));
    file.read(reinterpret_cast<char*>(head), sizeof head);
    if (std::memcmp(head, k_exr, sizeof k_exr) == 0) return FileFormat::exr;
    if (std::memcmp(head, k_png, sizeof k_png) == 0) return FileFormat::png;
    return FileFormat::other;
}

float srgb_encode(float v) {
    v = std::clamp(v, 0.0f, 1.0f);
    return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
}

}  // namespace

std::string image_extension(const std::string& path) {
    std::string ext = fs::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return ext;
}

void prepare_output_file(const std::string& path) {
    const fs::path p = fs::absolute(path);
    if (fs::is_directory(p)) throw std::runtime_error("output \"" + path + "\" is a folder");
    // Renaming over a device or a FIFO would replace it (as root, /dev/full itself).
    if (fs::exists(p) && !fs::is_regular_file(p))
        throw std::runtime_error("output \"" + path + "\" is not a regular file (a device, FIFO or socket)");
    const fs::path dir = p.parent_path();
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (!fs::is_directory(dir))
        throw std::runtime_error("cannot create the output folder \"" + dir.string() + "\": " + ec.message());
    if (access(dir.c_str(), W_OK) != 0)
        throw std::runtime_error("output folder \"" + dir.string() + "\" is not writable");
}

void write_exr(const std::string& path, int width, int height, const std::vector<ImageLayer>& layers,
               const ImageMetadata& metadata, const std::vector<RawChannel>& raw) {
    write_atomically(path, [&](const std::string& tmp) { write_exr_file(tmp, width, height, layers, metadata, raw); });
}

std::vector<float> srgb_preview(const std::vector<float>& rgb, double exposure) {
    const float scale = float(std::exp2(exposure));
    std::vector<float> out(rgb.size());
    for (size_t i = 0; i < rgb.size(); ++i) out[i] = srgb_encode(rgb[i] * scale);
    return out;
}

double auto_exposure(const std::vector<float>& rgb) {
    std::vector<float> lit;
    for (float v : rgb)
        if (v > 0.0f) lit.push_back(v);
    if (lit.empty()) return 0.0;
    const size_t k = size_t(0.99 * double(lit.size() - 1));
    std::nth_element(lit.begin(), lit.begin() + k, lit.end());
    return -std::log2(double(lit[k]));
}

void write_png(const std::string& path, int width, int height, const std::vector<float>& rgb, double exposure) {
    write_display_png(path, width, height, srgb_preview(rgb, exposure));
}

void write_display_png(const std::string& path, int width, int height, const std::vector<float>& display) {
    std::vector<unsigned char> bytes(display.size());
    for (size_t i = 0; i < display.size(); ++i)
        bytes[i] = (unsigned char)std::lround(255.0f * std::clamp(display[i], 0.0f, 1.0f));
    write_atomically(path, [&](const std::string& tmp) { write_png_file(tmp, width, height, bytes); });
}

ImageRGB read_exr(const std::string& path, const std::string& layer) {
    if (format_of(path) == FileFormat::exr) return read_exr_rgb(path, layer);
    ImageTexels texels;
    try {
        texels = read_image_texels(path);
    } catch (const std::runtime_error& e) {
        throw std::runtime_error("cannot read \"" + path + "\": " + e.what());
    }
    int channel[3];
    for (int c = 0; c < 3; ++c) {
        const std::string name = layer + "RGB"[c];
        const auto it = std::find(texels.channel_names.begin(), texels.channel_names.end(), name);
        if (it == texels.channel_names.end()) throw std::runtime_error("\"" + path + "\" has no channel " + name);
        channel[c] = int(it - texels.channel_names.begin());
    }
    ImageRGB img{texels.width, texels.height, {}, {}, texels.stored_type, texels.stored_as_float};
    img.rgb.resize(size_t(texels.width) * texels.height * 3);
    for (size_t px = 0; px < size_t(texels.width) * texels.height; ++px)
        for (int c = 0; c < 3; ++c) img.rgb[px * 3 + c] = texels.values[px * texels.channels + channel[c]];
    return img;
}

// The texel's R, G, B channels in the file: by name where the file names them, else the first
// three; a single channel is grey.
std::vector<int> rgb_channel_indices(const ImageTexels& img) {
    if (img.channels == 1) return {0, 0, 0};
    std::vector<int> channels;
    for (const char* name : {"R", "G", "B"}) {
        const auto it = std::find(img.channel_names.begin(), img.channel_names.end(), name);
        channels.push_back(it == img.channel_names.end() ? -1 : int(it - img.channel_names.begin()));
    }
    if (std::count(channels.begin(), channels.end(), -1) > 0) return {0, 1, 2};
    return channels;
}

ImageTexels read_input_image(const std::string& path, const std::function<void(const std::string&)>& fail) {
    if (const auto problem = input_file_problem(path)) fail(*problem);
    try {
        return read_image_texels(path);
    } catch (const std::runtime_error& e) {
        fail(std::string("cannot be read as an image: ") + e.what());
    }
    throw std::logic_error("read_input_image: fail() returned");
}

ImageTexels read_image_texels(const std::string& path) {
    switch (format_of(path)) {
        case FileFormat::exr:
            return read_exr_texels(path);
        case FileFormat::png:
            return read_png_texels(path);
        default:
            return read_texels_with_oiio(path);
    }
}

}  // namespace pivol
