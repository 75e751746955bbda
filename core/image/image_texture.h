// An image texture: RGB texels looked up at texture coordinates (u, v) in [0, 1]^2, v = 0 at the
// image's bottom row (the OBJ, PLY and pbrt-v4 convention), bilinear between texel centres.
// Float images (EXR, HDR) hold linear values; 8-bit ones (PNG) are sRGB-encoded and decoded
// (IEC 61966-2-1) when read, so a texture's values are always linear.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "core/base/color.h"
#include "core/base/function_ref.h"
#include "core/base/math.h"

namespace pivol {

// What a lookup outside [0, 1) does: the pattern repeats, or the edge texels extend.
enum class TextureWrap { repeat, clamp };

class ImageTexture {
public:
    // Texels row by row from the top, width x height, linear.
    ImageTexture(int width, int height, std::vector<RGB> texels, TextureWrap wrap);

    RGB lookup(const Vec2& uv) const;
    // The same texture with every texel mapped by f (a reflectance texture turned into albedos).
    std::shared_ptr<const ImageTexture> mapped(FunctionRef<RGB(const RGB&)> f) const;
    // The texels' mean.
    RGB mean() const;
    int width() const { return m_width; }
    int height() const { return m_height; }
    RGB max_value() const { return m_max; }
    RGB min_value() const { return m_min; }

private:
    const RGB& texel(int x, int y) const;

    int m_width, m_height;
    std::vector<RGB> m_texels;
    TextureWrap m_wrap;
    RGB m_max, m_min;
};

// Reads an image file as a texture (1 channel: grey; 3 or 4: R, G, B, an alpha ignored), times
// `scale`. Throws InputError naming `scene_file`, `pointer` and the file for a missing,
// unreadable or empty image, or a texel that is not finite or is negative.
std::shared_ptr<const ImageTexture> load_image_texture(const std::string& path, TextureWrap wrap, double scale,
                                                       const std::string& scene_file, const std::string& pointer);

}  // namespace pivol
