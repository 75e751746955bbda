// The integrator interface. Integrators compute radiance along camera rays; they never start
// threads, touch files or read the clock (the render loop owns those). prepare() builds what
// the integrator needs (light caches, tables) once, before rendering, and records each built
// part in the build log.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "accel/scene_accel.h"
#include "core/base/build_log.h"
#include "core/base/rng.h"

namespace pivol {

class Integrator {
public:
    virtual ~Integrator() = default;
    virtual std::string name() const = 0;
    virtual void prepare(const Scene& scene, const SceneAccel& accel, BuildLog& log) = 0;
    // Radiance arriving at the ray origin from -ray.dir (pixel value L(x, -d_v)).
    virtual RGB radiance(const Ray& ray, SampleStream& stream) const = 0;
    // "key=value" pairs describing the parameters in effect (recorded in the EXR header).
    virtual std::string parameter_summary() const = 0;
};

// Creates the integrator named in `settings`, reading (and checking) its parameters.
// Throws InputError for an unknown name (listing the known ones) or a bad parameter.
std::unique_ptr<Integrator> create_integrator(const IntegratorSettings& settings, const std::string& scene_file);
std::vector<std::string> integrator_names();

}  // namespace pivol
