// Cameras: pinhole (vertical field of view), orthographic (view height in scene units) and
// equirectangular (the whole sphere of directions; u is azimuth, v is polar angle from `up`).
#pragma once
#include "core/base/math.h"

namespace pivol {

enum class CameraType { pinhole, orthographic, equirectangular };

struct CameraSettings {
    CameraType type = CameraType::pinhole;
    Vec3 eye{0, 0, 0}, look_at{0, 0, -1}, up{0, 1, 0};
    double fov_y_deg = 45.0;   // pinhole
    double view_height = 1.0;  // orthographic: height of the film in scene units
    // The image's x axis reversed, as a left-handed camera space (pbrt's without a mirroring
    // Scale) shows the scene.
    bool mirror_x = false;
};

class Camera {
public:
    Camera(const CameraSettings& settings, int width, int height);
    // (fx, fy) in [0,1]^2 over the film, fy = 0 at the top row.
    Ray generate_ray(double fx, double fy) const;

private:
    CameraSettings m_settings;
    double m_aspect;
    Vec3 m_forward, m_right, m_up;
    double m_tan_half_fov;
};

}  // namespace pivol
