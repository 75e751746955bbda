// The picture of an integrator comparison: a row of images (the reference first, then each
// integrator at equal time, as sRGB previews) above a row of their relative-error maps
// |x - r| / (r + epsilon), averaged over the channels, in false colour (inferno, 0 to
// max_error, clamped), with a labelled colour bar. Written as a PNG.
// Columns are as wide as the wider of the image and its label, so labels never overlap, however
// small the images.
#pragma once
#include <string>
#include <vector>

namespace pivol {

struct StripPanel {
    std::string label;
    const std::vector<float>* rgb;  // interleaved linear RGB, width*height*3
};

struct StripSettings {
    double exposure = 0.0;   // of the previews, in stops
    double epsilon = 0.01;   // of the relative error
    double max_error = 1.0;  // the top of the colour scale
};

// A pixel rectangle [x0, x1) x [y0, y1) of the strip.
struct StripBox {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    bool overlaps(const StripBox& o) const { return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1; }
};

struct StripText {
    std::string text;
    int x = 0, y = 0;  // the left end of its baseline
    StripBox box;      // what the glyphs cover
};

// Where everything goes: the images (row by row), the colour bar and the texts.
struct StripLayout {
    int width = 0, height = 0;
    std::vector<StripBox> images;  // the previews, then the error maps (none under the reference)
    StripBox bar;
    std::vector<StripText> texts;
};

StripLayout layout_comparison_strip(int width, int height, const std::vector<std::string>& panel_labels,
                                    const StripSettings& settings);

// Throws std::runtime_error if the PNG cannot be written.
void write_comparison_strip(const std::string& path, int width, int height, const std::vector<float>& reference,
                            const std::vector<StripPanel>& panels, const StripSettings& settings);

}  // namespace pivol
