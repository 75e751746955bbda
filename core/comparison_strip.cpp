// Composition of the comparison strip with OpenImageIO's ImageBufAlgo (paste, color_map,
// render_text; the font is Debian's DejaVu Sans).
#include "core/comparison_strip.h"

#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "core/atomic_file.h"
#include "core/image_io.h"

namespace pivol {

using namespace OIIO;

namespace {

constexpr int k_margin = 8, k_label_height = 22, k_bar_height = 16, k_font_size = 15;
const float k_white[3] = {1.0f, 1.0f, 1.0f};

ImageBuf rgb_image(int width, int height, const std::vector<float>& rgb) {
    ImageBuf buf(ImageSpec(width, height, 3, TypeDesc::FLOAT));
    buf.set_pixels(buf.roi(), TypeDesc::FLOAT, rgb.data());
    return buf;
}

// One channel: the channel mean of |x - r| / (r + eps), divided by max_error (so 1 is the top
// of the colour scale), then mapped through inferno.
ImageBuf error_map(int width, int height, const std::vector<float>& image, const std::vector<float>& reference,
                   const StripSettings& s) {
    std::vector<float> error(size_t(width) * height);
    for (size_t px = 0; px < error.size(); ++px) {
        double e = 0.0;
        for (int c = 0; c < 3; ++c)
            e += std::abs(double(image[px * 3 + c]) - reference[px * 3 + c]) / (reference[px * 3 + c] + s.epsilon);
        error[px] = float(std::clamp(e / (3.0 * s.max_error), 0.0, 1.0));
    }
    ImageBuf scalar(ImageSpec(width, height, 1, TypeDesc::FLOAT));
    scalar.set_pixels(scalar.roi(), TypeDesc::FLOAT, error.data());
    return ImageBufAlgo::color_map(scalar, 0, "inferno");
}

ImageBuf colour_bar(int width) {
    ImageBuf ramp(ImageSpec(width, k_bar_height, 1, TypeDesc::FLOAT));
    for (int x = 0; x < width; ++x)
        for (int y = 0; y < k_bar_height; ++y) {
            const float v = float(x) / float(std::max(1, width - 1));
            ramp.setpixel(x, y, &v);
        }
    return ImageBufAlgo::color_map(ramp, 0, "inferno");
}

void paste_or_throw(ImageBuf& canvas, int x, int y, const ImageBuf& part, const std::string& path) {
    if (!ImageBufAlgo::paste(canvas, x, y, 0, 0, part))
        throw std::runtime_error("cannot compose \"" + path + "\": " + canvas.geterror());
}

void label(ImageBuf& canvas, int x, int y, const std::string& text) {
    // A missing font only loses the label, not the picture.
    ImageBufAlgo::render_text(canvas, x, y, text, k_font_size, "DejaVuSans", k_white);
}

}  // namespace

void write_comparison_strip(const std::string& path, int width, int height, const std::vector<float>& reference,
                            const std::vector<StripPanel>& panels, const StripSettings& s) {
    const int columns = int(panels.size()) + 1;
    const int cell_w = width + k_margin, row_h = height + k_label_height;
    const int canvas_w = std::max(columns * cell_w + k_margin, 720);  // room for the scale's caption
    const int canvas_h = 2 * row_h + k_bar_height + 2 * k_label_height + 2 * k_margin;
    ImageBuf canvas(ImageSpec(canvas_w, canvas_h, 3, TypeDesc::FLOAT));
    ImageBufAlgo::zero(canvas);
    for (int col = 0; col < columns; ++col) {
        const std::vector<float>& rgb = col == 0 ? reference : *panels[col - 1].rgb;
        const int x = k_margin + col * cell_w;
        paste_or_throw(canvas, x, k_label_height, rgb_image(width, height, srgb_preview(rgb, s.exposure)), path);
        label(canvas, x, k_label_height - 6, col == 0 ? "reference" : panels[col - 1].label);
        if (col > 0) paste_or_throw(canvas, x, row_h + k_label_height, error_map(width, height, rgb, reference, s), path);
    }
    const int bar_y = 2 * row_h + k_margin;
    const int bar_w = std::min(canvas_w - 2 * k_margin, 512);
    paste_or_throw(canvas, k_margin, bar_y, colour_bar(bar_w), path);
    char scale[160];
    std::snprintf(scale, sizeof scale, "relative error |x-r|/(r+%g), mean of R,G,B: 0 (left) to %g or more (right)",
                  s.epsilon, s.max_error);
    label(canvas, k_margin, bar_y + k_bar_height + k_label_height - 4, scale);
    label(canvas, k_margin, row_h + k_label_height - 6, "relative error ->");

    ImageBuf bytes;
    const std::string tmp = temporary_path_beside(path);
    if (!ImageBufAlgo::copy(bytes, canvas, TypeDesc::UINT8) || !bytes.write(tmp)) {
        std::remove(tmp.c_str());
        throw std::runtime_error("cannot write \"" + path + "\": " + bytes.geterror());
    }
    replace_with_temporary(tmp, path);
}

}  // namespace pivol
