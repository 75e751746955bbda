// libpivol_oiio.so: the functions of api.h on OpenImageIO (ImageInput; ImageBufAlgo's
// color_map, text_size and render_text). Built apart from pivol_core and loaded by dlopen.
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include <cstdio>
#include <memory>
#include <string>

#include "core/image/oiio/api.h"

using namespace OIIO;

struct PivolOiioImage {
    std::unique_ptr<ImageInput> input;
};

namespace {

thread_local std::string t_error;

int fail(const std::string& why) {
    t_error = why.empty() ? "OpenImageIO gave no reason" : why;
    return 0;
}

// No exception may cross into pivol: a C caller could not catch it.
template <typename Body>
int guarded(Body&& body) {
    try {
        return body();
    } catch (const std::exception& e) {
        return fail(e.what());
    }
}

const char* last_error() { return t_error.c_str(); }

PivolOiioImage* open_image(const char* path, PivolOiioImageInfo* info) {
    PivolOiioImage* image = nullptr;
    guarded([&] {
        auto input = ImageInput::open(path);
        if (!input) return fail(OIIO::geterror());
        const ImageSpec& spec = input->spec();
        // read_pixels fills width x height texels: a volume (OpenImageIO reads an OpenVDB grid as
        // one) or deep data would overflow that buffer.
        if (spec.depth > 1)
            return fail("a volume of " + std::to_string(spec.depth) + " slices (" + input->format_name() +
                        "), not a 2D image");
        if (spec.deep) return fail("deep (multi-sample) data, not a flat 2D image");
        info->width = spec.width;
        info->height = spec.height;
        info->channels = spec.nchannels;
        info->is_float = spec.format.is_floating_point();
        std::snprintf(info->stored_type, sizeof info->stored_type, "%s", spec.format.c_str());
        image = new PivolOiioImage{std::move(input)};
        return 1;
    });
    return image;
}

const char* channel_name(const PivolOiioImage* image, int channel) {
    return image->input->spec().channelnames[size_t(channel)].c_str();
}

int read_pixels(PivolOiioImage* image, float* values) {
    return guarded([&] {
        ImageInput& in = *image->input;
        if (!in.read_image(0, 0, 0, in.spec().nchannels, TypeDesc::FLOAT, values)) return fail(in.geterror());
        return 1;
    });
}

void close_image(PivolOiioImage* image) { delete image; }

int inferno(const float* values, size_t count, float* rgb) {
    return guarded([&] {
        if (count == 0) return 1;
        // One row of `count` pixels: the map is applied to each pixel alone.
        const ImageBuf scalar(ImageSpec(int(count), 1, 1, TypeDesc::FLOAT), const_cast<float*>(values));
        const ImageBuf mapped = ImageBufAlgo::color_map(scalar, 0, "inferno");
        if (mapped.has_error()) return fail(mapped.geterror());
        if (!mapped.get_pixels(mapped.roi(), TypeDesc::FLOAT, rgb)) return fail(mapped.geterror());
        return 1;
    });
}

int text_box(const char* text, int size, const char* font, int box[4]) {
    return guarded([&] {
        const ROI r = ImageBufAlgo::text_size(text, size, font);
        if (!r.defined()) return fail("no font " + std::string(font));
        box[0] = r.xbegin;
        box[1] = r.ybegin;
        box[2] = r.xend;
        box[3] = r.yend;
        return 1;
    });
}

int draw_text(float* rgb, int width, int height, int x, int y, const char* text, int size, const char* font,
              const float colour[3]) {
    return guarded([&] {
        ImageBuf canvas(ImageSpec(width, height, 3, TypeDesc::FLOAT), rgb);  // draws in place
        if (!ImageBufAlgo::render_text(canvas, x, y, text, size, font, cspan<float>(colour, 3)))
            return fail(canvas.geterror());
        return 1;
    });
}

const PivolOiioApi k_api = {PIVOL_OIIO_ABI_VERSION,
                            last_error,
                            open_image,
                            channel_name,
                            read_pixels,
                            close_image,
                            inferno,
                            text_box,
                            draw_text};

}  // namespace

extern "C" __attribute__((visibility("default"))) const PivolOiioApi* pivol_oiio_api(void) { return &k_api; }
