// The environment's radiance, sampling and pdf, and the reading of map files; see environment.h.
#include "core/scene/environment.h"

#include <filesystem>

#include "core/base/error.h"
#include "core/base/memory_budget.h"
#include "core/base/number_text.h"
#include "core/base/sampling.h"
#include "core/image/image_io.h"
#include "core/scene/equal_area_sphere.h"
#include "core/scene/light.h"

namespace pivol {

Environment::Environment(const RGB& radiance) : m_mean(radiance) { m_map.texels.push_back(radiance); }

Environment::Environment(EnvironmentMap map, const Mat3& world_from_map)
    : m_map(std::move(map)), m_world_from_map(world_from_map), m_map_from_world(glm::transpose(world_from_map)) {
    std::vector<double> weights(m_map.texels.size());
    RGB integral;
    for (int y = 0; y < m_map.height; ++y) {
        const double solid_angle = texel_solid_angle(y);
        for (int x = 0; x < m_map.width; ++x) {
            const RGB& L = m_map.texels[size_t(y) * m_map.width + x];
            weights[size_t(y) * m_map.width + x] = L.luminance() * solid_angle;
            integral += L * solid_angle;
        }
    }
    m_constant =
        std::all_of(m_map.texels.begin(), m_map.texels.end(), [&](const RGB& L) { return L == m_map.texels.front(); });
    // A constant map's mean is its texel, exactly (the sum over the cells would round).
    m_mean = m_constant ? m_map.texels.front() : integral / (4.0 * k_pi);
    m_distribution.emplace(weights, m_map.width, m_map.height);
}

// Equirectangular: the cell between rows' polar angles pi y / h and pi (y + 1) / h, 2 pi / w
// wide in azimuth. Equal-area: every texel alike.
double Environment::texel_solid_angle(int row) const {
    if (m_map.projection == MapProjection::equal_area) return 4.0 * k_pi / (double(m_map.width) * m_map.height);
    return 2.0 * k_pi / m_map.width * (cos_theta_edge(row) - cos_theta_edge(row + 1));
}

Environment::Texel Environment::texel_towards(const Vec3& world_dir) const {
    const Vec3 d = m_map_from_world * world_dir;
    if (m_map.projection == MapProjection::equal_area) {
        const Vec2 p = equal_area_sphere_to_square(d);
        return {std::clamp(int(p.x * m_map.width), 0, m_map.width - 1),
                std::clamp(int(p.y * m_map.height), 0, m_map.height - 1)};
    }
    const double theta = std::acos(std::clamp(d.y, -1.0, 1.0));
    double phi = std::atan2(-d.x, d.z);
    if (phi < 0.0) phi += 2.0 * k_pi;
    const int x = std::min(m_map.width - 1, int(phi / (2.0 * k_pi) * m_map.width));
    const int y = std::min(m_map.height - 1, int(theta / k_pi * m_map.height));
    return {x, y};
}

RGB Environment::radiance(const Vec3& dir) const {
    if (!m_distribution) return m_map.texels[0];
    const Texel t = texel_towards(dir);
    return m_map.texels[size_t(t.y) * m_map.width + t.x];
}

EnvironmentSample Environment::sample(const Vec2& u) const {
    if (!m_distribution) return {sample_uniform_sphere(u), m_map.texels[0], uniform_sphere_pdf()};
    const PiecewiseConstant2D::Sample s = m_distribution->sample(u);
    // Uniform in solid angle inside the cell, so the density is the cell's probability over its
    // solid angle, constant like its radiance.
    return {m_world_from_map * direction_in_texel(s.column, s.row, s.remapped),
            m_map.texels[size_t(s.row) * m_map.width + s.column], s.probability / texel_solid_angle(s.row)};
}

Vec3 Environment::direction_in_texel(int column, int row, const Vec2& within) const {
    if (m_map.projection == MapProjection::equal_area)
        return equal_area_square_to_sphere({(column + within.x) / m_map.width, (row + within.y) / m_map.height});
    // cos theta linear in the number: uniform in solid angle.
    const double phi = 2.0 * k_pi * (column + within.x) / m_map.width;
    const double cos0 = cos_theta_edge(row), cos1 = cos_theta_edge(row + 1);
    const double cos_theta = cos0 + within.y * (cos1 - cos0);
    const double sin_theta = std::sqrt(std::max(0.0, 1.0 - cos_theta * cos_theta));
    return {-sin_theta * std::sin(phi), cos_theta, sin_theta * std::cos(phi)};
}

double Environment::pdf(const Vec3& dir) const {
    if (!m_distribution) return uniform_sphere_pdf();
    const Texel t = texel_towards(dir);
    return m_distribution->probability(t.x, t.y) / texel_solid_angle(t.y);
}

namespace {

// What is wrong with the image as an environment map, or nothing.
std::optional<std::string> map_shape_problem(const ImageTexels& img, MapProjection projection) {
    if (!img.stored_as_float)
        return "stores " + img.stored_type +
               " texels; an environment map holds linear radiance as floats (an EXR or HDR of half or float)";
    if (img.width < 1 || img.height < 1) return std::string("is empty (zero texels)");
    if (projection == MapProjection::equirectangular && img.width != 2 * img.height)
        return "is " + std::to_string(img.width) + " x " + std::to_string(img.height) +
               " texels; an equirectangular map is exactly twice as wide as it is tall";
    if (projection == MapProjection::equal_area && img.width != img.height)
        return "is " + std::to_string(img.width) + " x " + std::to_string(img.height) +
               " texels; an equal-area (octahedral) map is square";
    if (img.channels != 1 && img.channels != 3 && img.channels != 4)
        return "has " + std::to_string(img.channels) +
               " channels; expected 1 (grey), 3 (R, G, B) or 4 (R, G, B and an alpha, which is ignored)";
    return std::nullopt;
}

}  // namespace

EnvironmentMap load_environment_map(const std::string& path, double scale, const std::string& scene_file,
                                    const std::string& pointer, MapProjection projection) {
    auto fail = [&](const std::string& problem) {
        throw InputError(scene_file, pointer, "environment map \"" + path + "\" " + problem);
    };
    const ImageTexels img = read_input_image(path, fail);
    if (const auto problem = map_shape_problem(img, projection)) fail(*problem);
    // The texels, the sampling distribution (cdfs) and the weights that build it.
    const uint64_t texels = uint64_t(img.width) * img.height;
    if (const auto why = memory_shortfall(texels * (sizeof(RGB) + 3 * sizeof(double))))
        fail("of " + std::to_string(img.width) + " x " + std::to_string(img.height) + " texels " + *why);
    const std::vector<int> channel = rgb_channel_indices(img);
    EnvironmentMap map{img.width, img.height, std::vector<RGB>(texels), projection};
    for (uint64_t i = 0; i < texels; ++i)
        for (int c = 0; c < 3; ++c) {
            const float v = img.values[i * img.channels + channel[c]];
            const std::string texel = "has texel (" + std::to_string(i % img.width) + ", " +
                                      std::to_string(i / img.width) + ") channel " + "RGB"[c] + " = ";
            if (!(std::isfinite(v) && v >= 0.0f))
                fail(texel + (std::isnan(v) ? "NaN" : std::to_string(v)) +
                     "; radiance must be finite and non-negative");
            map.texels[i][c] = scale * double(v);
            if (map.texels[i][c] > k_max_light_value)
                fail(texel + number_text(v) + ", times the scale " + number_text(scale) + " above " +
                     number_text(k_max_light_value) + ", the most a light may give");
        }
    return map;
}

}  // namespace pivol
