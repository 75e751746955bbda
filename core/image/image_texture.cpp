// Image textures: reading, sRGB decoding and bilinear lookup.
#include "core/image/image_texture.h"

#include <algorithm>
#include <cmath>

#include "core/base/error.h"
#include "core/base/number_text.h"
#include "core/image/image_io.h"

namespace pivol {

ImageTexture::ImageTexture(int width, int height, std::vector<RGB> texels, TextureWrap wrap)
    : m_width(width), m_height(height), m_texels(std::move(texels)), m_wrap(wrap), m_min(k_infinity) {
    for (const RGB& t : m_texels)
        for (int c = 0; c < 3; ++c) {
            m_max[c] = std::max(m_max[c], t[c]);
            m_min[c] = std::min(m_min[c], t[c]);
        }
}

const RGB& ImageTexture::texel(int x, int y) const {
    if (m_wrap == TextureWrap::repeat) {
        x = ((x % m_width) + m_width) % m_width;
        y = ((y % m_height) + m_height) % m_height;
    } else {
        x = std::clamp(x, 0, m_width - 1);
        y = std::clamp(y, 0, m_height - 1);
    }
    return m_texels[size_t(y) * m_width + x];
}

RGB ImageTexture::lookup(const Vec2& uv) const {
    // Texel (i, j) is centred at ((i + 0.5) / w, 1 - (j + 0.5) / h): row 0 is the top, v = 1.
    const double x = uv.x * m_width - 0.5, y = (1.0 - uv.y) * m_height - 0.5;
    if (!std::isfinite(x) || !std::isfinite(y)) return texel(0, 0);
    // Reduced first, so that a repeating texture's huge coordinates stay exact integers.
    const double fx = std::floor(x), fy = std::floor(y);
    const double tx = x - fx, ty = y - fy;
    const auto wrap_index = [](double f, int n) { return int(std::fmod(f, double(n))); };
    const int x0 = m_wrap == TextureWrap::repeat ? wrap_index(fx, m_width) : int(std::clamp(fx, -1.0, double(m_width)));
    const int y0 =
        m_wrap == TextureWrap::repeat ? wrap_index(fy, m_height) : int(std::clamp(fy, -1.0, double(m_height)));
    return texel(x0, y0) * ((1 - tx) * (1 - ty)) + texel(x0 + 1, y0) * (tx * (1 - ty)) +
           texel(x0, y0 + 1) * ((1 - tx) * ty) + texel(x0 + 1, y0 + 1) * (tx * ty);
}

std::shared_ptr<const ImageTexture> ImageTexture::mapped(FunctionRef<RGB(const RGB&)> f) const {
    std::vector<RGB> texels(m_texels.size());
    for (size_t i = 0; i < texels.size(); ++i) texels[i] = f(m_texels[i]);
    return std::make_shared<ImageTexture>(m_width, m_height, std::move(texels), m_wrap);
}

RGB ImageTexture::mean() const {
    RGB sum;
    for (const RGB& t : m_texels) sum += t;
    return sum / double(m_texels.size());
}

namespace {

// IEC 61966-2-1: the sRGB curve undone.
double srgb_to_linear(double v) { return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4); }

}  // namespace

std::shared_ptr<const ImageTexture> load_image_texture(const std::string& path, TextureWrap wrap, double scale,
                                                       const std::string& scene_file, const std::string& pointer) {
    auto fail = [&](const std::string& problem) {
        throw InputError(scene_file, pointer, "texture \"" + path + "\" " + problem);
    };
    const ImageTexels img = read_input_image(path, fail);
    if (img.width < 1 || img.height < 1) fail("is empty (zero texels)");
    if (img.channels != 1 && img.channels != 3 && img.channels != 4)
        fail("has " + std::to_string(img.channels) + " channels; expected 1 (grey), 3 (R, G, B) or 4 (with alpha)");
    const bool encoded = img.stored_type == "uint8";  // 8-bit images store sRGB-encoded values
    const std::vector<int> channel = rgb_channel_indices(img);
    std::vector<RGB> texels(size_t(img.width) * img.height);
    for (size_t i = 0; i < texels.size(); ++i)
        for (int c = 0; c < 3; ++c) {
            const float v = img.values[i * img.channels + channel[c]];
            if (!(std::isfinite(v) && v >= 0.0f))
                fail("has texel (" + std::to_string(i % img.width) + ", " + std::to_string(i / img.width) +
                     ") channel " + "RGB"[c] + " = " + number_text(v) + "; texels must be finite and non-negative");
            texels[i][c] = scale * (encoded ? srgb_to_linear(v) : double(v));
        }
    return std::make_shared<ImageTexture>(img.width, img.height, std::move(texels), wrap);
}

}  // namespace pivol
