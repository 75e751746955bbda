// OpenImageIO-backed image reading and writing.
#include "core/image/image_io.h"

#include <OpenImageIO/imageio.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "core/base/atomic_file.h"
#include "core/base/memory_budget.h"

namespace pivol {

namespace fs = std::filesystem;
using namespace OIIO;

namespace {
// A full disk may show only when the file is closed (OpenEXR writes its last chunks then), so
// close() is checked too; on any failure the temporary goes and the target stays as it was.
void write_atomically(const std::string& path, const ImageSpec& spec, const void* data, TypeDesc type) {
    const std::string tmp = temporary_path_beside(path);
    auto out = ImageOutput::create(path);
    if (!out) throw std::runtime_error("cannot write \"" + path + "\": " + OIIO::geterror());
    const bool written = out->open(tmp, spec) && out->write_image(type, data);
    const bool closed = out->close();
    if (!written || !closed) {
        const std::string err = out->geterror();
        std::error_code ec;
        fs::remove(tmp, ec);
        throw std::runtime_error("cannot write \"" + path + "\": " + (err.empty() ? "the write failed" : err));
    }
    replace_with_temporary(tmp, path);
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
    const int nch = int(layers.size() * 3 + raw.size());
    ImageSpec spec(width, height, nch, TypeDesc::FLOAT);
    spec.channelnames.clear();
    for (const auto& layer : layers)
        for (const char* c : {"R", "G", "B"}) spec.channelnames.push_back(layer.prefix + c);
    for (const RawChannel& r : raw) spec.channelnames.push_back(r.name);
    if (!raw.empty()) {
        spec.channelformats.assign(layers.size() * 3, TypeDesc::FLOAT);
        spec.channelformats.resize(nch, TypeDesc::UINT32);
    }
    spec.attribute("compression", "zip");
    for (const auto& [key, value] : metadata) {
        if (const auto* s = std::get_if<std::string>(&value))
            spec.attribute(key, *s);
        else if (const auto* i = std::get_if<int>(&value))
            spec.attribute(key, *i);
        else
            spec.attribute(key, std::get<float>(value));
    }
    // Every channel is 4 bytes, so the native pixel data is an array of 32-bit words with the
    // floats copied in bit for bit.
    std::vector<uint32_t> words(size_t(width) * height * nch);
    for (size_t px = 0; px < size_t(width) * height; ++px) {
        uint32_t* out = &words[px * nch];
        for (size_t l = 0; l < layers.size(); ++l)
            std::memcpy(out + l * 3, &(*layers[l].rgb)[px * 3], 3 * sizeof(float));
        for (size_t r = 0; r < raw.size(); ++r) out[layers.size() * 3 + r] = raw[r].words[px];
    }
    write_atomically(path, spec, words.data(), raw.empty() ? TypeDesc::FLOAT : TypeDesc::UNKNOWN);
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
    const std::vector<float> display = srgb_preview(rgb, exposure);
    std::vector<unsigned char> bytes(rgb.size());
    for (size_t i = 0; i < rgb.size(); ++i) bytes[i] = (unsigned char)std::lround(255.0f * display[i]);
    ImageSpec spec(width, height, 3, TypeDesc::UINT8);
    write_atomically(path, spec, bytes.data(), TypeDesc::UINT8);
}

ImageRGB read_exr(const std::string& path, const std::string& layer) {
    auto in = ImageInput::open(path);
    if (!in) throw std::runtime_error("cannot read \"" + path + "\": " + OIIO::geterror());
    const ImageSpec& spec = in->spec();
    ImageRGB img;
    img.width = spec.width;
    img.height = spec.height;
    std::vector<float> all(size_t(spec.width) * spec.height * spec.nchannels);
    if (!in->read_image(0, 0, 0, spec.nchannels, TypeDesc::FLOAT, all.data()))
        throw std::runtime_error("cannot read \"" + path + "\": " + in->geterror());
    int ch[3];
    const char* names[3] = {"R", "G", "B"};
    for (int c = 0; c < 3; ++c) {
        ch[c] = spec.channelindex(layer + names[c]);
        if (ch[c] < 0) throw std::runtime_error("\"" + path + "\" has no channel " + layer + names[c]);
    }
    img.stored_type = spec.channelformat(ch[0]).c_str();
    img.stored_as_float = spec.channelformat(ch[0]).is_floating_point();
    img.rgb.resize(size_t(spec.width) * spec.height * 3);
    for (size_t px = 0; px < size_t(spec.width) * spec.height; ++px)
        for (int c = 0; c < 3; ++c) img.rgb[px * 3 + c] = all[px * spec.nchannels + ch[c]];
    for (const ParamValue& p : spec.extra_attribs) {
        if (p.type() == TypeDesc::STRING)
            img.metadata[p.name().string()] = std::string(p.get_string());
        else if (p.type() == TypeDesc::INT)
            img.metadata[p.name().string()] = p.get_int();
        else if (p.type() == TypeDesc::FLOAT)
            img.metadata[p.name().string()] = p.get_float();
    }
    in->close();
    return img;
}

ImageTexels read_image_texels(const std::string& path) {
    auto in = ImageInput::open(path);
    if (!in) throw std::runtime_error(OIIO::geterror());
    const ImageSpec& spec = in->spec();
    ImageTexels img;
    img.width = spec.width;
    img.height = spec.height;
    img.channels = spec.nchannels;
    img.channel_names = spec.channelnames;
    img.stored_type = spec.format.c_str();
    img.stored_as_float = spec.format.is_floating_point();
    // A damaged header may claim any size: refuse what does not fit before allocating it.
    const uint64_t count = uint64_t(spec.width) * uint64_t(spec.height) * uint64_t(spec.nchannels);
    if (const auto why = memory_shortfall(count * sizeof(float)))
        throw std::runtime_error("the image of " + std::to_string(spec.width) + " x " + std::to_string(spec.height) +
                                 " texels " + *why);
    img.values.resize(count);
    if (!in->read_image(0, 0, 0, spec.nchannels, TypeDesc::FLOAT, img.values.data()))
        throw std::runtime_error(in->geterror());
    in->close();
    return img;
}

bool has_exr_channel(const std::string& path, const std::string& name) {
    auto in = ImageInput::open(path);
    return in && in->spec().channelindex(name) >= 0;
}

std::vector<RawChannel> read_exr_raw_channels(const std::string& path, const std::vector<std::string>& names) {
    auto in = ImageInput::open(path);
    if (!in) throw std::runtime_error("cannot read \"" + path + "\": " + OIIO::geterror());
    const ImageSpec& spec = in->spec();
    std::vector<RawChannel> out;
    for (const std::string& name : names) {
        // OpenEXR stores channels sorted by name, so each is looked up and read on its own.
        const int c = spec.channelindex(name);
        if (c < 0 || spec.channelformat(c) != TypeDesc::UINT32)
            throw std::runtime_error("\"" + path + "\" has no uint channel " + name);
        RawChannel r{name, std::vector<uint32_t>(size_t(spec.width) * spec.height)};
        if (!in->read_image(0, 0, c, c + 1, TypeDesc::UINT32, r.words.data()))
            throw std::runtime_error("cannot read \"" + path + "\": " + in->geterror());
        out.push_back(std::move(r));
    }
    return out;
}

}  // namespace pivol
