// Every delta light against the physics its interface promises (core/scene/light.h): a unit
// direction and the distance to where it is, irradiance = what it emits towards the point over
// r^2 (a point) or itself (infinitely far away), and the inverse-square law.
#include <gtest/gtest.h>

#include <memory>

#include "core/scene/lights/directional_light.h"
#include "core/scene/lights/point_light.h"

namespace pivol {
namespace {

// Each light the scene loader makes: a new one joins this list.
std::vector<std::shared_ptr<const Light>> every_light() {
    return {std::make_shared<DirectionalLight>(glm::normalize(Vec3(0.3, 1.0, -0.2)), RGB(1.0, 2.0, 3.0)),
            std::make_shared<PointLight>(Vec3(1.0, -2.0, 4.0), RGB(5.0, 6.0, 7.0))};
}

const Vec3 k_points[] = {Vec3(0.0), Vec3(3.0, 1.0, -2.0), Vec3(-10.0, 0.5, 40.0)};

TEST(Light, ArrivalIsWhatItEmitsTowardsThePointSpreadOverTheDistance) {
    for (const auto& light : every_light())
        for (const Vec3& p : k_points) {
            const LightArrival a = light->arrival(p);
            EXPECT_NEAR(glm::length(a.to_light), 1.0, 1e-15);
            const RGB emitted = light->emitted(-a.to_light);
            if (const std::optional<Vec3> at = light->position()) {
                EXPECT_NEAR(a.distance, glm::length(*at - p), 1e-12);
                EXPECT_NEAR(glm::length(p + a.distance * a.to_light - *at), 0.0, 1e-12);
                for (int c = 0; c < 3; ++c)
                    EXPECT_NEAR(a.irradiance[c], emitted[c] / (a.distance * a.distance), 1e-15 * emitted[c]);
            } else {
                EXPECT_EQ(a.distance, k_infinity);
                EXPECT_EQ(a.irradiance, emitted);
                EXPECT_EQ(a.to_light, light->arrival(Vec3(0.0)).to_light);  // the same from everywhere
            }
        }
}

TEST(Light, PointLightFollowsTheInverseSquareLaw) {
    const PointLight lamp(Vec3(0, 0, 2), RGB(8.0));
    EXPECT_NEAR(lamp.arrival(Vec3(0, 0, 1)).irradiance.r, 8.0, 1e-15);
    EXPECT_NEAR(lamp.arrival(Vec3(0, 0, 0)).irradiance.r, 2.0, 1e-15);
    EXPECT_NEAR(lamp.arrival(Vec3(0, 0, -2)).irradiance.r, 0.5, 1e-15);
    EXPECT_EQ(lamp.arrival(Vec3(0, 0, 0)).to_light, Vec3(0, 0, 1));
    EXPECT_TRUE(lamp.arrival(Vec3(0, 0, 2)).irradiance.is_black());  // at the light itself: undefined, none
}

TEST(Light, DirectionalLightIsTheSameEverywhere) {
    const DirectionalLight sun(Vec3(0, 1, 0), RGB(3.0));
    for (const Vec3& p : k_points) {
        EXPECT_EQ(sun.arrival(p).to_light, Vec3(0, 1, 0));
        EXPECT_EQ(sun.arrival(p).irradiance, RGB(3.0));
    }
    EXPECT_FALSE(sun.position());
}

}  // namespace
}  // namespace pivol
