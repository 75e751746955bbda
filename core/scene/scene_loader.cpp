// Scene file parsing and validation. The format is documented field by field in
// docs/scene-format.md; every error names the file and the JSON pointer of the value.
#include "core/scene/scene_loader.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "core/base/content_hash.h"
#include "core/base/input_file.h"
#include "core/base/memory_budget.h"
#include "core/base/nearest_name.h"
#include "core/base/number_text.h"
#include "core/image/film.h"
#include "core/media/constant_density.h"
#include "core/media/grid_density.h"
#include "core/media/grid_sources.h"
#include "core/media/measured_media.h"
#include "core/media/slab_reflectance.h"
#include "core/scene/lights/directional_light.h"
#include "core/scene/lights/point_light.h"
#include "core/scene/materials/diffuse_material.h"
#include "core/scene/pbrt/pbrt_scene_reader.h"

namespace pivol {

namespace fs = std::filesystem;

namespace {

constexpr long k_max_dimension = 65536;

// The integrator's name and its parameters; the parameters themselves are checked by the
// integrator (registry.cpp).
IntegratorSettings parse_integrator_settings(JsonReader& root) {
    IntegratorSettings settings;
    if (!root.has("integrator")) return settings;
    JsonReader integrator = root.object("integrator");
    settings.name = integrator.string("type");
    settings.params = integrator.json();
    settings.params.erase("type");
    settings.pointer = "/integrator";
    return settings;
}
constexpr long k_max_spp = 1 << 24;

// The length of one scene unit (a choice of "units") in millimetres, the unit of measured media.
double millimetres_per_unit(const std::string& units) {
    static const std::map<std::string, double> k_lengths = {{"nm", 1e-6}, {"um", 1e-3}, {"mm", 1.0},  {"cm", 10.0},
                                                            {"m", 1e3},   {"km", 1e6},  {"in", 25.4}, {"ft", 304.8}};
    return k_lengths.at(units);
}

class SceneParser {
public:
    SceneParser(const Json& root, std::string file) : m_root(root, file, ""), m_file(std::move(file)) {
        m_dir = fs::path(m_file).parent_path();
    }

    Scene parse() {
        Scene s;
        parse_into(s);
        s.input_files = m_inputs;
        return s;
    }

private:
    void parse_into(Scene& s) {
        s.file = m_file;
        m_root.integer("version", 1, 1, 1);
        s.units = m_root.choice("units", {"nm", "um", "mm", "cm", "m", "km", "in", "ft"}, std::string("m"));
        m_millimetres_per_unit = millimetres_per_unit(s.units);
        s.seed = uint64_t(m_root.integer("seed", 0, 0, 2147483647));
        {
            JsonReader film = m_root.object("film");
            s.film = parse_film(film);
        }
        {
            JsonReader cam = m_root.object("camera");
            s.camera = parse_camera(cam);
        }
        for (JsonReader& m : m_root.array_of_objects("media")) s.media.push_back(parse_medium(m, s.media));
        for (JsonReader& sh : m_root.array_of_objects("shapes")) s.shapes.push_back(parse_shape(sh, s.media));
        check_dielectrics_apart(s);
        for (JsonReader& l : m_root.array_of_objects("lights")) parse_light(l, s);
        s.integrator = parse_integrator_settings(m_root);
        m_root.finish();
        build_regions(s);
    }

    FilmSettings parse_film(JsonReader& r) {
        FilmSettings f;
        f.width = r.integer("width", {}, 1, k_max_dimension);
        f.height = r.integer("height", {}, 1, k_max_dimension);
        f.aovs = r.boolean("aovs", false);
        f.denoise = r.boolean("denoise", false);
        if (f.denoise && !f.aovs)
            r.fail("denoise", "the denoiser reads the feature buffers: set film.aovs to true as well (--denoise does)");
        if (const auto why = memory_shortfall(Film::estimate_peak_bytes(f.width, f.height, f.aovs)))
            r.fail("width",
                   "the film of " + std::to_string(f.width) + " x " + std::to_string(f.height) + " pixels " + *why);
        f.spp = r.integer("spp", 16, 1, k_max_spp);
        if (f.denoise && f.spp < 2)
            r.fail("spp", "the denoiser needs 2 samples per pixel or more (an even- and an odd-indexed one)");
        f.output = r.string("output", std::string("out/image.exr"));
        if (f.output.empty()) r.fail("output", "the output path is empty");
        f.png = r.string("png", std::string());
        f.exposure = r.number("exposure", 0.0, -64.0, 64.0);
        f.noise_threshold = r.number("noise_threshold", 0.0, 0.0, 1.0);
        r.finish();
        return f;
    }

    CameraSettings parse_camera(JsonReader& r) {
        CameraSettings c;
        const std::string type =
            r.choice("type", {"pinhole", "orthographic", "equirectangular"}, std::string("pinhole"));
        c.type = type == "pinhole"        ? CameraType::pinhole
                 : type == "orthographic" ? CameraType::orthographic
                                          : CameraType::equirectangular;
        c.eye = within_reach(r, "eye", r.vec3("eye"));
        c.look_at = within_reach(r, "look_at", r.vec3("look_at"));
        c.up = r.unit_vec3("up", Vec3(0, 1, 0));
        c.mirror_x = r.boolean("mirror_x", false);
        const Vec3 forward = c.look_at - c.eye;
        if (!(glm::length(forward) > 0.0)) r.fail("look_at", "look_at equals eye; the view direction is undefined");
        if (glm::length(glm::cross(glm::normalize(forward), c.up)) < 1e-9)
            r.fail("up", "up is parallel to the view direction");
        if (c.type == CameraType::pinhole) {
            c.fov_y_deg = r.number("fov_y", 45.0);
            if (!(c.fov_y_deg > 0.0 && c.fov_y_deg < 180.0))
                r.fail("fov_y", "expected a field of view in (0, 180) degrees");
        }
        if (c.type == CameraType::orthographic) {
            c.view_height = r.positive("view_height");
            within_reach(r, "view_height", Vec3(c.view_height));
        }
        r.finish();
        return c;
    }

    PhaseFunction parse_phase(JsonReader& r) {
        const std::string type =
            r.choice("phase", {"isotropic", "henyey_greenstein", "gaussian"}, std::string("isotropic"));
        if (type == "henyey_greenstein") {
            // |g| = 1 is a delta function, not a density: reject it (pbrt-v4#333 NaNs).
            return PhaseFunction(HenyeyGreensteinPhase{r.number("g", {}, -0.999999, 0.999999)});
        }
        if (type == "gaussian") return PhaseFunction(GaussianPhase(r.number("mu", {}, 1e-4, 10.0)));
        return PhaseFunction(IsotropicPhase{});
    }

    // The medium's coefficients (per unit length, or per unit density in a grid) in one of four
    // forms: sigma_a and sigma_s; albedo and sigma_t; reflectance and mfp, the colour a user sees
    // and how far light travels, inverted with `phase` (docs/physics.md 4.6); or a measured
    // preset with an optional scale.
    Coefficients parse_coefficients(JsonReader& r, const PhaseFunction& phase) {
        const std::vector<std::vector<std::string>> forms = {
            {"sigma_a", "sigma_s"}, {"albedo", "sigma_t"}, {"reflectance", "mfp"}, {"preset", "scale"}};
        int given = -1;
        for (int f = 0; f < int(forms.size()); ++f)
            for (const std::string& key : forms[f])
                if (r.has(key)) {
                    if (given >= 0 && given != f)
                        r.fail(key,
                               "give one of sigma_a and sigma_s, albedo and sigma_t, reflectance and mfp, or "
                               "preset, not " +
                                   forms[given][0] + " and " + key);
                    given = f;
                }
        if (given == 1) {
            const RGB albedo = r.rgb("albedo");
            for (int c = 0; c < 3; ++c)
                if (albedo[c] > 1.0) r.fail("albedo", "albedo must lie in [0, 1]");
            const RGB sigma_t = r.rgb("sigma_t");
            return {sigma_t * (RGB(1.0) - albedo), sigma_t * albedo};
        }
        if (given == 2) return coefficients_from_reflectance(r, phase);
        if (given == 3) return measured_coefficients(r, phase);
        return {r.rgb("sigma_a"), r.rgb("sigma_s")};
    }

    // The single-scattering albedo whose semi-infinite medium reflects `reflectance` of diffuse
    // light (slab_reflectance.h), per channel, and sigma_t = 1 / mfp.
    Coefficients coefficients_from_reflectance(JsonReader& r, const PhaseFunction& phase) {
        check_invertible(r, phase);
        if (r.has("reflectance") && r.json()["reflectance"].is_object())
            r.fail("reflectance", "a reflectance texture needs a homogeneous medium (a grid's albedo varies already)");
        const RGB reflectance = r.rgb("reflectance"), mfp = r.rgb("mfp");
        RGB albedo;
        for (int c = 0; c < 3; ++c) {
            if (!(reflectance[c] < 1.0)) r.fail("reflectance", "reflectance must lie in [0, 1)");
            if (!(mfp[c] > 0.0)) r.fail("mfp", "the mean free path must be positive");
            // A grey reflectance is inverted once (each inversion solves the half-space ~10 times).
            albedo[c] = c > 0 && reflectance[c] == reflectance[c - 1]
                            ? albedo[c - 1]
                            : albedo_for_diffuse_reflectance(reflectance[c], phase.mean_cosine());
        }
        const RGB sigma_t = RGB(1.0) / mfp;
        return {sigma_t * (RGB(1.0) - albedo), sigma_t * albedo};
    }

    void check_invertible(JsonReader& r, const PhaseFunction& phase) {
        if (std::holds_alternative<GaussianPhase>(phase.kind()))
            r.fail("reflectance",
                   "reflectance and mfp are inverted for Henyey-Greenstein scattering: use the "
                   "isotropic or henyey_greenstein phase function, or give sigma_a and sigma_s");
    }

    // A reflectance texture and mfp: every texel inverted as coefficients_from_reflectance
    // inverts one colour (through a table of the forward map, slab_reflectance.h), into the
    // texture of single-scattering albedos that paths take where they enter (medium.h); the
    // coefficients are those of the texels' mean albedo.
    std::pair<Coefficients, std::shared_ptr<const ImageTexture>> textured_appearance(JsonReader& r,
                                                                                     const PhaseFunction& phase) {
        check_invertible(r, phase);
        if (!r.has("mfp")) r.fail("reflectance", "a reflectance texture needs \"mfp\" beside it");
        JsonReader t = r.object("reflectance");
        const std::shared_ptr<const ImageTexture> reflectance = parse_texture(t);
        if (!(reflectance->max_value().max() < 1.0))
            t.fail("texture", "the texture's reflectance reaches " + number_text(reflectance->max_value().max()) +
                                  "; reflectance must lie in [0, 1): scale it below 1");
        const RGB mfp = r.rgb("mfp");
        for (int c = 0; c < 3; ++c)
            if (!(mfp[c] > 0.0)) r.fail("mfp", "the mean free path must be positive");
        const DiffuseReflectanceInverse inverse(phase.mean_cosine());
        std::shared_ptr<const ImageTexture> albedos = reflectance->mapped([&](const RGB& texel) {
            return RGB(inverse.albedo(texel[0]), inverse.albedo(texel[1]), inverse.albedo(texel[2]));
        });
        const RGB sigma_t = RGB(1.0) / mfp, mean = albedos->mean();
        return {Coefficients{sigma_t * (RGB(1.0) - mean), sigma_t * mean}, std::move(albedos)};
    }

    // A medium of measured_media.h: its reduced scattering de-reduced with the phase function's
    // mean cosine (sigma_s = sigma'_s / (1 - g)), converted from per millimetre to per scene unit,
    // times `scale`.
    Coefficients measured_coefficients(JsonReader& r, const PhaseFunction& phase) {
        const std::string name = r.string("preset");
        const MeasuredMedium* measured = find_measured_medium(name);
        if (!measured) {
            const std::vector<std::string> near = nearest_names(name, measured_medium_names(), 3);
            r.fail("preset", "unknown measured medium \"" + name + "\"; " +
                                 (near.empty() ? "the presets are " + joined_names(measured_medium_names())
                                               : "did you mean " + joined_names(near) + "?"));
        }
        const double scale = r.number("scale", 1.0, 0.0, 1e12) * m_millimetres_per_unit;
        return {measured->sigma_a * scale, measured->reduced_sigma_s / (1.0 - phase.mean_cosine()) * scale};
    }

    static std::string joined_names(const std::vector<std::string>& names) {
        std::string text;
        for (const std::string& n : names) text += (text.empty() ? "" : ", ") + n;
        return text;
    }

    // The object's "transform", or the identity without one.
    Mat4 optional_transform(JsonReader& r) {
        if (!r.has("transform")) return Mat4(1.0);
        JsonReader t = r.object("transform");
        const Mat4 xf = parse_transform_object(t);
        t.finish();
        return xf;
    }

    Mat4 parse_transform_object(JsonReader& r) {
        if (r.has("matrix")) return parse_matrix(r);
        Mat4 m(1.0);
        const Vec3 t = r.vec3("translate", Vec3(0.0));
        Vec3 scale(1.0);
        if (r.has("scale") && r.json()["scale"].is_number())
            scale = Vec3(r.positive("scale"));
        else
            scale = r.vec3("scale", Vec3(1.0));
        for (int a = 0; a < 3; ++a)
            if (!(scale[a] > 0.0)) r.fail("scale", "scale factors must be positive");
        m = glm::translate(m, t);
        if (r.has("rotate")) m = m * Mat4(parse_rotation(r, "rotate"));
        return glm::scale(m, scale);
    }

    // "matrix": 16 numbers, the rows of an affine 4 x 4 matrix (the last row 0 0 0 1), instead
    // of translate, rotate and scale.
    Mat4 parse_matrix(JsonReader& r) {
        for (const char* key : {"translate", "rotate", "scale"})
            if (r.has(key)) r.fail(key, "give either \"matrix\" or translate, rotate and scale, not both");
        const Json& rows = r.raw("matrix");
        if (!rows.is_array() || rows.size() != 16 ||
            !std::all_of(rows.begin(), rows.end(), [](const Json& v) { return v.is_number(); }))
            r.fail("matrix", "expected 16 numbers, the matrix's rows one after another");
        Mat4 m;
        for (int row = 0; row < 4; ++row)
            for (int col = 0; col < 4; ++col) m[col][row] = rows[size_t(row * 4 + col)].get<double>();
        for (int col = 0; col < 4; ++col)
            if (!is_finite(Vec3(m[col])) || !std::isfinite(m[col][3])) r.fail("matrix", "the numbers must be finite");
        if (m[0][3] != 0.0 || m[1][3] != 0.0 || m[2][3] != 0.0 || m[3][3] != 1.0)
            r.fail("matrix", "the last row must be 0 0 0 1 (affine)");
        if (!(std::abs(glm::determinant(Mat3(m))) > 1e-300)) r.fail("matrix", "the matrix is singular");
        return m;
    }

    // [axis_x, axis_y, axis_z, degrees]: a right-handed rotation about the axis (any length).
    Mat3 parse_rotation(JsonReader& r, const std::string& key) {
        const Json& rot = r.raw(key);
        if (!rot.is_array() || rot.size() != 4 ||
            !std::all_of(rot.begin(), rot.end(), [](const Json& v) { return v.is_number(); }))
            r.fail(key, "expected [axis_x, axis_y, axis_z, degrees]");
        const Vec3 axis(rot[0].get<double>(), rot[1].get<double>(), rot[2].get<double>());
        const double degrees = rot[3].get<double>();
        if (!is_finite(axis) || !std::isfinite(degrees)) r.fail(key, "the rotation's numbers must be finite");
        if (!(glm::length(axis) > 0.0)) r.fail(key, "the rotation axis is zero");
        return Mat3(glm::rotate(Mat4(1.0), degrees * k_pi / 180.0, glm::normalize(axis)));
    }

    Medium parse_medium(JsonReader& r, const std::vector<Medium>& earlier) {
        const std::string name = r.string("name");
        for (const auto& m : earlier)
            if (m.name() == name) r.fail("name", "a medium named \"" + name + "\" is already defined");
        const std::string type = r.choice("type", {"homogeneous", "vdb", "noise", "grid"});
        PhaseFunction phase = parse_phase(r);
        if (type == "homogeneous") {
            if (r.has("reflectance") && r.json()["reflectance"].is_object()) {
                auto [sigma, albedos] = textured_appearance(r, phase);
                r.finish();
                return Medium(name, phase, sigma, std::make_shared<ConstantDensity>(), std::move(albedos));
            }
            const Coefficients sigma = parse_coefficients(r, phase);
            r.finish();
            return Medium(name, phase, sigma, std::make_shared<ConstantDensity>());
        }
        const double scale = r.number("density_scale", 1.0, 0.0, 1e12);
        Coefficients sigma = parse_coefficients(r, phase);
        sigma.sigma_a *= scale;
        sigma.sigma_s *= scale;
        std::shared_ptr<const DensityGrid> grid;
        std::string source;
        const auto start = std::chrono::steady_clock::now();
        if (type == "vdb") {
            const std::string file = r.string("file");
            const std::string grid_name = r.string("grid", std::string("density"));
            const BadVoxelPolicy policy = r.choice("bad_voxels", {"reject", "clamp"}, std::string("reject")) == "clamp"
                                              ? BadVoxelPolicy::clamp
                                              : BadVoxelPolicy::reject;
            const Mat4 xf = optional_transform(r);
            r.finish();
            grid = load_vdb_density(resolve(file), grid_name, xf, policy, m_file, r.pointer("file"));
            within_reach(r, r.has("transform") ? "transform" : "file", grid->world_aabb(), "the grid's box");
            source = "vdb " + file + ":" + grid_name;
        } else if (type == "grid") {
            grid = parse_dense_grid(r);
            source = "grid of " + std::to_string(grid->dims().x - 2) + " x " + std::to_string(grid->dims().y - 2) +
                     " x " + std::to_string(grid->dims().z - 2) + " voxels";
        } else {
            NoiseParams p;
            p.box.lo = r.vec3("box_min", Vec3(-1.0));
            p.box.hi = r.vec3("box_max", Vec3(1.0));
            if (p.box.empty() || !(p.box.extent().x > 0 && p.box.extent().y > 0 && p.box.extent().z > 0))
                r.fail("box_max", "box_max must exceed box_min on every axis");
            within_reach(r, "box_min", p.box.lo);
            within_reach(r, "box_max", p.box.hi);
            p.resolution = r.integer("resolution", 64, 2, 512);  // 512^3 floats: 0.5 GB
            p.octaves = r.integer("octaves", 4, 1, 12);
            p.frequency = r.positive("frequency", 4.0);
            p.coverage = r.number("coverage", 0.5, 0.0, 1.0);
            p.sharpness = r.positive("sharpness", 3.0);
            p.seed = uint64_t(r.integer("seed", 1, 0, 2147483647));
            r.finish();
            grid = bake_noise_density(p);
            source = "noise (baked " + std::to_string(p.resolution) + "^3)";
        }
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        return Medium(name, phase, sigma, std::make_shared<GridDensity>(std::move(grid), source, seconds));
    }

    // A "grid" medium's voxels, given in the scene as pbrt-v4's "uniformgrid" gives them:
    // "resolution" [nx, ny, nz], "density" (nx ny nz numbers, x fastest), filling the box
    // "box_min" to "box_max" (voxel centres half a voxel inside it) placed by "transform".
    std::shared_ptr<const DensityGrid> parse_dense_grid(JsonReader& r) {
        const Json& resolution = r.raw("resolution");
        glm::ivec3 n;
        if (!resolution.is_array() || resolution.size() != 3) r.fail("resolution", "expected [nx, ny, nz]");
        for (int a = 0; a < 3; ++a) {
            if (!resolution[a].is_number_integer() || resolution[a].get<long>() < 1 || resolution[a].get<long>() > 4096)
                r.fail("resolution", "each count must be an integer in [1, 4096]");
            n[a] = resolution[a].get<int>();
        }
        const Json& density = r.raw("density");
        const uint64_t voxels = uint64_t(n.x) * uint64_t(n.y) * uint64_t(n.z);
        if (!density.is_array() || density.size() != voxels)
            r.fail("density", "expected " + std::to_string(voxels) + " numbers (nx ny nz), got " +
                                  (density.is_array() ? std::to_string(density.size()) : std::string("no array")));
        for (size_t i = 0; i < density.size(); ++i)
            if (!density[i].is_number() || !(density[i].get<double>() >= 0.0) ||
                !std::isfinite(density[i].get<double>()))
                r.fail("density", "entry " + std::to_string(i) + " is not a finite, non-negative number");
        Bounds3 box{r.vec3("box_min", Vec3(0.0)), r.vec3("box_max", Vec3(1.0))};
        if (!(box.hi.x > box.lo.x && box.hi.y > box.lo.y && box.hi.z > box.lo.z))
            r.fail("box_max", "box_max must exceed box_min on every axis");
        const Mat4 xf = optional_transform(r);
        r.finish();
        std::shared_ptr<const DensityGrid> grid = dense_density_in_box(
            n, box, xf, [&](int i, int j, int k) { return density[(size_t(k) * n.y + j) * n.x + i].get<float>(); },
            m_file + ": " + r.pointer("density"));
        within_reach(r, r.has("transform") ? "transform" : "box_max", grid->world_aabb(), "the grid's box");
        return grid;
    }

    int find_medium(JsonReader& r, const std::string& key, const std::vector<Medium>& media) {
        const std::string name = r.string(key);
        for (size_t i = 0; i < media.size(); ++i)
            if (media[i].name() == name) return int(i);
        std::string names;
        for (const auto& m : media) names += (names.empty() ? "" : ", ") + m.name();
        r.fail(key, "no medium named \"" + name + "\"; media defined: " + (names.empty() ? "none" : names));
    }

    using Material = decltype(Shape::material);

    // A surface's material: one line per type. An opaque surface cannot bound a medium.
    Material parse_material(JsonReader& shape, bool has_interior) {
        JsonReader m = shape.object("material");
        const std::string type = m.choice("type", {"diffuse", "dielectric"});
        Material material = type == "dielectric" ? parse_dielectric(m) : Material(parse_diffuse(m));
        m.finish();
        if (has_interior && std::holds_alternative<std::shared_ptr<const OpaqueSurface>>(material))
            shape.fail("material", "an opaque (" + type +
                                       ") surface cannot bound a medium; remove \"material\" to make the "
                                       "boundary index-matched");
        return material;
    }

    // A dielectric of ior 1 is no interface at all: it is kept as an index-matched boundary, so
    // that it renders exactly as one.
    Material parse_dielectric(JsonReader& m) {
        const double ior = m.positive("ior");  // finite: every number read is
        const double roughness = m.number("roughness", 0.0, 0.0, 1.0);
        if (ior == 1.0) return std::monostate{};
        return DielectricMaterial{ior, roughness};
    }

    std::shared_ptr<const OpaqueSurface> parse_diffuse(JsonReader& m) {
        if (m.has("reflectance") && m.json()["reflectance"].is_object()) {
            JsonReader t = m.object("reflectance");
            std::shared_ptr<const ImageTexture> texture = parse_texture(t);
            if (texture->max_value().max() > 1.0)
                t.fail("texture", "the texture's reflectance exceeds 1 (" + number_text(texture->max_value().max()) +
                                      "); scale it below 1");
            return std::make_shared<DiffuseMaterial>(RGB(0.5), std::move(texture));
        }
        const RGB reflectance = m.rgb("reflectance", RGB(0.5));
        for (int c = 0; c < 3; ++c)
            if (reflectance[c] > 1.0) m.fail("reflectance", "reflectance must lie in [0, 1]");
        return std::make_shared<DiffuseMaterial>(reflectance, nullptr);
    }

    // {"texture": FILE, "wrap": "repeat" | "clamp", "scale": s}: an image over the shape's
    // texture coordinates (image_texture.h).
    std::shared_ptr<const ImageTexture> parse_texture(JsonReader& t) {
        const std::string file = t.string("texture");
        const TextureWrap wrap = t.choice("wrap", {"repeat", "clamp"}, std::string("repeat")) == "clamp"
                                     ? TextureWrap::clamp
                                     : TextureWrap::repeat;
        const double scale = t.number("scale", 1.0, 0.0, 1e12);
        t.finish();
        return load_image_texture(resolve(file), wrap, scale, m_file, t.pointer("texture"));
    }

    // Dielectrics may not nest or overlap: the ior at a crossing would then depend on the
    // stack of dielectrics around it, which volpath does not track. Boxes that overlap are
    // refused, a conservative test (two disjoint shapes may have overlapping boxes).
    void check_dielectrics_apart(const Scene& s) {
        for (size_t i = 0; i < s.shapes.size(); ++i)
            for (size_t j = 0; j < i; ++j) {
                if (!s.shapes[i].dielectric() || !s.shapes[j].dielectric()) continue;
                const Bounds3& a = s.shapes[i].bounds;
                const Bounds3& b = s.shapes[j].bounds;
                if (!(glm::all(glm::lessThan(a.lo, b.hi)) && glm::all(glm::lessThan(b.lo, a.hi)))) continue;
                const std::string message = "dielectric shape " + std::to_string(i) +
                                            "'s bounding box overlaps dielectric shape " + std::to_string(j) +
                                            "'s; nested or intersecting dielectrics are not supported";
                throw InputError(m_file, "/shapes/" + std::to_string(i) + "/material", message);
            }
    }

    Shape parse_shape(JsonReader& r, const std::vector<Medium>& media) {
        Shape s;
        s.name = r.string("name", std::string());
        const std::string type = r.choice("type", {"sphere", "mesh", "box"});
        if (r.has("interior")) s.interior_medium = find_medium(r, "interior", media);
        s.interior_textured = s.interior_medium >= 0 && media[s.interior_medium].textured();
        if (r.has("material")) s.material = parse_material(r, s.interior_medium >= 0);
        if (type == "sphere") {
            s.type = ShapeType::sphere;
            s.center = r.vec3("center", Vec3(0.0));
            s.radius = r.positive("radius");
            if (r.has("rotation")) s.sphere_rotation = parse_rotation(r, "rotation");
            s.bounds = {s.center - Vec3(s.radius), s.center + Vec3(s.radius)};
        } else if (type == "box") {
            s.type = ShapeType::box;
            const Vec3 lo = r.vec3("min"), hi = r.vec3("max");
            if (!(hi.x > lo.x && hi.y > lo.y && hi.z > lo.z)) r.fail("max", "max must exceed min on every axis");
            s.mesh = make_box_mesh(lo, hi);
        } else {
            s.type = ShapeType::mesh;
            const bool inline_mesh = r.has("vertices") || r.has("triangles");
            if (inline_mesh && r.has("file"))
                r.fail("file", "give the mesh either as a \"file\" or as \"vertices\" and \"triangles\", not both");
            const std::string mesh_key = inline_mesh ? "vertices" : "file";
            const std::string mesh_name =
                inline_mesh ? "the mesh of " + r.pointer("vertices") : "mesh \"" + r.string("file") + "\"";
            s.mesh =
                inline_mesh ? parse_inline_mesh(r) : load_mesh(resolve(r.string("file")), m_file, r.pointer("file"));
            if (r.has("transform")) {
                const Mat4 xf = optional_transform(r);
                for (Vec3& p : s.mesh.positions) p = transform_point(xf, p);
            }
            for (const Vec3& p : s.mesh.positions) s.bounds.expand(p);
            // Before the boundary's checks, which are meaningless where floats cannot resolve it.
            within_reach(r, r.has("transform") ? "transform" : mesh_key, s.bounds, "the shape's bounding box");
            // A medium's or a dielectric's inside must be closed, and its normals face outwards
            // so that a crossing tells entering from leaving.
            if (s.interior_medium >= 0 || s.dielectric())
                prepare_medium_boundary(s.mesh, m_file, r.pointer(mesh_key), mesh_name,
                                        s.interior_medium >= 0 ? "a medium" : "a dielectric");
        }
        if (s.type == ShapeType::box) {
            for (const Vec3& p : s.mesh.positions) s.bounds.expand(p);
        }
        if (s.type != ShapeType::mesh)
            within_reach(r, type == "sphere" ? "center" : "max", s.bounds, "the shape's bounding box");
        if (s.textured() && s.type != ShapeType::sphere && !s.mesh.has_uvs())
            r.fail(
                s.interior_textured ? "interior" : "material",
                (s.interior_textured ? "medium \"" + media[s.interior_medium].name() +
                                           "\" takes its albedo from a texture, which needs texture coordinates, and "
                                     : std::string("the texture needs texture coordinates, and ")) +
                    (s.type == ShapeType::box ? std::string("a box has none")
                     : r.has("file")          ? "mesh \"" + r.string("file") + "\" has none (OBJ vt, PLY u v)"
                                              : std::string("the mesh gives no \"uvs\"")));
        if (s.interior_medium < 0 && s.index_matched() && !r.has("material"))
            r.fail("", "the shape has neither an interior medium nor a material, so it would be invisible and inert");
        r.finish();
        return s;
    }

    // "vertices" (x, y, z of each vertex, one after another) and "triangles" (three vertex
    // indices each, counted from 0), as a pbrt-v4 "trianglemesh" gives them.
    TriangleMesh parse_inline_mesh(JsonReader& r) {
        const std::vector<double> xyz = number_list(r, "vertices", 3);
        const std::vector<double> corners = number_list(r, "triangles", 3);
        TriangleMesh mesh;
        for (size_t i = 0; i < xyz.size(); i += 3) mesh.positions.emplace_back(xyz[i], xyz[i + 1], xyz[i + 2]);
        for (size_t i = 0; i < corners.size(); i += 3) {
            glm::uvec3 t;
            for (int c = 0; c < 3; ++c) {
                const double index = corners[i + c];
                if (!(index >= 0.0 && index < double(mesh.positions.size()) && index == std::floor(index)))
                    r.fail("triangles", "entry " + std::to_string(i + c) + " (" + number_text(index) +
                                            ") is not the index of one of the " +
                                            std::to_string(mesh.positions.size()) + " vertices");
                t[c] = unsigned(index);
            }
            mesh.triangles.push_back(t);
        }
        if (mesh.triangles.empty()) r.fail("triangles", "the mesh has no triangles");
        if (r.has("uvs")) {
            const std::vector<double> uvs = number_list(r, "uvs", 2);
            if (uvs.size() != 2 * mesh.positions.size())
                r.fail("uvs", "expected 2 numbers per vertex, " + std::to_string(2 * mesh.positions.size()) +
                                  " in all, got " + std::to_string(uvs.size()));
            for (const glm::uvec3& t : mesh.triangles)
                mesh.corner_uvs.push_back({Vec2(uvs[2 * t.x], uvs[2 * t.x + 1]), Vec2(uvs[2 * t.y], uvs[2 * t.y + 1]),
                                           Vec2(uvs[2 * t.z], uvs[2 * t.z + 1])});
        }
        try {
            validate_mesh(mesh);
        } catch (const std::runtime_error& e) {
            r.fail("vertices", e.what());
        }
        return mesh;
    }

    // A non-empty array of finite numbers whose length is a multiple of `group`.
    static std::vector<double> number_list(JsonReader& r, const std::string& key, size_t group) {
        const Json& list = r.raw(key);
        if (!list.is_array() || list.empty() || list.size() % group != 0)
            r.fail(key, "expected a non-empty array of numbers, " + std::to_string(group) + " per entry");
        std::vector<double> numbers;
        numbers.reserve(list.size());
        for (size_t i = 0; i < list.size(); ++i) {
            if (!list[i].is_number() || !std::isfinite(list[i].get<double>()))
                r.fail(key, "entry " + std::to_string(i) + " is not a finite number");
            numbers.push_back(list[i].get<double>());
        }
        return numbers;
    }

    void parse_light(JsonReader& r, Scene& s) {
        const std::string type = r.choice("type", {"directional", "point", "environment"});
        if (type == "directional") {
            s.lights.push_back(
                std::make_shared<DirectionalLight>(r.unit_vec3("to_light"), light_value(r, "irradiance")));
        } else if (type == "point") {
            s.lights.push_back(std::make_shared<PointLight>(within_reach(r, "position", r.vec3("position")),
                                                            light_value(r, "intensity")));
        } else {
            if (s.environment) r.fail("type", "only one environment light is allowed");
            s.environment = parse_environment(r);
        }
        r.finish();
    }

    // A uniform `radiance`, or a map `file` with its `scale` and `rotation` (environment.h).
    std::shared_ptr<const Environment> parse_environment(JsonReader& r) {
        if (!r.has("file")) {
            for (const char* key : {"scale", "rotation", "projection"})
                if (r.has(key))
                    r.fail(key, "applies to a map (\"file\"); a uniform sky is given by \"radiance\" alone");
            return std::make_shared<Environment>(light_value(r, "radiance"));
        }
        if (r.has("radiance")) r.fail("radiance", "give either a uniform \"radiance\" or a map \"file\", not both");
        const std::string file = r.string("file");
        const double scale = r.positive("scale", 1.0);
        if (scale > k_max_light_value)
            r.fail("scale", "is above " + number_text(k_max_light_value) + ", the most a light may give");
        const Mat3 rotation = r.has("rotation") ? parse_rotation(r, "rotation") : Mat3(1.0);
        const MapProjection projection =
            r.choice("projection", {"equirectangular", "equal_area"}, std::string("equirectangular")) == "equal_area"
                ? MapProjection::equal_area
                : MapProjection::equirectangular;
        return std::make_shared<Environment>(
            load_environment_map(resolve(file), scale, m_file, r.pointer("file"), projection), rotation);
    }

    // Positions beyond k_max_coordinate (scene.h) are refused, naming `key`.
    static Vec3 within_reach(JsonReader& r, const std::string& key, const Vec3& p) {
        within_reach(r, key, Bounds3{p, p}, "the position");
        return p;
    }
    static void within_reach(JsonReader& r, const std::string& key, const Bounds3& b, const std::string& what) {
        double reach = 0.0;
        for (int a = 0; a < 3; ++a) reach = std::max({reach, std::abs(b.lo[a]), std::abs(b.hi[a])});
        if (!is_finite(b.lo) || !is_finite(b.hi)) reach = k_infinity;
        if (!(reach <= k_max_coordinate))
            r.fail(key, what + " reaches " + number_text(reach) + " from the origin; a scene must lie within " +
                            number_text(k_max_coordinate) + " units of it (Embree traces in single precision)");
    }

    // A light's RGB value: non-negative and at most k_max_light_value (light.h).
    static RGB light_value(JsonReader& r, const std::string& key) {
        const RGB value = r.rgb(key);
        if (value.max() > k_max_light_value)
            r.fail(key, number_text(value.max()) + " is above " + number_text(k_max_light_value) +
                            ", the most a light may give (its samples would overflow the image's floats)");
        return value;
    }

    void build_regions(Scene& s) {
        std::vector<bool> bounded(s.media.size(), false);
        for (size_t i = 0; i < s.shapes.size(); ++i) {
            const Shape& sh = s.shapes[i];
            if (sh.interior_medium < 0) continue;
            bounded[sh.interior_medium] = true;
            s.regions.push_back({sh.interior_medium, int(i), sh.bounds});
        }
        for (size_t m = 0; m < s.media.size(); ++m) {
            if (bounded[m]) continue;
            const DensityField& field = s.media[m].density();
            if (const std::optional<Bounds3> box = field.own_bounds()) {
                s.regions.push_back({int(m), -1, *box});
            } else {
                throw InputError(m_file, "/media/" + std::to_string(m),
                                 field.kind() + " medium \"" + s.media[m].name() +
                                     "\" is not the interior of any shape; a " + field.kind() +
                                     " medium needs a boundary");
            }
        }
    }

    // Every external file the scene reads goes through here, so the content hash can cover it.
    std::string resolve(const std::string& path) {
        const fs::path p(path);
        m_inputs.push_back(p.is_absolute() ? path : (m_dir / p).string());
        return m_inputs.back();
    }

    JsonReader m_root;
    std::string m_file;
    fs::path m_dir;
    double m_millimetres_per_unit = 1000.0;  // of the scene's units
    std::vector<std::string> m_inputs;
};

void apply_override(Json& root, const std::string& assignment, const std::string& file) {
    const auto eq = assignment.find('=');
    if (eq == std::string::npos || eq == 0)
        throw InputError(file, "", "override \"" + assignment + "\" is not of the form path=value");
    std::string path = assignment.substr(0, eq);
    if (path[0] != '/') path = "/" + path;
    const std::string text = assignment.substr(eq + 1);
    Json value;
    try {
        value = Json::parse(text);
    } catch (const Json::exception&) {
        value = text;  // not JSON (or a number out of range): kept as a string
    }
    try {
        const Json::json_pointer ptr(path);
        if (!root.contains(ptr.parent_pointer()) ||
            !(root[ptr.parent_pointer()].is_object() || root[ptr.parent_pointer()].is_array()))
            throw InputError(file, path, "override target's parent does not exist in the scene");
        root[ptr] = value;
    } catch (const Json::exception& e) {
        throw InputError(file, path, std::string("cannot apply override: ") + e.what());
    }
}

// The bytes of every file the scene reads (meshes, grids), hashed once per load.
uint64_t input_files_hash(const std::vector<std::string>& input_files) {
    uint64_t hash = k_fnv_offset_basis;
    for (const std::string& path : input_files) {
        std::ifstream in(path, std::ios::binary);
        const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        hash = fnv1a(bytes, hash);
    }
    return hash;
}

// fnv1a of a scene's text and the bytes of the files it reads, as 16 hex digits.
std::string scene_hash_text(const std::string& scene_text, uint64_t inputs_hash) {
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", (unsigned long long)inputs_hash);
    const uint64_t hash = fnv1a(buf, fnv1a(scene_text));
    std::snprintf(buf, sizeof buf, "%016llx", (unsigned long long)hash);
    return buf;
}

// The compact text root.dump() writes for the object `members` (each member's own text, in
// key order), less the members `dropped`, with `film` in place of the film's.
std::string object_text(const std::map<std::string, std::string>& members, const std::string& film,
                        std::initializer_list<const char*> dropped) {
    std::string text = "{";
    for (const auto& [key, value] : members) {
        if (std::find(dropped.begin(), dropped.end(), key) != dropped.end()) continue;
        if (text.size() > 1) text += ',';
        text += Json(key).dump() + ':' + (key == "film" ? film : value);
    }
    return text + '}';
}

// A copy of `j` for people to read, with every array of more than 1,000 numbers (an inline mesh
// or grid) replaced by a note of its length.
Json abbreviated(const Json& j) {
    if (j.is_array() && j.size() > 1000 && j[0].is_number()) return "<" + std::to_string(j.size()) + " numbers>";
    if (!j.is_structured()) return j;
    Json out = j.is_array() ? Json::array() : Json::object();
    for (auto it = j.begin(); it != j.end(); ++it)
        if (j.is_array())
            out.push_back(abbreviated(*it));
        else
            out[it.key()] = abbreviated(*it);
    return out;
}

// The scene file's JSON with the command line applied: a different integrator first (which
// starts from its own defaults: the scene's parameters belong to the scene's integrator), then
// the overrides, in order.
Json resolved_root(Json root, const std::vector<std::string>& overrides, const std::string& integrator,
                   const std::string& file) {
    if (!integrator.empty() && root.is_object() &&
        !(root.contains("integrator") && root["integrator"].is_object() &&
          root["integrator"].value("type", "") == integrator))
        root["integrator"] = Json{{"type", integrator}};
    for (const auto& o : overrides) apply_override(root, o, file);
    return root;
}

// The hashes and the resolved JSON that every image header records. What the image depends on
// (sceneHash) is the scene after overrides, less the film settings that only say how many
// samples to take and where to write them, plus the bytes of every file it reads; the scene
// alone (sceneOnlyHash) is that less the integrator, the seed and the feature buffers' switch,
// which change what the file holds beside the colour, not the colour. Each member of the scene
// is written out once for both: a pbrt scene's inline grid is millions of numbers.
void record_provenance(Scene& s, const Json& root) {
    std::map<std::string, std::string> members;
    for (const auto& [key, value] : root.items()) members[key] = key == "film" ? std::string() : value.dump();
    const auto film_without = [&](std::initializer_list<const char*> keys) {
        if (!root.contains("film") || !root["film"].is_object()) return root.value("film", Json()).dump();
        Json film = root["film"];
        for (const char* key : keys) film.erase(key);
        return film.dump();
    };
    s.content_hash = scene_hash_text(
        object_text(members, film_without({"spp", "output", "png", "exposure", "denoise"}), {}), s.inputs_hash);
    s.scene_only_hash =
        scene_hash_text(object_text(members, film_without({"spp", "output", "png", "exposure", "denoise", "aovs"}),
                                    {"integrator", "seed"}),
                        s.inputs_hash);
    s.resolved_json = abbreviated(root).dump();
}

}  // namespace

namespace {

// The scene `source` (its JSON, and that JSON's text for with_integrator) with the command line
// applied. Moved, not copied, until the parser has accepted it: a deep copy of a hostile,
// deeply nested file would recurse as deep as the file does.
Scene parse_scene_json(Json source, std::string source_text, const std::string& file,
                       const std::vector<std::string>& overrides, const std::string& integrator) {
    const Json root = resolved_root(std::move(source), overrides, integrator, file);
    Scene s = SceneParser(root, file).parse();
    s.source_json = std::move(source_text);
    s.overrides = overrides;
    s.inputs_hash = input_files_hash(s.input_files);
    record_provenance(s, root);
    return s;
}

}  // namespace

Scene parse_scene(const std::string& text, const std::string& file, const std::vector<std::string>& overrides,
                  const std::string& integrator) {
    return parse_scene_json(parse_json_text(text, file), text, file, overrides, integrator);
}

Scene with_integrator(const Scene& scene, const std::string& integrator) {
    const Json root =
        resolved_root(parse_json_text(scene.source_json, scene.file), scene.overrides, integrator, scene.file);
    Scene s = scene;  // media, grids and meshes are shared or copied, never read again
    JsonReader reader(root, scene.file, "");
    s.integrator = parse_integrator_settings(reader);
    record_provenance(s, root);
    return s;
}

namespace {

// A pbrt-v4 scene, translated (pbrt_scene_reader.h) and loaded as the JSON scene it becomes. An
// error in that JSON names the pbrt directive it came from.
Scene load_pbrt_scene(const std::string& path, const std::vector<std::string>& overrides, const std::string& integrator,
                      bool lenient) {
    PbrtTranslation t = translate_pbrt_scene(path, integrator, lenient);
    for (const std::string& warning : t.warnings) std::fprintf(stderr, "pivol: warning: %s\n", warning.c_str());
    try {
        std::string text = t.scene.dump();
        return parse_scene_json(std::move(t.scene), std::move(text), path, overrides, integrator);
    } catch (const InputError& e) {
        if (e.file() != path) throw;
        for (const auto& [pointer, origin] : t.origins)
            if (e.pointer() == pointer || e.pointer().rfind(pointer + "/", 0) == 0)
                throw InputError("", "", origin + " (pivol's " + e.pointer() + "): " + e.message());
        throw;
    }
}

}  // namespace

Scene load_scene(const std::string& path, const std::vector<std::string>& overrides, const std::string& integrator,
                 bool pbrt_lenient) {
    if (is_pbrt_scene_path(path)) return load_pbrt_scene(path, overrides, integrator, pbrt_lenient);
    if (const auto problem = input_file_problem(path)) throw InputError(path, "", "the scene file " + *problem);
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path, "", "cannot open the scene file");
    std::stringstream ss;
    ss << in.rdbuf();
    return parse_scene(ss.str(), path, overrides, integrator);
}

}  // namespace pivol
