// The one table of integrators: each one's name, its factory and the scenes `pivol compare`
// measures it on by default. Adding an integrator is its own files plus one line here.
#include <algorithm>
#include <functional>

#include "integrators/diffusion/diffusion.h"
#include "integrators/diffusion/grid_diffusion.h"
#include "integrators/direct/direct.h"
#include "integrators/interface/integrator.h"
#include "integrators/mc_diffusion.h"
#include "integrators/mc_raymarch.h"
#include "integrators/mc_similarity.h"
#include "integrators/pi_wkb/pi_wkb.h"
#include "integrators/volpath.h"

namespace pivol {

namespace {

// Which scenes `pivol compare` measures an integrator on when it is not told which.
enum class Compared { never, always, where_an_object_diffuses };

struct Entry {
    std::string name;
    std::function<std::unique_ptr<Integrator>(Parameters&)> create;
    Compared compared;
};

// In the order compare's report lists them.
const std::vector<Entry>& entries() {
    static const std::vector<Entry> table = {
        {"direct", [](Parameters& p) { return std::make_unique<DirectIntegrator>(p); }, Compared::always},
        {"pi-wkb", [](Parameters& p) { return std::make_unique<PiWkbIntegrator>(p, "pi-wkb"); }, Compared::always},
        {"hybrid", [](Parameters& p) { return std::make_unique<PiWkbIntegrator>(p, "hybrid"); }, Compared::always},
        // Where nothing diffuses, mc-diffusion is volpath itself, which would only be rendered twice.
        {"mc-diffusion", [](Parameters& p) { return std::make_unique<McDiffusionIntegrator>(p); },
         Compared::where_an_object_diffuses},
        {"mc-similarity", [](Parameters& p) { return std::make_unique<McSimilarityIntegrator>(p); },
         Compared::where_an_object_diffuses},
        {"volpath", [](Parameters& p) { return std::make_unique<VolPathIntegrator>(p); }, Compared::always},
        {"mc-raymarch", [](Parameters& p) { return std::make_unique<McRaymarchIntegrator>(p); }, Compared::always},
        {"diffusion", [](Parameters& p) { return std::make_unique<DiffusionIntegrator>(p); }, Compared::never},
    };
    return table;
}

const Entry* find_entry(const std::string& name) {
    for (const Entry& e : entries())
        if (e.name == name) return &e;
    return nullptr;
}

bool some_object_diffuses(const Scene& scene) {
    for (size_t region = 0; region < scene.regions.size(); ++region)
        if (grid_diffusion_serves(scene, int(region))) return true;
    return false;
}

}  // namespace

std::vector<std::string> integrator_names() {
    std::vector<std::string> names;
    for (const Entry& e : entries()) names.push_back(e.name);
    std::sort(names.begin(), names.end());
    return names;
}

std::vector<std::string> compared_by_default(const Scene& scene) {
    std::vector<std::string> names;
    for (const Entry& e : entries())
        if (e.compared == Compared::always ||
            (e.compared == Compared::where_an_object_diffuses && some_object_diffuses(scene)))
            names.push_back(e.name);
    return names;
}

std::string compared_by_default_description() {
    std::string text;
    for (const Entry& e : entries()) {
        if (e.compared == Compared::never) continue;
        text += (text.empty() ? "" : ", ") + e.name;
        if (e.compared == Compared::where_an_object_diffuses) text += " (where an object diffuses)";
    }
    return text;
}

std::unique_ptr<Integrator> create_integrator(const IntegratorSettings& settings, const std::string& scene_file) {
    const Entry* entry = find_entry(settings.name);
    if (!entry) {
        std::string known;
        for (const auto& n : integrator_names()) known += (known.empty() ? "" : ", ") + n;
        throw InputError(scene_file, settings.pointer + "/type",
                         "unknown integrator \"" + settings.name + "\"; known integrators: " + known);
    }
    JsonReader reader(settings.params, scene_file, settings.pointer);
    Parameters params(reader);
    std::unique_ptr<Integrator> integrator = entry->create(params);
    reader.finish();
    integrator->m_parameter_summary = params.summary();
    return integrator;
}

std::vector<ParameterDescription> integrator_parameters(const std::string& name) {
    const Entry* entry = find_entry(name);
    if (!entry) return {};
    const Json defaults = Json::object();
    JsonReader reader(defaults, "", "/integrator");
    Parameters params(reader);
    entry->create(params);
    return params.descriptions();
}

}  // namespace pivol
