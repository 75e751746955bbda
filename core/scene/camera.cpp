// Camera ray generation.
#include "core/scene/camera.h"

namespace pivol {

Camera::Camera(const CameraSettings& settings, int width, int height)
    : m_settings(settings), m_aspect(double(width) / double(height)) {
    m_forward = glm::normalize(settings.look_at - settings.eye);
    m_right = glm::normalize(glm::cross(m_forward, settings.up));
    m_up = glm::cross(m_right, m_forward);
    if (settings.mirror_x) m_right = -m_right;
    m_tan_half_fov = std::tan(0.5 * settings.fov_y_deg * k_pi / 180.0);
}

Ray Camera::generate_ray(double fx, double fy) const {
    const double sx = 2.0 * fx - 1.0;  // -1 left, +1 right
    const double sy = 1.0 - 2.0 * fy;  // +1 top, -1 bottom
    switch (m_settings.type) {
        case CameraType::pinhole: {
            const Vec3 d = m_forward + m_right * (sx * m_tan_half_fov * m_aspect) + m_up * (sy * m_tan_half_fov);
            return {m_settings.eye, glm::normalize(d)};
        }
        case CameraType::orthographic: {
            const double half_h = 0.5 * m_settings.view_height;
            const Vec3 o = m_settings.eye + m_right * (sx * half_h * m_aspect) + m_up * (sy * half_h);
            return {o, m_forward};
        }
        case CameraType::equirectangular:
        default: {
            // Polar angle from `up` (top row looks up), azimuth around it, centre column looks
            // along `forward`.
            const double theta = fy * k_pi;
            const double phi = (fx - 0.5) * 2.0 * k_pi;
            const double st = std::sin(theta);
            const Vec3 d = m_up * std::cos(theta) + st * (m_forward * std::cos(phi) + m_right * std::sin(phi));
            return {m_settings.eye, glm::normalize(d)};
        }
    }
}

}  // namespace pivol
