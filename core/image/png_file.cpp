// PNG reading and writing through png_image.
#include "core/image/png_file.h"

#include <png.h>

#include <stdexcept>

#include "core/image/image_budget.h"

namespace pivol {

namespace {

std::vector<std::string> channel_names(png_uint_32 format) {
    const bool colour = format & PNG_FORMAT_FLAG_COLOR, alpha = format & PNG_FORMAT_FLAG_ALPHA;
    std::vector<std::string> names = colour ? std::vector<std::string>{"R", "G", "B"} : std::vector<std::string>{"Y"};
    if (alpha) names.push_back("A");
    return names;
}

// The samples as stored: 16-bit files come as PNG_FORMAT_FLAG_LINEAR (no gamma change unless
// the file asks for one), 8-bit files as 8-bit.
template <typename Sample>
std::vector<float> read_samples(png_image& image, float max) {
    std::vector<Sample> samples(PNG_IMAGE_SIZE(image) / sizeof(Sample));
    if (!png_image_finish_read(&image, nullptr, samples.data(), 0, nullptr)) throw std::runtime_error(image.message);
    std::vector<float> values(samples.size());
    for (size_t i = 0; i < samples.size(); ++i) values[i] = float(samples[i]) / max;
    return values;
}

}  // namespace

void write_png_file(const std::string& path, int width, int height, const std::vector<unsigned char>& rgb) {
    png_image image{};
    image.version = PNG_IMAGE_VERSION;
    image.width = png_uint_32(width);
    image.height = png_uint_32(height);
    image.format = PNG_FORMAT_RGB;
    if (!png_image_write_to_file(&image, path.c_str(), 0, rgb.data(), 0, nullptr))
        throw std::runtime_error(image.message);
}

ImageTexels read_png_texels(const std::string& path) {
    png_image image{};
    image.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&image, path.c_str())) throw std::runtime_error(image.message);
    image.format &= ~png_uint_32(PNG_FORMAT_FLAG_COLORMAP);  // palette images come expanded
    ImageTexels img;
    img.width = int(image.width);
    img.height = int(image.height);
    img.channel_names = channel_names(image.format);
    img.channels = int(img.channel_names.size());
    const bool deep = image.format & PNG_FORMAT_FLAG_LINEAR;
    img.stored_type = deep ? "uint16" : "uint8";
    img.stored_as_float = false;
    try {
        check_image_fits(image.width, image.height, img.channels * (sizeof(float) + (deep ? 2 : 1)));
    } catch (const std::runtime_error&) {
        png_image_free(&image);
        throw;
    }
    img.values = deep ? read_samples<png_uint_16>(image, 65535.0f) : read_samples<png_byte>(image, 255.0f);
    return img;
}

}  // namespace pivol
