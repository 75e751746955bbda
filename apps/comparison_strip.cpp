// Composition of the comparison strip with OpenImageIO's ImageBufAlgo (paste, color_map,
// render_text and text_size; the font is Debian's DejaVu Sans).
#include "apps/comparison_strip.h"

#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "core/base/atomic_file.h"
#include "core/image/image_io.h"

namespace pivol {

using namespace OIIO;

namespace {

constexpr int k_margin = 8, k_label_height = 22, k_bar_height = 16, k_font_size = 15;
constexpr const char* k_font = "DejaVuSans";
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

void paste_or_throw(ImageBuf& canvas, const StripBox& at, const ImageBuf& part, const std::string& path) {
    if (!ImageBufAlgo::paste(canvas, at.x0, at.y0, 0, 0, part))
        throw std::runtime_error("cannot compose \"" + path + "\": " + canvas.geterror());
}

// A text placed with its baseline starting at (x, y), with the box its glyphs cover. Without
// the font the box is estimated (and render_text later draws nothing): the text is lost, not
// the picture.
StripText placed(const std::string& text, int x, int y) {
    const ROI r = ImageBufAlgo::text_size(text, k_font_size, k_font);
    if (r.defined()) return {text, x, y, {x + r.xbegin, y + r.ybegin, x + r.xend, y + r.yend}};
    return {text, x, y, {x, y - k_font_size, x + int(text.size()) * k_font_size * 3 / 5, y + k_font_size / 3}};
}

int text_width(const std::string& text) {
    const StripBox b = placed(text, 0, 0).box;
    return b.x1 - std::min(b.x0, 0);
}

std::string scale_caption(const StripSettings& s) {
    char scale[160];
    std::snprintf(scale, sizeof scale, "relative error |x-r|/(r+%g), mean of R,G,B: 0 (left) to %g or more (right)",
                  s.epsilon, s.max_error);
    return scale;
}

}  // namespace

StripLayout layout_comparison_strip(int width, int height, const std::vector<std::string>& panel_labels,
                                    const StripSettings& s) {
    const char* k_error_row = "relative error ->";  // labels the error row in the reference's column
    std::vector<std::string> column_labels{"reference"};
    column_labels.insert(column_labels.end(), panel_labels.begin(), panel_labels.end());
    int column_w = std::max(width, text_width(k_error_row));
    for (const std::string& label : column_labels) column_w = std::max(column_w, text_width(label));
    const int cell_w = column_w + k_margin, row_h = height + k_label_height;
    const std::string caption = scale_caption(s);

    StripLayout l;
    l.width = std::max(int(column_labels.size()) * cell_w + k_margin, text_width(caption) + 2 * k_margin);
    l.height = 2 * row_h + k_bar_height + 2 * k_label_height + 2 * k_margin;
    for (int row = 0; row < 2; ++row)
        for (size_t col = row; col < column_labels.size(); ++col) {
            const int x = k_margin + int(col) * cell_w, y = row * row_h + k_label_height;
            l.images.push_back({x, y, x + width, y + height});
        }
    for (size_t col = 0; col < column_labels.size(); ++col)
        l.texts.push_back(placed(column_labels[col], k_margin + int(col) * cell_w, k_label_height - 6));
    l.texts.push_back(placed(k_error_row, k_margin, row_h + k_label_height - 6));
    const int bar_y = 2 * row_h + k_margin;
    l.bar = {k_margin, bar_y, k_margin + std::min(l.width - 2 * k_margin, 512), bar_y + k_bar_height};
    l.texts.push_back(placed(caption, k_margin, bar_y + k_bar_height + k_label_height - 4));
    return l;
}

void write_comparison_strip(const std::string& path, int width, int height, const std::vector<float>& reference,
                            const std::vector<StripPanel>& panels, const StripSettings& s) {
    std::vector<std::string> labels;
    for (const StripPanel& p : panels) labels.push_back(p.label);
    const StripLayout l = layout_comparison_strip(width, height, labels, s);
    ImageBuf canvas(ImageSpec(l.width, l.height, 3, TypeDesc::FLOAT));
    ImageBufAlgo::zero(canvas);
    for (size_t col = 0; col <= panels.size(); ++col)
        paste_or_throw(canvas, l.images[col],
                       rgb_image(width, height, srgb_preview(col == 0 ? reference : *panels[col - 1].rgb, s.exposure)),
                       path);
    for (size_t p = 0; p < panels.size(); ++p)
        paste_or_throw(canvas, l.images[panels.size() + 1 + p], error_map(width, height, *panels[p].rgb, reference, s),
                       path);
    paste_or_throw(canvas, l.bar, colour_bar(l.bar.x1 - l.bar.x0), path);
    for (const StripText& t : l.texts)
        ImageBufAlgo::render_text(canvas, t.x, t.y, t.text, k_font_size, k_font, k_white);

    ImageBuf bytes;
    const std::string tmp = temporary_path_beside(path);
    if (!ImageBufAlgo::copy(bytes, canvas, TypeDesc::UINT8) || !bytes.write(tmp)) {
        std::remove(tmp.c_str());
        throw std::runtime_error("cannot write \"" + path + "\": " + bytes.geterror());
    }
    replace_with_temporary(tmp, path);
}

}  // namespace pivol
