// EXR reading and writing through OpenEXR's scanline InputFile / OutputFile.
#include "core/image/exr_file.h"

#include <IexBaseExc.h>
#include <ImfChannelList.h>
#include <ImfFloatAttribute.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfIntAttribute.h>
#include <ImfOutputFile.h>
#include <ImfStdIO.h>
#include <ImfStringAttribute.h>
#include <ImfVersion.h>
#include <ImfXdr.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "core/image/image_budget.h"

namespace pivol {

namespace {

struct Extent {
    Imath::Box2i window;
    size_t width, height;
};

Extent extent_of(const Imf::Header& header) {
    const Imath::Box2i w = header.dataWindow();
    return {w, size_t(int64_t(w.max.x) - w.min.x + 1), size_t(int64_t(w.max.y) - w.min.y + 1)};
}

// A damaged header may claim any size, and OpenEXR, as it opens a file, allocates its table of
// chunk offsets from the data window: up to 8 bytes a texel (1 x 1 tiles). So the header alone
// is read first and that much checked against the memory budget; the pixels are checked again,
// for the channels read, before they are allocated.
void check_header_fits(const std::string& path) {
    Imf::StdIFStream in(path.c_str());
    int magic = 0, version = 0;
    Imf::Xdr::read<Imf::StreamIO>(in, magic);
    Imf::Xdr::read<Imf::StreamIO>(in, version);
    if (magic != Imf::MAGIC) throw Iex::InputExc("not an OpenEXR file");
    Imf::Header header;
    header.readFrom(in, version);
    header.sanityCheck(Imf::isTiled(version), Imf::isMultiPart(version));
    const Extent e = extent_of(header);
    check_image_fits(e.width, e.height, 8);
}

// Opens `path` and hands it to `read`; OpenEXR's exceptions become "cannot read ...".
template <typename Read>
auto read_file(const std::string& path, Read&& read) {
    try {
        check_header_fits(path);
        Imf::InputFile file(path.c_str());
        return read(file);
    } catch (const Iex::BaseExc& e) {
        throw std::runtime_error("cannot read \"" + path + "\": " + e.what());
    }
}

const char* type_name(Imf::PixelType type) {
    switch (type) {
        case Imf::HALF:
            return "half";
        case Imf::FLOAT:
            return "float";
        default:
            return "uint";
    }
}

const Imf::Channel& channel_or_throw(const Imf::InputFile& file, const std::string& name, const std::string& path) {
    const Imf::Channel* c = file.header().channels().findChannel(name);
    if (!c) throw std::runtime_error("\"" + path + "\" has no channel " + name);
    // Subsampled (chroma) channels would need resampling, which no pivol input needs.
    if (c->xSampling != 1 || c->ySampling != 1)
        throw std::runtime_error("\"" + path + "\" has a subsampled channel " + name + ", which pivol does not read");
    return *c;
}

// The named channels, converted to float and interleaved in the order given.
std::vector<float> read_floats(Imf::InputFile& file, const std::vector<std::string>& names) {
    const Extent e = extent_of(file.header());
    check_image_fits(e.width, e.height, names.size() * sizeof(float));
    std::vector<float> values(e.width * e.height * names.size());
    const size_t stride = names.size() * sizeof(float);
    Imf::FrameBuffer frame;
    for (size_t c = 0; c < names.size(); ++c)
        frame.insert(names[c], Imf::Slice::Make(Imf::FLOAT, &values[c], e.window, stride));
    file.setFrameBuffer(frame);
    file.readPixels(e.window.min.y, e.window.max.y);
    return values;
}

// OpenEXR's own attributes of those types, which every header has (or which OpenImageIO
// added: "type"): structure, not an image's metadata.
bool is_structural(const std::string& name) {
    return name == "pixelAspectRatio" || name == "screenWindowWidth" || name == "type" || name == "name";
}

// The string, int and float attributes.
ImageMetadata metadata_of(const Imf::Header& header) {
    ImageMetadata metadata;
    for (auto it = header.begin(); it != header.end(); ++it) {
        const std::string name = it.name();
        if (is_structural(name)) continue;
        if (const auto* s = dynamic_cast<const Imf::StringAttribute*>(&it.attribute()))
            metadata[name] = s->value();
        else if (const auto* i = dynamic_cast<const Imf::IntAttribute*>(&it.attribute()))
            metadata[name] = i->value();
        else if (const auto* f = dynamic_cast<const Imf::FloatAttribute*>(&it.attribute()))
            metadata[name] = f->value();
    }
    return metadata;
}

void insert_attribute(Imf::Header& header, const std::string& key, const ImageAttribute& value) {
    if (const auto* s = std::get_if<std::string>(&value))
        header.insert(key, Imf::StringAttribute(*s));
    else if (const auto* i = std::get_if<int>(&value))
        header.insert(key, Imf::IntAttribute(*i));
    else
        header.insert(key, Imf::FloatAttribute(std::get<float>(value)));
}

void write_pixels(const std::string& path, const Imf::Header& header, const Imf::FrameBuffer& frame, int height) {
    std::ofstream file(path, std::ios::binary);
    if (!file) throw std::runtime_error(std::strerror(errno));
    try {
        Imf::StdOFStream stream(file, path.c_str());
        // The destructor writes the table of chunk offsets (and swallows its errors: the
        // stream's state below still shows them).
        Imf::OutputFile out(stream, header);
        out.setFrameBuffer(frame);
        out.writePixels(height);
    } catch (const Iex::BaseExc& e) {
        throw std::runtime_error(e.what());
    }
    // A full disk may show only here, when the last buffered bytes go out.
    file.close();
    if (!file) throw std::runtime_error(std::strerror(errno));
}

}  // namespace

void write_exr_file(const std::string& path, int width, int height, const std::vector<ImageLayer>& layers,
                    const ImageMetadata& metadata, const std::vector<RawChannel>& raw) {
    Imf::Header header(width, height);
    header.compression() = Imf::ZIP_COMPRESSION;
    const Imath::Box2i window = header.dataWindow();
    Imf::FrameBuffer frame;
    for (const ImageLayer& layer : layers) {
        const std::string channels = layer.channels;
        for (size_t c = 0; c < channels.size(); ++c) {
            const std::string name = layer.prefix + channels[c];
            header.channels().insert(name, Imf::Channel(Imf::FLOAT));
            frame.insert(
                name, Imf::Slice::Make(Imf::FLOAT, layer.values->data() + c, window, channels.size() * sizeof(float)));
        }
    }
    for (const RawChannel& r : raw) {
        header.channels().insert(r.name, Imf::Channel(Imf::UINT));
        frame.insert(r.name, Imf::Slice::Make(Imf::UINT, r.words.data(), window));
    }
    for (const auto& [key, value] : metadata) insert_attribute(header, key, value);
    write_pixels(path, header, frame, height);
}

ImageRGB read_exr_rgb(const std::string& path, const std::string& layer) {
    return read_file(path, [&](Imf::InputFile& file) {
        const std::vector<std::string> names{layer + "R", layer + "G", layer + "B"};
        const Imf::PixelType type = channel_or_throw(file, names[0], path).type;
        for (const std::string& name : names) channel_or_throw(file, name, path);
        const Extent e = extent_of(file.header());
        ImageRGB img;
        img.width = int(e.width);
        img.height = int(e.height);
        img.rgb = read_floats(file, names);
        img.metadata = metadata_of(file.header());
        img.stored_type = type_name(type);
        img.stored_as_float = type != Imf::UINT;
        return img;
    });
}

std::vector<float> read_exr_float_channels(const std::string& path, const std::vector<std::string>& names) {
    return read_file(path, [&](Imf::InputFile& file) {
        for (const std::string& name : names) channel_or_throw(file, name, path);
        return read_floats(file, names);
    });
}

ImageTexels read_exr_texels(const std::string& path) {
    return read_file(path, [&](Imf::InputFile& file) {
        std::vector<std::string> names;
        for (auto it = file.header().channels().begin(); it != file.header().channels().end(); ++it)
            names.push_back(it.name());
        const auto rank = [](const std::string& name) {
            const std::vector<std::string> first{"R", "G", "B", "A"};
            return std::find(first.begin(), first.end(), name) - first.begin();
        };
        std::stable_sort(names.begin(), names.end(),
                         [&](const std::string& a, const std::string& b) { return rank(a) < rank(b); });
        if (names.empty()) throw std::runtime_error("\"" + path + "\" has no channels");
        const Imf::PixelType type = channel_or_throw(file, names[0], path).type;
        for (const std::string& name : names) channel_or_throw(file, name, path);
        const Extent e = extent_of(file.header());
        ImageTexels img;
        img.width = int(e.width);
        img.height = int(e.height);
        img.channels = int(names.size());
        img.channel_names = names;
        img.stored_type = type_name(type);
        img.stored_as_float = type != Imf::UINT;
        img.values = read_floats(file, names);
        return img;
    });
}

std::vector<RawChannel> read_exr_raw_channels(const std::string& path, const std::vector<std::string>& names) {
    return read_file(path, [&](Imf::InputFile& file) {
        const Extent e = extent_of(file.header());
        check_image_fits(e.width, e.height, names.size() * sizeof(float));
        std::vector<RawChannel> out;
        Imf::FrameBuffer frame;
        for (const std::string& name : names) {
            const Imf::Channel* c = file.header().channels().findChannel(name);
            if (!c || c->type != Imf::UINT || c->xSampling != 1 || c->ySampling != 1)
                throw std::runtime_error("\"" + path + "\" has no uint channel " + name);
            out.push_back({name, std::vector<uint32_t>(e.width * e.height)});
        }
        for (RawChannel& r : out) frame.insert(r.name, Imf::Slice::Make(Imf::UINT, r.words.data(), e.window));
        file.setFrameBuffer(frame);
        file.readPixels(e.window.min.y, e.window.max.y);
        return out;
    });
}

bool has_exr_channel(const std::string& path, const std::string& name) {
    try {
        return read_file(path,
                         [&](Imf::InputFile& file) { return file.header().channels().findChannel(name) != nullptr; });
    } catch (const std::runtime_error&) {
        return false;
    }
}

}  // namespace pivol
