// Composition of the comparison strip: pasting and the PNG here, the inferno colour map and the
// text (Debian's DejaVu Sans) through OpenImageIO's module (core/image/oiio/api.h), loaded only
// by `pivol compare`.
#include "apps/comparison_strip.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "core/image/image_io.h"
#include "core/image/oiio_module.h"

namespace pivol {

namespace {

constexpr int k_margin = 8, k_label_height = 22, k_bar_height = 16, k_font_size = 15;
constexpr const char* k_font = "DejaVuSans";
const float k_white[3] = {1.0f, 1.0f, 1.0f};

const PivolOiioApi& oiio() { return oiio_module("the comparison strip (its colour map and text)"); }

// Interleaved RGB display values.
struct Picture {
    int width = 0, height = 0;
    std::vector<float> rgb;
};

Picture inferno(int width, int height, const std::vector<float>& values) {
    Picture p{width, height, std::vector<float>(values.size() * 3)};
    if (!oiio().inferno(values.data(), values.size(), p.rgb.data()))
        throw std::runtime_error(std::string("cannot map the relative error to colours: ") + oiio().last_error());
    return p;
}

// One channel: the channel mean of |x - r| / (r + eps), divided by max_error (so 1 is the top
// of the colour scale), then mapped through inferno.
Picture error_map(int width, int height, const std::vector<float>& image, const std::vector<float>& reference,
                  const StripSettings& s) {
    std::vector<float> error(size_t(width) * height);
    for (size_t px = 0; px < error.size(); ++px) {
        double e = 0.0;
        for (int c = 0; c < 3; ++c)
            e += std::abs(double(image[px * 3 + c]) - reference[px * 3 + c]) / (reference[px * 3 + c] + s.epsilon);
        error[px] = float(std::clamp(e / (3.0 * s.max_error), 0.0, 1.0));
    }
    return inferno(width, height, error);
}

Picture colour_bar(int width) {
    std::vector<float> ramp(size_t(width) * k_bar_height);
    for (int y = 0; y < k_bar_height; ++y)
        for (int x = 0; x < width; ++x) ramp[size_t(y) * width + x] = float(x) / float(std::max(1, width - 1));
    return inferno(width, k_bar_height, ramp);
}

// The layout keeps every part inside the canvas.
void paste(Picture& canvas, const StripBox& at, const Picture& part) {
    for (int y = 0; y < part.height; ++y)
        std::copy_n(&part.rgb[size_t(y) * part.width * 3], size_t(part.width) * 3,
                    &canvas.rgb[(size_t(at.y0 + y) * canvas.width + at.x0) * 3]);
}

// A text placed with its baseline starting at (x, y), with the box its glyphs cover. Without
// the font the box is estimated (and drawing it later fails): the text is lost, not the
// picture.
StripText placed(const std::string& text, int x, int y) {
    int r[4];
    if (oiio().text_box(text.c_str(), k_font_size, k_font, r))
        return {text, x, y, {x + r[0], y + r[1], x + r[2], y + r[3]}};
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
    Picture canvas{l.width, l.height, std::vector<float>(size_t(l.width) * l.height * 3, 0.0f)};
    for (size_t col = 0; col <= panels.size(); ++col)
        paste(canvas, l.images[col],
              {width, height, srgb_preview(col == 0 ? reference : *panels[col - 1].rgb, s.exposure)});
    for (size_t p = 0; p < panels.size(); ++p)
        paste(canvas, l.images[panels.size() + 1 + p], error_map(width, height, *panels[p].rgb, reference, s));
    paste(canvas, l.bar, colour_bar(l.bar.x1 - l.bar.x0));
    for (const StripText& t : l.texts)
        oiio().draw_text(canvas.rgb.data(), canvas.width, canvas.height, t.x, t.y, t.text.c_str(), k_font_size, k_font,
                         k_white);
    write_display_png(path, canvas.width, canvas.height, canvas.rgb);
}

}  // namespace pivol
