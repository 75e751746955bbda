// Image files: the one home of reading and writing them. EXR goes through OpenEXR
// (exr_file.cpp) and PNG through libpng (png_file.cpp); the formats only OpenImageIO reads
// (HDR, TIFF, JPEG, ...) go through libpivol_oiio.so, loaded only then (oiio_module.h). The
// format of a file read is told by its first bytes, not its name. Writes go to a temporary file
// beside the target and are renamed over it only when complete, so a failed or interrupted
// write never clobbers an existing image.
#pragma once
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <variant>
#include <vector>

namespace pivol {

using ImageAttribute = std::variant<std::string, int, float>;
using ImageMetadata = std::map<std::string, ImageAttribute>;
// The attribute `key` as text (a number as std::to_string writes it); "" when absent.
std::string metadata_text(const ImageMetadata& metadata, const std::string& key);

struct ImageLayer {
    std::string prefix;                // "" for the beauty R,G,B; "variance." gives variance.R/G/B
    const std::vector<float>* values;  // interleaved, width*height*(channels' count)
    const char* channels = "RGB";      // one letter a channel: "XYZ" gives normal.X/Y/Z, "Z" a depth
};

// A channel of exact 32-bit words (an EXR "uint" channel), one per pixel: state that must
// survive a round trip bit for bit, such as a film's double sums.
struct RawChannel {
    std::string name;
    std::vector<uint32_t> words;  // width*height
};

// Linear float EXR with the given layers, raw channels and header attributes. Throws
// std::runtime_error.
void write_exr(const std::string& path, int width, int height, const std::vector<ImageLayer>& layers,
               const ImageMetadata& metadata, const std::vector<RawChannel>& raw = {});

// Display values in [0, 1]: linear RGB scaled by 2^exposure, clamped and sRGB-encoded.
std::vector<float> srgb_preview(const std::vector<float>& rgb, double exposure);

// Stops that put the 99th percentile of the lit (positive) values at white; 0 for a black
// image.
double auto_exposure(const std::vector<float>& rgb);

// 8-bit sRGB PNG preview of linear RGB, scaled by 2^exposure and clamped.
void write_png(const std::string& path, int width, int height, const std::vector<float>& rgb, double exposure);
// 8-bit PNG of interleaved RGB display values in [0, 1] (already encoded, as srgb_preview's).
void write_display_png(const std::string& path, int width, int height, const std::vector<float>& display);

struct ImageRGB {
    int width = 0, height = 0;
    std::vector<float> rgb;  // interleaved
    ImageMetadata metadata;
    std::string stored_type = "float";  // of the R channel in the file: "float", "half", "uint8", ...
    bool stored_as_float = true;        // false for an 8- or 16-bit integer image such as a PNG
};
// Reads R,G,B (looked up by name, after the prefix `layer`, e.g. "variance.") and the
// string/int/float header attributes of an EXR; of another image (a PNG preview), its R,G,B.
ImageRGB read_exr(const std::string& path, const std::string& layer = "");
// Every channel of an image as stored (EXR, PNG, or any format OpenImageIO reads), converted to
// float: for inputs such as environment maps, which the caller validates.
struct ImageTexels {
    int width = 0, height = 0, channels = 0;
    std::vector<std::string> channel_names;
    std::string stored_type;      // of the pixels in the file: "float", "half", "uint8", ...
    bool stored_as_float = true;  // false for an integer image
    std::vector<float> values;    // interleaved, width*height*channels
};
// Throws std::runtime_error when the file cannot be read.
ImageTexels read_image_texels(const std::string& path);
// The same for an image a scene reads: a file that is missing, not a regular file or unreadable
// is handed to `fail` ("does not exist", "cannot be read as an image: ..."), which throws.
ImageTexels read_input_image(const std::string& path, const std::function<void(const std::string&)>& fail);
// Which channels of `img` are R, G, B: by name where the file names them, else the first three;
// a single channel is grey.
std::vector<int> rgb_channel_indices(const ImageTexels& img);
// Reads the named raw channels exactly; throws std::runtime_error naming a missing one.
std::vector<RawChannel> read_exr_raw_channels(const std::string& path, const std::vector<std::string>& names);
bool has_exr_channel(const std::string& path, const std::string& name);
// The named channels of an EXR as floats, interleaved in the order given; throws
// std::runtime_error naming a missing one.
std::vector<float> read_exr_float_channels(const std::string& path, const std::vector<std::string>& names);

// The extension of `path` in lower case (".exr"): what decides the format of an image file.
std::string image_extension(const std::string& path);

// Creates the folder of `path` if it is missing; throws std::runtime_error unless `path` can
// then be written (its folder exists and is writable, and `path` is not a folder).
void prepare_output_file(const std::string& path);

}  // namespace pivol
