// The integrator interface. Integrators compute radiance along camera rays; radiance() never
// starts threads, touches files or reads the clock (the render loop owns those). prepare()
// builds what the integrator needs (light caches, tables) once, before rendering, and records
// each built part, with the time it took, in the build log. Parameters are declared once, in
// the constructor (parameters.h).
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "core/base/rng.h"
#include "core/base/scratch.h"
#include "integrators/interface/parameters.h"
#include "integrators/interface/prepare_context.h"

namespace pivol {

class Integrator {
public:
    virtual ~Integrator() = default;
    virtual std::string name() const = 0;
    virtual void prepare(const PrepareContext& context) = 0;
    // Radiance arriving at the ray origin from -ray.dir (pixel value L(x, -d_v)); the buffers it
    // needs for the moment come from the calling task's scratch.
    virtual RGB radiance(const Ray& ray, SampleStream& stream, Scratch& scratch) const = 0;
    // "key=value" pairs of the parameters in effect (recorded in the EXR header).
    const std::string& parameter_summary() const { return m_parameter_summary; }

private:
    friend std::unique_ptr<Integrator> create_integrator(const IntegratorSettings&, const std::string&);
    std::string m_parameter_summary;
};

// Creates the integrator named in `settings`, reading (and checking) its parameters.
// Throws InputError for an unknown name (listing the known ones) or a bad parameter.
std::unique_ptr<Integrator> create_integrator(const IntegratorSettings& settings, const std::string& scene_file);
// Every registered name, sorted.
std::vector<std::string> integrator_names();
// The integrators `pivol compare` measures on `scene` when not told which, in its report's order.
std::vector<std::string> compared_by_default(const Scene& scene);
// That list for --help: the names, with the condition of those measured on some scenes only.
std::string compared_by_default_description();
// The parameters integrator `name` declares, in order (for docs/integrators.md and --help).
std::vector<ParameterDescription> integrator_parameters(const std::string& name);

}  // namespace pivol
