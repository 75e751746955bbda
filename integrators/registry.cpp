// The one table that maps integrator names to their factories: adding an integrator is its
// own files plus one line here.
#include <functional>
#include <map>

#include "integrators/diffusion/diffusion.h"
#include "integrators/direct.h"
#include "integrators/integrator.h"
#include "integrators/mc_diffusion.h"
#include "integrators/mc_raymarch.h"
#include "integrators/pi_wkb/pi_wkb.h"
#include "integrators/volpath.h"

namespace pivol {

namespace {
using Factory = std::function<std::unique_ptr<Integrator>(Parameters&)>;
const std::map<std::string, Factory>& factories() {
    static const std::map<std::string, Factory> table = {
        {"diffusion", [](Parameters& p) { return std::make_unique<DiffusionIntegrator>(p); }},
        {"direct", [](Parameters& p) { return std::make_unique<DirectIntegrator>(p); }},
        {"mc-diffusion", [](Parameters& p) { return std::make_unique<McDiffusionIntegrator>(p); }},
        {"mc-raymarch", [](Parameters& p) { return std::make_unique<McRaymarchIntegrator>(p); }},
        {"hybrid", [](Parameters& p) { return std::make_unique<PiWkbIntegrator>(p, "hybrid"); }},
        {"pi-wkb", [](Parameters& p) { return std::make_unique<PiWkbIntegrator>(p, "pi-wkb"); }},
        {"volpath", [](Parameters& p) { return std::make_unique<VolPathIntegrator>(p); }},
    };
    return table;
}
}  // namespace

std::vector<std::string> integrator_names() {
    std::vector<std::string> names;
    for (const auto& [name, f] : factories()) names.push_back(name);
    return names;
}

std::unique_ptr<Integrator> create_integrator(const IntegratorSettings& settings, const std::string& scene_file) {
    const auto it = factories().find(settings.name);
    if (it == factories().end()) {
        std::string known;
        for (const auto& n : integrator_names()) known += (known.empty() ? "" : ", ") + n;
        throw InputError(scene_file, settings.pointer + "/type",
                         "unknown integrator \"" + settings.name + "\"; known integrators: " + known);
    }
    JsonReader reader(settings.params, scene_file, settings.pointer);
    Parameters params(reader);
    std::unique_ptr<Integrator> integrator = it->second(params);
    reader.finish();
    integrator->m_parameter_summary = params.summary();
    return integrator;
}

std::vector<ParameterDescription> integrator_parameters(const std::string& name) {
    const auto it = factories().find(name);
    if (it == factories().end()) return {};
    const Json defaults = Json::object();
    JsonReader reader(defaults, "", "/integrator");
    Parameters params(reader);
    it->second(params);
    return params.descriptions();
}

}  // namespace pivol
