// The picture of an integrator comparison: a row of images (the reference first, then each
// integrator at equal time, as sRGB previews) above a row of their relative-error maps
// |x - r| / (r + epsilon), averaged over the channels, in false colour (inferno, 0 to
// max_error, clamped), with a labelled colour bar. Written as a PNG through OpenImageIO.
#pragma once
#include <string>
#include <vector>

namespace pivol {

struct StripPanel {
    std::string label;
    const std::vector<float>* rgb;  // interleaved linear RGB, width*height*3
};

struct StripSettings {
    double exposure = 0.0;  // of the previews, in stops
    double epsilon = 0.01;  // of the relative error
    double max_error = 1.0;  // the top of the colour scale
};

// Throws std::runtime_error if the PNG cannot be written.
void write_comparison_strip(const std::string& path, int width, int height, const std::vector<float>& reference,
                            const std::vector<StripPanel>& panels, const StripSettings& settings);

}  // namespace pivol
