// The environment: the radiance arriving from infinitely far away along every direction that
// leaves the scene, uniform or a map (equirectangular, or pbrt-v4's equal-area square), with what every
// integrator needs from it (radiance along a direction, importance sampling, its pdf, the mean).
//
// Map convention (docs/scene-format.md, "environment"): texel column u = phi / (2 pi) from the
// left edge, row v = theta / pi from the top, theta the polar angle from map +y ("up"), and the
// map-space direction (-sin theta sin phi, cos theta, sin theta cos phi): the left edge (phi = 0)
// looks along +z, u = 1/4 along -x, the centre column along -z, u = 3/4 along +x. So an
// equirectangular camera at the origin looking along -z with up +y sees the map as stored
// (tested). `rotation` turns map space into world space. The map is piecewise constant: each
// texel is the radiance over its whole cell of solid angle, so pdf, mean and sampling are exact
// for the function the map describes.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "core/base/color.h"
#include "core/base/math.h"
#include "core/base/piecewise_constant.h"

namespace pivol {

// A direction towards the environment (the way a ray looks, not the way light travels), the
// radiance arriving from it and the solid-angle density with which it was chosen.
struct EnvironmentSample {
    Vec3 dir;
    RGB radiance;
    double pdf;
};

// How a map's texels cover the sphere: latitude-longitude (the convention above), or pbrt-v4's
// equal-area octahedral square (equal_area_sphere.h: column u, row v from the top, the
// square's centre looking along map +z).
enum class MapProjection { equirectangular, equal_area };

// Radiance texels of a map, row by row from the top, scaled.
struct EnvironmentMap {
    int width = 0, height = 0;
    std::vector<RGB> texels;
    MapProjection projection = MapProjection::equirectangular;
};

class Environment {
public:
    explicit Environment(const RGB& radiance);  // uniform: sampled uniformly, pdf 1 / (4 pi)
    // Importance-sampled by luminance times each texel's solid angle (the sin theta of the
    // lat-long parametrisation, integrated over the row): a 2-D piecewise-constant distribution,
    // the marginal over rows and a conditional per row.
    Environment(EnvironmentMap map, const Mat3& world_from_map);

    RGB radiance(const Vec3& dir) const;
    EnvironmentSample sample(const Vec2& u) const;
    double pdf(const Vec3& dir) const;
    // The radiance averaged over the sphere (exact for the piecewise-constant map): what the sky
    // contributes where a term integrates it against a lobe that is (close to) isotropic.
    const RGB& mean() const { return m_mean; }
    // The same radiance along every direction (uniform, or a map of equal texels): then any
    // normalised lobe integrates it to mean() in closed form.
    bool is_constant() const { return m_constant; }

private:
    struct Texel {
        int x, y;
    };
    Texel texel_towards(const Vec3& world_dir) const;
    // The map-space direction of the point `within` ([0, 1)^2) of a texel, uniform in its solid angle.
    Vec3 direction_in_texel(int column, int row, const Vec2& within) const;
    double texel_solid_angle(int row) const;
    double cos_theta_edge(int row) const { return std::cos(k_pi * row / m_map.height); }

    EnvironmentMap m_map;  // no texels: uniform
    std::optional<PiecewiseConstant2D> m_distribution;
    Mat3 m_world_from_map{1.0}, m_map_from_world{1.0};
    RGB m_mean;
    bool m_constant = true;
};

// Reads a map file and checks it (a float image, twice as wide as tall for an equirectangular
// map, square for an equal-area one, 1, 3 or 4 channels, every texel finite and non-negative);
// every problem is an InputError naming scene_file, `pointer` (the "file" field) and the map.
EnvironmentMap load_environment_map(const std::string& path, double scale, const std::string& scene_file,
                                    const std::string& pointer,
                                    MapProjection projection = MapProjection::equirectangular);

}  // namespace pivol
