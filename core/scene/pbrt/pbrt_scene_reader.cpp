// pbrt-v4's scene description (https://pbrt.org/fileformat-v4) to pivol's scene format: the
// graphics state (transform, material, media) as pbrt-v4's BasicSceneBuilder keeps it, and each
// directive's parameters read as pbrt-v4's lights.cpp, media.cpp, materials.cpp and cameras.cpp
// read them, defaults included.
#include "core/scene/pbrt/pbrt_scene_reader.h"

#include <cmath>
#include <filesystem>
#include <map>
#include <memory>

#include "core/base/color.h"
#include "core/base/error.h"
#include "core/base/math.h"
#include "core/base/nearest_name.h"
#include "core/base/number_text.h"
#include "core/media/measured_media.h"
#include "core/scene/pbrt/pbrt_json.h"
#include "core/scene/pbrt/pbrt_lights.h"
#include "core/scene/pbrt/pbrt_parameters.h"
#include "core/scene/pbrt/pbrt_tokenizer.h"

namespace pivol {

namespace fs = std::filesystem;
using Json = nlohmann::json;

namespace {

// A matrix's rows, the form of pivol's "transform": {"matrix": [...]}.
Json matrix_json(const Mat4& m) {
    Json rows = Json::array();
    for (int row = 0; row < 4; ++row)
        for (int col = 0; col < 4; ++col) rows.push_back(m[col][row]);
    return rows;
}

bool is_identity(const Mat4& m) { return m == Mat4(1.0); }

// The surface of a shape as pivol models it: pbrt-v4's "interface", "dielectric", "diffuse" and
// "subsurface" materials.
struct MaterialSpec {
    enum class Kind { interface, dielectric, diffuse, subsurface };
    Kind kind = Kind::diffuse;
    double ior = 1.0;
    double roughness = 0.0;  // pivol's (alpha = roughness^2) of a dielectric surface
    RGB reflectance{0.5};
    Json reflectance_texture;  // a diffuse material's texture (pivol's {"texture": ...}), or null
    Json subsurface_medium;    // the medium a subsurface material holds inside its surface
    std::string medium_name;   // its name once a shape used it
};

struct MediumSpec {
    Json json;
    std::string origin;
    bool emitted = false;
};

struct TextureSpec {
    Json json;            // pivol's {"texture": FILE, "wrap": ..., "scale": ...}
    std::string refusal;  // why a material cannot use it, if it cannot
};

struct GraphicsState {
    Mat4 ctm{1.0};
    std::shared_ptr<MaterialSpec> material = std::make_shared<MaterialSpec>();  // pbrt-v4: diffuse 0.5
    std::string inside, outside;                                                // MediumInterface
};

class PbrtSceneReader {
public:
    PbrtSceneReader(std::string path, std::string integrator, bool lenient)
        : m_path(std::move(path)), m_integrator_override(std::move(integrator)), m_lenient(lenient) {
        m_dir = fs::path(m_path).parent_path();
    }

    PbrtTranslation read() {
        run_file(m_path, nullptr);
        if (!m_world_begun)
            throw InputError(m_path, "", "the scene has no WorldBegin: it describes no world to render");
        PbrtTranslation t;
        t.scene = Json::object();
        t.scene["version"] = 1;
        t.scene["seed"] = m_seed;
        t.scene["camera"] = std::move(m_camera);
        t.scene["film"] = std::move(m_film);
        t.scene["media"] = std::move(m_media);
        t.scene["shapes"] = std::move(m_shapes);
        t.scene["lights"] = std::move(m_lights);
        if (!m_integrator.is_null()) t.scene["integrator"] = std::move(m_integrator);
        if (!m_filter_given)
            m_warnings.push_back(
                m_path + ": pbrt-v4's default pixel filter is a Gaussian; pivol filters with a box of one pixel");
        t.origins = std::move(m_origins);
        t.warnings = std::move(m_warnings);
        return t;
    }

private:
    using Kind = PbrtToken::Kind;

    // --- reading -----------------------------------------------------------------------------

    // `included_at` and `as_written` say where an Include named the file, and how.
    void run_file(const std::string& path, const PbrtLocation* included_at, const std::string& as_written = "") {
        const std::string identity = fs::weakly_canonical(path).string();
        for (const std::string& open : m_include_stack)
            if (open == identity)
                throw InputError(included_at->file, "",
                                 included_at->text() + ": Include \"" + as_written +
                                     "\" includes a file that is already being read (an Include loop)");
        if (m_include_stack.size() >= 64)
            throw InputError(included_at->file, "", included_at->text() + ": Includes nest more than 64 deep");
        m_include_stack.push_back(identity);
        PbrtTokenizer tokens(read_pbrt_file(path), path);
        while (const std::optional<PbrtToken> word = tokens.next()) {
            if (word->kind != Kind::word)
                throw InputError(path, "", word->where.text() + ": expected a directive, got \"" + word->text + "\"");
            directive(tokens, *word);
        }
        m_include_stack.pop_back();
    }

    [[noreturn]] static void fail(const PbrtToken& at, const std::string& message) {
        throw InputError(at.where.file, "", at.where.text() + ": " + at.text + ": " + message);
    }
    [[noreturn]] static void unsupported(const PbrtToken& at, const std::string& message) {
        throw PbrtUnsupported(at.where.file, "", at.where.text() + ": " + at.text + ": " + message);
    }

    void warn(const PbrtLocation& where, const std::string& directive, const std::string& message) {
        m_warnings.push_back(where.file + ": " + where.text() + ": " + directive + ": " + message);
    }

    static PbrtToken next_token(PbrtTokenizer& tokens, const PbrtToken& directive, const std::string& what) {
        std::optional<PbrtToken> t = tokens.next();
        if (!t) fail(directive, "the file ends where " + what + " should follow");
        return *t;
    }

    static std::string string_arg(PbrtTokenizer& tokens, const PbrtToken& directive) {
        const PbrtToken t = next_token(tokens, directive, "a quoted name");
        if (t.kind != Kind::string)
            throw InputError(
                t.where.file, "",
                t.where.text() + ": " + directive.text + ": expected a quoted name, got \"" + t.text + "\"");
        return t.text;
    }

    // `count` numbers, bare or in brackets ("Transform [ ... ]").
    static std::vector<double> numbers_arg(PbrtTokenizer& tokens, const PbrtToken& directive, size_t count) {
        const bool bracketed = tokens.peek() && tokens.peek()->kind == Kind::open_bracket;
        if (bracketed) tokens.next();
        std::vector<double> v;
        for (size_t i = 0; i < count; ++i)
            v.push_back(pbrt_number(next_token(tokens, directive, std::to_string(count) + " numbers"), directive.text));
        if (bracketed) {
            const PbrtToken close = next_token(tokens, directive, "]");
            if (close.kind != Kind::close_bracket)
                throw InputError(close.where.file, "",
                                 close.where.text() + ": " + directive.text + ": expected ] after " +
                                     std::to_string(count) + " numbers");
        }
        return v;
    }

    // The "type name" value pairs after a directive's own arguments.
    PbrtParameters parameters(PbrtTokenizer& tokens, const std::string& directive, const PbrtLocation& where) {
        return read_parameter_list(tokens, directive, where, m_lenient ? &m_warnings : nullptr);
    }

    // --- directives --------------------------------------------------------------------------

    void directive(PbrtTokenizer& tokens, const PbrtToken& d) {
        using Handler = void (PbrtSceneReader::*)(PbrtTokenizer&, const PbrtToken&);
        static const std::map<std::string, Handler> k_handlers = {
            {"AttributeBegin", &PbrtSceneReader::attribute_begin},
            {"AttributeEnd", &PbrtSceneReader::attribute_end},
            {"TransformBegin", &PbrtSceneReader::transform_begin},
            {"TransformEnd", &PbrtSceneReader::transform_end},
            {"Identity", &PbrtSceneReader::identity},
            {"Translate", &PbrtSceneReader::translate},
            {"Scale", &PbrtSceneReader::scale},
            {"Rotate", &PbrtSceneReader::rotate},
            {"LookAt", &PbrtSceneReader::look_at},
            {"Transform", &PbrtSceneReader::transform},
            {"ConcatTransform", &PbrtSceneReader::concat_transform},
            {"CoordinateSystem", &PbrtSceneReader::coordinate_system},
            {"CoordSysTransform", &PbrtSceneReader::coord_sys_transform},
            {"ReverseOrientation", &PbrtSceneReader::reverse_orientation},
            {"ActiveTransform", &PbrtSceneReader::active_transform},
            {"Include", &PbrtSceneReader::include},
            {"Import", &PbrtSceneReader::include},
            {"WorldBegin", &PbrtSceneReader::world_begin},
            {"WorldEnd", &PbrtSceneReader::world_end},
            {"Film", &PbrtSceneReader::film},
            {"Camera", &PbrtSceneReader::camera},
            {"Sampler", &PbrtSceneReader::sampler},
            {"Integrator", &PbrtSceneReader::integrator},
            {"PixelFilter", &PbrtSceneReader::pixel_filter},
            {"ColorSpace", &PbrtSceneReader::color_space},
            {"Option", &PbrtSceneReader::option},
            {"MakeNamedMedium", &PbrtSceneReader::make_named_medium},
            {"MediumInterface", &PbrtSceneReader::medium_interface},
            {"Material", &PbrtSceneReader::material},
            {"MakeNamedMaterial", &PbrtSceneReader::make_named_material},
            {"NamedMaterial", &PbrtSceneReader::named_material},
            {"Texture", &PbrtSceneReader::texture},
            {"LightSource", &PbrtSceneReader::light_source},
            {"Shape", &PbrtSceneReader::shape},
        };
        const auto it = k_handlers.find(d.text);
        if (it != k_handlers.end()) {
            try {
                (this->*it->second)(tokens, d);
            } catch (const PbrtUnsupported& e) {
                if (!m_lenient)
                    throw PbrtUnsupported(
                        e.file(), "",
                        e.message() +
                            (e.message().find("--lenient") == std::string::npos ? " (--lenient skips it)" : ""));
                skip_arguments(tokens);
                m_warnings.push_back(e.file() + ": " + e.message() + "; skipped (--lenient)");
            }
            return;
        }
        static const std::map<std::string, std::string> k_unsupported = {
            {"AreaLightSource", "pivol has no area lights"},    {"ObjectBegin", "pivol has no object instancing"},
            {"ObjectEnd", "pivol has no object instancing"},    {"ObjectInstance", "pivol has no object instancing"},
            {"Attribute", "pivol reads no attribute defaults"}, {"TransformTimes", "pivol renders no motion blur"},
            {"MakeNamedCamera", "pivol renders one camera"}};
        const auto why = k_unsupported.find(d.text);
        if (why != k_unsupported.end()) {
            if (!m_lenient) fail(d, "not supported: " + why->second + " (--lenient skips it)");
            warn(d.where, d.text, "not supported: " + why->second + "; skipped (--lenient)");
            if (d.text == "ObjectBegin") return skip_object(tokens, d);
            return skip_arguments(tokens);
        }
        std::vector<std::string> names;
        for (const auto& [name, handler] : k_handlers) names.push_back(name);
        const std::vector<std::string> near = nearest_names(d.text, names, 3);
        std::string hint;
        for (const std::string& n : near) hint += (hint.empty() ? "" : ", ") + n;
        fail(d, "unknown directive" + (hint.empty() ? std::string() : "; did you mean " + hint + "?"));
    }

    // The rest of a skipped directive: every token up to the next directive's name.
    static void skip_arguments(PbrtTokenizer& tokens) {
        while (tokens.peek() &&
               !(tokens.peek()->kind == Kind::word && tokens.peek()->text != "true" && tokens.peek()->text != "false"))
            tokens.next();
    }

    // An object's definition, skipped whole: up to its ObjectEnd.
    static void skip_object(PbrtTokenizer& tokens, const PbrtToken& begin) {
        while (const std::optional<PbrtToken> t = tokens.next())
            if (t->kind == Kind::word && t->text == "ObjectEnd") return;
        fail(begin, "has no ObjectEnd");
    }

    void attribute_begin(PbrtTokenizer&, const PbrtToken&) { m_stack.push_back(m_state); }
    void attribute_end(PbrtTokenizer&, const PbrtToken& d) {
        if (m_stack.empty()) fail(d, "no AttributeBegin is open");
        m_state = m_stack.back();
        m_stack.pop_back();
    }
    void transform_begin(PbrtTokenizer&, const PbrtToken&) { m_transforms.push_back(m_state.ctm); }
    void transform_end(PbrtTokenizer&, const PbrtToken& d) {
        if (m_transforms.empty()) fail(d, "no TransformBegin is open");
        m_state.ctm = m_transforms.back();
        m_transforms.pop_back();
    }

    void identity(PbrtTokenizer&, const PbrtToken&) { m_state.ctm = Mat4(1.0); }
    void translate(PbrtTokenizer& tokens, const PbrtToken& d) {
        const std::vector<double> v = numbers_arg(tokens, d, 3);
        m_state.ctm = glm::translate(m_state.ctm, Vec3(v[0], v[1], v[2]));
    }
    void scale(PbrtTokenizer& tokens, const PbrtToken& d) {
        const std::vector<double> v = numbers_arg(tokens, d, 3);
        m_state.ctm = glm::scale(m_state.ctm, Vec3(v[0], v[1], v[2]));
    }
    void rotate(PbrtTokenizer& tokens, const PbrtToken& d) {
        const std::vector<double> v = numbers_arg(tokens, d, 4);
        const Vec3 axis(v[1], v[2], v[3]);
        if (!(glm::length(axis) > 0.0)) fail(d, "the rotation axis is zero");
        m_state.ctm = glm::rotate(m_state.ctm, v[0] * k_pi / 180.0, glm::normalize(axis));
    }
    // pbrt-v4's LookAt (transform.cpp): the camera's +z towards the point, +y towards `up`,
    // +x = up x z: a left-handed frame, which is why pbrt scenes often mirror x first.
    void look_at(PbrtTokenizer& tokens, const PbrtToken& d) {
        const std::vector<double> v = numbers_arg(tokens, d, 9);
        const Vec3 eye(v[0], v[1], v[2]), target(v[3], v[4], v[5]), up(v[6], v[7], v[8]);
        if (!(glm::length(target - eye) > 0.0)) fail(d, "the point looked at is the eye");
        const Vec3 dir = glm::normalize(target - eye);
        if (!(glm::length(glm::cross(up, dir)) > 1e-12 * glm::length(up))) fail(d, "up is parallel to the view");
        const Vec3 right = glm::normalize(glm::cross(glm::normalize(up), dir));
        const Vec3 new_up = glm::cross(dir, right);
        Mat4 world_from_camera(1.0);
        world_from_camera[0] = glm::dvec4(right, 0.0);
        world_from_camera[1] = glm::dvec4(new_up, 0.0);
        world_from_camera[2] = glm::dvec4(dir, 0.0);
        world_from_camera[3] = glm::dvec4(eye, 1.0);
        m_state.ctm = m_state.ctm * glm::inverse(world_from_camera);
    }
    // pbrt's matrices are written column by column.
    Mat4 matrix_arg(PbrtTokenizer& tokens, const PbrtToken& d) {
        const std::vector<double> v = numbers_arg(tokens, d, 16);
        Mat4 m;
        for (int col = 0; col < 4; ++col)
            for (int row = 0; row < 4; ++row) m[col][row] = v[size_t(col * 4 + row)];
        if (m[0][3] != 0.0 || m[1][3] != 0.0 || m[2][3] != 0.0 || m[3][3] != 1.0)
            unsupported(d, "a projective matrix (its last row is not 0 0 0 1) is not supported");
        if (!(std::abs(glm::determinant(Mat3(m))) > 0.0)) fail(d, "the matrix is singular");
        return m;
    }
    void transform(PbrtTokenizer& tokens, const PbrtToken& d) { m_state.ctm = matrix_arg(tokens, d); }
    void concat_transform(PbrtTokenizer& tokens, const PbrtToken& d) {
        m_state.ctm = m_state.ctm * matrix_arg(tokens, d);
    }
    void coordinate_system(PbrtTokenizer& tokens, const PbrtToken& d) {
        m_coordinate_systems[string_arg(tokens, d)] = m_state.ctm;
    }
    void coord_sys_transform(PbrtTokenizer& tokens, const PbrtToken& d) {
        const std::string name = string_arg(tokens, d);
        const auto it = m_coordinate_systems.find(name);
        if (it == m_coordinate_systems.end()) fail(d, "no coordinate system named \"" + name + "\"");
        m_state.ctm = it->second;
    }
    // Which way a surface faces: pivol orients every boundary itself (mesh.h), so nothing to do.
    void reverse_orientation(PbrtTokenizer&, const PbrtToken&) {}
    void active_transform(PbrtTokenizer& tokens, const PbrtToken& d) {
        const PbrtToken which = next_token(tokens, d, "All, StartTime or EndTime");
        if (which.text != "All") unsupported(d, "\"" + which.text + "\": pivol renders no motion blur (only All)");
    }

    void include(PbrtTokenizer& tokens, const PbrtToken& d) {
        const std::string name = string_arg(tokens, d);
        run_file(named_file(name, d.where.file).string(), &d.where, name);
    }

    void world_begin(PbrtTokenizer&, const PbrtToken& d) {
        if (m_world_begun) fail(d, "a second WorldBegin");
        m_world_begun = true;
        finish_camera(d);
        m_state.ctm = Mat4(1.0);
        m_coordinate_systems["world"] = Mat4(1.0);
    }
    void world_end(PbrtTokenizer&, const PbrtToken&) {}  // pbrt-v3's; pbrt-v4 ignores it too

    void before_world(const PbrtToken& d) const {
        if (m_world_begun) fail(d, "belongs before WorldBegin");
    }
    void in_world(const PbrtToken& d) const {
        if (!m_world_begun) fail(d, "belongs after WorldBegin");
    }

    // --- options: film, camera, sampler, integrator --------------------------------------------

    void film(PbrtTokenizer& tokens, const PbrtToken& d) {
        before_world(d);
        const std::string type = string_arg(tokens, d);
        PbrtParameters p = parameters(tokens, "Film \"" + type + "\"", d.where);
        if (type != "rgb") p.tolerate("", "pivol writes RGB images (as Film \"rgb\")");
        m_width = p.one_int("xresolution", 1280);
        m_height = p.one_int("yresolution", 720);
        m_film = Json{{"width", m_width}, {"height", m_height}, {"output", p.one_string("filename", "pbrt.exr")}};
        if (p.has("cropwindow") || p.has("pixelbounds")) {
            const std::vector<double> crop = p.floats("cropwindow");
            const std::vector<long> bounds = p.ints("pixelbounds");
            if (!(crop.empty() || crop == std::vector<double>{0, 1, 0, 1}) ||
                !(bounds.empty() || bounds == std::vector<long>{0, m_width, 0, m_height}))
                p.tolerate("", "pivol renders the whole image: a cropwindow or pixelbounds is not supported");
        }
        m_iso = p.one_float("iso", 100.0);
        if (!(m_iso > 0.0)) p.fail("iso", "must be positive");
        if (p.one_float("whitebalance", 0.0) != 0.0)
            p.tolerate("whitebalance",
                       "pivol applies no white balance (pbrt-v4's default for the cie1931 sensor is 0)");
        if (p.one_string("sensor", "cie1931") != "cie1931")
            p.tolerate("sensor", "pivol writes CIE 1931 colour: only the \"cie1931\" sensor is read");
        if (std::isfinite(p.one_float("maxcomponentvalue", k_infinity)))
            p.tolerate("maxcomponentvalue", "pivol does not clamp samples (it would bias the image)");
        p.ignore("savefp16");  // pivol writes float EXRs either way
        p.ignore("diagonal");  // only pbrt's "realistic" camera uses it
        p.finish();
    }

    void camera(PbrtTokenizer& tokens, const PbrtToken& d) {
        before_world(d);
        m_camera_type = string_arg(tokens, d);
        m_camera_where = d.where;
        m_camera_from_world = m_state.ctm;
        m_coordinate_systems["camera"] = glm::inverse(m_state.ctm);
        PbrtParameters p = parameters(tokens, "Camera \"" + m_camera_type + "\"", d.where);
        if (m_camera_type != "perspective" && m_camera_type != "orthographic")
            p.tolerate("", "pivol's cameras are \"perspective\" and \"orthographic\" (rendered as perspective)");
        if (!m_state.outside.empty())
            p.tolerate("", "the camera is inside the medium \"" + m_state.outside +
                               "\" (MediumInterface before Camera); pivol's camera sits in empty space");
        m_fov = p.one_float("fov", 90.0);
        if (!(m_fov > 0.0 && m_fov < 180.0)) p.fail("fov", "must lie in (0, 180) degrees");
        if (p.one_float("lensradius", 0.0) != 0.0)
            p.tolerate("lensradius", "pivol's cameras are pinholes (no depth of field)");
        p.ignore("focaldistance");  // of a lens, which a pinhole does not have
        m_exposure_time = p.one_float("shutterclose", 1.0) - p.one_float("shutteropen", 0.0);
        if (!(m_exposure_time > 0.0)) p.fail("shutterclose", "must come after shutteropen");
        if (p.has("frameaspectratio")) m_frame_aspect = p.one_float("frameaspectratio", 0.0);
        const std::vector<double> window = p.floats("screenwindow");
        if (!window.empty()) m_screen_window = window;
        p.finish();
    }

    // The camera, once the film's size is known (pbrt-v4 allows Camera before Film).
    void finish_camera(const PbrtToken& d) {
        const double aspect = double(m_width) / double(m_height);
        // Under --lenient the camera keeps the whole film.
        const auto refuse = [&](const std::string& message) {
            if (!m_lenient) unsupported(d, message);
            warn(m_camera_where, "Camera", message + "; rendered with the whole film (--lenient)");
        };
        if (m_frame_aspect && std::abs(*m_frame_aspect - aspect) > 1e-6 * aspect)
            refuse("the Camera's frameaspectratio differs from the film's: pivol's pixels are square");
        const std::vector<double> default_window = aspect >= 1.0
                                                       ? std::vector<double>{-aspect, aspect, -1.0, 1.0}
                                                       : std::vector<double>{-1.0, 1.0, -1.0 / aspect, 1.0 / aspect};
        if (m_screen_window) {
            bool same = m_screen_window->size() == 4;
            for (size_t i = 0; same && i < 4; ++i)
                same = std::abs((*m_screen_window)[i] - default_window[i]) <= 1e-6 * std::abs(default_window[i]);
            if (!same) refuse("the Camera's screenwindow is not the whole film's: pivol does not render one");
        }
        const Mat4 world_from_camera = glm::inverse(m_camera_from_world);
        const Vec3 eye(world_from_camera * glm::dvec4(0, 0, 0, 1));
        const Vec3 forward(world_from_camera * glm::dvec4(0, 0, 1, 0)), up(world_from_camera * glm::dvec4(0, 1, 0, 0)),
            right(world_from_camera * glm::dvec4(1, 0, 0, 0));
        const double unit = glm::length(up);
        const auto square = [&](const Vec3& a, const Vec3& b) {
            return std::abs(glm::dot(a, b)) <= 1e-6 * unit * unit;
        };
        if (!(std::abs(glm::length(forward) - unit) <= 1e-6 * unit &&
              std::abs(glm::length(right) - unit) <= 1e-6 * unit && square(forward, up) && square(forward, right) &&
              square(up, right)))
            throw InputError(m_camera_where.file, "",
                             m_camera_where.text() +
                                 ": Camera: the camera's transform scales its axes unequally or shears them; "
                                 "pivol's camera needs a rotation, a translation and at most a uniform scale");
        // pbrt's image x is the camera's +x; pivol's is forward x up, unless mirrored.
        const bool mirror = glm::dot(glm::cross(forward, up), right) < 0.0;
        m_camera = Json{{"eye", vec_json(eye)},
                        {"look_at", vec_json(eye + forward / unit)},
                        {"up", vec_json(up / unit)},
                        {"mirror_x", mirror}};
        if (m_camera_type == "perspective") {
            // pbrt's fov spans the shorter side of the image; pivol's the vertical.
            const double half = std::tan(0.5 * m_fov * k_pi / 180.0);
            m_camera["type"] = "pinhole";
            m_camera["fov_y"] = aspect >= 1.0 ? m_fov : 2.0 * std::atan(half / aspect) * 180.0 / k_pi;
        } else {
            m_camera["type"] = "orthographic";
            m_camera["view_height"] = (aspect >= 1.0 ? 2.0 : 2.0 / aspect) * unit;
        }
        if (m_film.is_null()) m_film = Json{{"width", m_width}, {"height", m_height}, {"output", "pbrt.exr"}};
        m_film["spp"] = m_spp;
    }

    void sampler(PbrtTokenizer& tokens, const PbrtToken& d) {
        before_world(d);
        const std::string type = string_arg(tokens, d);
        PbrtParameters p = parameters(tokens, "Sampler \"" + type + "\"", d.where);
        if (type == "stratified") {
            m_spp = p.one_int("xsamples", 4) * p.one_int("ysamples", 4);
            p.ignore("jitter");
        } else {
            m_spp = p.one_int("pixelsamples", 16);
        }
        if (m_spp < 1) p.fail_here("needs at least one sample per pixel");
        m_seed = p.one_int("seed", 0);
        if (m_seed < 0) p.fail("seed", "must not be negative");
        // Which sequence places the samples changes the noise, not the image: pivol uses its own.
        for (const char* k : {"randomization", "dimension"}) p.ignore(k);
        p.finish();
    }

    void integrator(PbrtTokenizer& tokens, const PbrtToken& d) {
        before_world(d);
        const std::string type = string_arg(tokens, d);
        PbrtParameters p = parameters(tokens, "Integrator \"" + type + "\"", d.where);
        if (type != "volpath") {
            if (m_integrator_override.empty())
                p.unsupported_here(
                    "pivol renders pbrt-v4's \"volpath\"; choose one of pivol's integrators with --integrator");
            m_integrator = Json();
            return;
        }
        const int max_depth = p.one_int("maxdepth", 5);
        if (max_depth < 0) p.fail("maxdepth", "must not be negative");
        if (p.one_bool("regularize", false))
            p.tolerate("regularize", "pivol does not regularise paths (it would bias the image)");
        p.ignore("lightsampler");  // which light a sample picks changes the noise, not the image
        p.finish();
        m_integrator = Json{{"type", "volpath"}, {"max_depth", max_depth}};
    }

    void pixel_filter(PbrtTokenizer& tokens, const PbrtToken& d) {
        before_world(d);
        const std::string type = string_arg(tokens, d);
        PbrtParameters p = parameters(tokens, "PixelFilter \"" + type + "\"", d.where);
        const bool box = type == "box" && p.one_float("xradius", 0.5) == 0.5 && p.one_float("yradius", 0.5) == 0.5;
        for (const char* k : {"xradius", "yradius", "sigma", "alpha", "B", "C", "tau"}) p.ignore(k);
        p.finish();
        if (!box) warn(d.where, "PixelFilter \"" + type + "\"", "pivol filters with a box of one pixel");
        m_filter_given = true;
    }

    void color_space(PbrtTokenizer& tokens, const PbrtToken& d) {
        const std::string name = string_arg(tokens, d);
        if (name != "srgb") unsupported(d, "\"" + name + "\": pivol renders in linear sRGB only");
    }

    void option(PbrtTokenizer& tokens, const PbrtToken& d) {
        PbrtParameters p = parameters(tokens, d.text, d.where);
        warn(d.where, "Option", "pbrt-v4's rendering options do not apply to pivol; ignored");
        for (const char* name :
             {"disablepixeljitter", "disablewavelengthjitter", "displacementedgescale", "forcediffuse", "pixelstats",
              "wavefront", "seed", "msereferenceimage", "msereferenceout", "rendercoordsys", "usegpu"})
            p.ignore(name);
        p.finish();
    }

    // --- media and materials ------------------------------------------------------------------

    void make_named_medium(PbrtTokenizer& tokens, const PbrtToken& d) {
        const std::string name = string_arg(tokens, d);
        PbrtParameters p = parameters(tokens, "MakeNamedMedium \"" + name + "\"", d.where);
        if (m_named_media.count(name)) p.fail_here("a medium of this name is already defined");
        const std::string type = p.one_string("type", "");
        Json m = Json{{"name", name}};
        if (type == "homogeneous") {
            m["type"] = "homogeneous";
        } else if (type == "uniformgrid") {
            read_uniform_grid(p, m);
        } else if (type == "nanovdb") {
            p.unsupported("type",
                          "\"nanovdb\": pivol reads no NanoVDB files; docs/pbrt-scenes.md says how to convert one");
        } else {
            p.unsupported("type", "\"" + type + "\": pivol reads \"homogeneous\" and \"uniformgrid\" media");
        }
        read_scattering(p, m, "sigma_a", "sigma_s", "preset", true);
        const std::optional<RGB> emission = p.spectrum("Le", SpectrumRole::emission);
        if (emission && emission->max() > 0.0) p.tolerate("Le", "pivol's media do not emit light");
        p.ignore("Lescale");
        p.finish();
        m_named_media[name] = MediumSpec{std::move(m), p.where().file + ": " + p.where().text() + ": " + p.directive()};
    }

    // sigma_a and sigma_s (pbrt-v4's defaults 1 and 1), or a measured preset, times "scale";
    // "g" for the phase function. `preset` names the preset's parameter ("preset" for media,
    // "name" for the subsurface material); pbrt-v4 applies a preset's reduced scattering as
    // sigma_s, per scene unit as the table is per millimetre, and so does this translation.
    static void read_scattering(PbrtParameters& p, Json& m, const std::string& a, const std::string& s,
                                const std::string& preset, bool with_g) {
        RGB sigma_a(1.0), sigma_s(1.0);
        const std::string preset_name = p.one_string(preset, "");
        if (!preset_name.empty()) {
            const MeasuredMedium* measured = find_pbrt_preset(preset_name);
            if (!measured) {
                std::vector<std::string> names;
                for (const std::string& n : measured_medium_names()) names.push_back(pbrt_preset_spelling(n));
                const std::vector<std::string> near = nearest_names(preset_name, names, 3);
                std::string list;
                for (const std::string& n : near.empty() ? names : near) list += (list.empty() ? "" : ", ") + n;
                p.unsupported(preset, "\"" + preset_name + "\" is not a measured medium pivol knows (" +
                                          (near.empty() ? "they are " : "nearest: ") + list + ")");
            }
            sigma_a = measured->sigma_a;
            sigma_s = measured->reduced_sigma_s;
        } else {
            sigma_a = p.spectrum(a, SpectrumRole::coefficient).value_or(sigma_a);
            sigma_s = p.spectrum(s, SpectrumRole::coefficient).value_or(sigma_s);
        }
        const double scale = p.one_float("scale", 1.0);
        if (!(scale >= 0.0)) p.fail("scale", "must not be negative");
        m["sigma_a"] = rgb_json(sigma_a * scale);
        m["sigma_s"] = rgb_json(sigma_s * scale);
        if (with_g) set_phase(p, m);
    }

    static void set_phase(PbrtParameters& p, Json& m) {
        const double g = p.one_float("g", 0.0);
        if (!(std::abs(g) < 1.0)) p.fail("g", "must lie strictly between -1 and 1");
        if (g != 0.0) {
            m["phase"] = "henyey_greenstein";
            m["g"] = g;
        }
    }

    // pbrt-v4 spells Jensen et al.'s media with a capital ("Skin1", "Wholemilk").
    static std::string pbrt_preset_spelling(std::string name) {
        name[0] = char(std::toupper(static_cast<unsigned char>(name[0])));
        return name;
    }
    static const MeasuredMedium* find_pbrt_preset(const std::string& name) {
        std::string lower = name;
        for (char& c : lower) c = char(std::tolower(static_cast<unsigned char>(c)));
        return find_measured_medium(lower);
    }

    // pbrt-v4's "uniformgrid" (media.cpp): nx ny nz densities, x fastest, sampled at the
    // centres of the cells of the box p0-p1 in the medium's space, which the transform at the
    // directive places in the world.
    void read_uniform_grid(PbrtParameters& p, Json& m) const {
        const int nx = p.one_int("nx", 1), ny = p.one_int("ny", 1), nz = p.one_int("nz", 1);
        if (nx < 1 || ny < 1 || nz < 1) p.fail("nx", "nx, ny and nz must be positive");
        std::vector<double> density = p.floats("density");
        if (density.size() != size_t(nx) * size_t(ny) * size_t(nz))
            p.fail("density", "has " + std::to_string(density.size()) +
                                  " values where nx ny nz = " + std::to_string(size_t(nx) * size_t(ny) * size_t(nz)));
        if (p.has("temperature")) p.tolerate("temperature", "pivol's media do not emit light");
        m["type"] = "grid";
        m["resolution"] = Json::array({nx, ny, nz});
        m["density"] = std::move(density);
        m["box_min"] = vec_json(p.one_point3("p0").value_or(Vec3(0.0)));
        m["box_max"] = vec_json(p.one_point3("p1").value_or(Vec3(1.0)));
        if (!is_identity(m_state.ctm)) m["transform"] = Json{{"matrix", matrix_json(m_state.ctm)}};
    }

    void medium_interface(PbrtTokenizer& tokens, const PbrtToken& d) {
        m_state.inside = string_arg(tokens, d);
        m_state.outside =
            tokens.peek() && tokens.peek()->kind == Kind::string && tokens.peek()->text.find(' ') == std::string::npos
                ? tokens.next()->text
                : m_state.inside;
        for (std::string* name : {&m_state.inside, &m_state.outside}) {
            if (name->empty() || m_named_media.count(*name)) continue;
            if (!m_lenient) fail(d, "no medium named \"" + *name + "\"");
            warn(d.where, d.text, "no medium named \"" + *name + "\" (one skipped?): none there (--lenient)");
            name->clear();
        }
    }

    Json texture_json(const std::string& name, PbrtParameters& p, const std::string& parameter) const {
        const auto it = m_textures.find(name);
        if (it == m_textures.end()) p.fail(parameter, "names the texture \"" + name + "\", which is not defined");
        if (!it->second.refusal.empty()) p.unsupported(parameter, "is " + it->second.refusal);
        return it->second.json;
    }

    static Json dielectric_json(const MaterialSpec& m) {
        Json material{{"type", "dielectric"}, {"ior", m.ior}};
        if (m.roughness > 0.0) material["roughness"] = m.roughness;
        return material;
    }

    std::shared_ptr<MaterialSpec> read_material(const std::string& type, PbrtParameters& p) {
        auto spec = std::make_shared<MaterialSpec>();
        for (const char* k : {"displacement", "normalmap"})
            if (p.has(k)) p.tolerate(k, "pivol's surfaces have no displacement or normal maps");
        if (type == "interface") {
            spec->kind = MaterialSpec::Kind::interface;
        } else if (type == "dielectric") {
            spec->kind = MaterialSpec::Kind::dielectric;
            spec->ior = p.index_of_refraction("eta", 1.5);
            spec->roughness = read_roughness(p);
        } else if (type == "diffuse") {
            spec->kind = MaterialSpec::Kind::diffuse;
            if (const std::optional<std::string> texture = p.texture("reflectance"))
                spec->reflectance_texture = texture_json(*texture, p, "reflectance");
            else
                spec->reflectance = p.spectrum("reflectance", SpectrumRole::coefficient).value_or(RGB(0.5));
        } else if (type == "subsurface") {
            spec->kind = MaterialSpec::Kind::subsurface;
            spec->ior = p.index_of_refraction("eta", 1.33);
            read_subsurface_medium(p, spec->subsurface_medium);
            spec->roughness = read_roughness(p);
        } else {
            p.unsupported_here("pivol's materials are \"interface\", \"dielectric\", \"diffuse\" and \"subsurface\"");
        }
        if (!(spec->ior > 0.0)) p.fail("eta", "must be positive");
        p.finish();
        return spec;
    }

    // pbrt-v4's subsurface material (materials.cpp): a measured "name", or "reflectance" with
    // "mfp", or sigma_a and sigma_s (its defaults: a skin-like medium per mm), times "scale".
    // pivol renders its inside as a medium bounded by the dielectric surface, by exact
    // transport, where pbrt-v4 uses a diffusion BSSRDF (docs/pbrt-scenes.md).
    // A "reflectance" texture makes a textured medium (pivol's albedo at each path's entry point).
    void read_subsurface_medium(PbrtParameters& p, Json& m) const {
        m = Json{{"type", "homogeneous"}};
        if (p.has("reflectance")) {
            const std::optional<std::string> texture = p.texture("reflectance");
            const RGB mfp = p.spectrum("mfp", SpectrumRole::coefficient).value_or(RGB(1.0));
            const double scale = p.one_float("scale", 1.0);
            m["reflectance"] = texture ? texture_json(*texture, p, "reflectance")
                                       : rgb_json(*p.spectrum("reflectance", SpectrumRole::coefficient));
            m["mfp"] = rgb_json(mfp * scale);
        } else if (p.has("name")) {
            read_scattering(p, m, "sigma_a", "sigma_s", "name", false);
            return;  // pbrt-v4 sets g = 0 for a measured medium, whose table is of reduced scattering
        } else {
            RGB sigma_a = p.spectrum("sigma_a", SpectrumRole::coefficient).value_or(RGB(0.0011, 0.0024, 0.014));
            RGB sigma_s = p.spectrum("sigma_s", SpectrumRole::coefficient).value_or(RGB(2.55, 3.21, 3.77));
            const double scale = p.one_float("scale", 1.0);
            if (!(scale >= 0.0)) p.fail("scale", "must not be negative");
            m["sigma_a"] = rgb_json(sigma_a * scale);
            m["sigma_s"] = rgb_json(sigma_s * scale);
        }
        set_phase(p, m);
    }

    // pbrt-v4's GGX roughness (materials.cpp, TrowbridgeReitzDistribution): with "remaproughness"
    // (its default) alpha = sqrt(roughness), else alpha = roughness; pivol's roughness is
    // sqrt(alpha). pivol's microfacets are isotropic: unequal u and v roughness are refused (or,
    // under --lenient, their geometric mean taken).
    static double read_roughness(PbrtParameters& p) {
        const double r = p.one_float("roughness", 0.0);
        const double u = p.one_float("uroughness", r), v = p.one_float("vroughness", r);
        if (!(u >= 0.0 && v >= 0.0)) p.fail(u >= 0.0 ? "vroughness" : "uroughness", "must not be negative");
        if (u != v)
            p.tolerate("uroughness",
                       "differs from \"vroughness\": pivol's rough surfaces are isotropic (their geometric mean)");
        const double mean = std::sqrt(u * v);
        const double alpha = p.one_bool("remaproughness", true) ? std::sqrt(mean) : mean;
        if (!(alpha <= 1.0)) p.fail("roughness", "gives a GGX alpha above 1, beyond pivol's roughness 1");
        return std::sqrt(alpha);
    }

    void material(PbrtTokenizer& tokens, const PbrtToken& d) {
        const std::string type = string_arg(tokens, d);
        PbrtParameters p = parameters(tokens, "Material \"" + type + "\"", d.where);
        m_state.material = read_material(type, p);
    }

    void make_named_material(PbrtTokenizer& tokens, const PbrtToken& d) {
        const std::string name = string_arg(tokens, d);
        PbrtParameters p = parameters(tokens, "MakeNamedMaterial \"" + name + "\"", d.where);
        if (m_named_materials.count(name)) p.fail_here("a material of this name is already defined");
        const std::string type = p.one_string("type", "");
        if (type.empty()) p.fail_here("needs a \"string type\"");
        m_named_materials[name] = read_material(type, p);
    }

    void named_material(PbrtTokenizer& tokens, const PbrtToken& d) {
        const std::string name = string_arg(tokens, d);
        const auto it = m_named_materials.find(name);
        if (it == m_named_materials.end()) fail(d, "no material named \"" + name + "\"");
        m_state.material = it->second;
    }

    // Textures are read (so a scene that defines one it does not use renders), but a material
    // that uses one is refused where its parameter is read.
    // pbrt-v4's "imagemap" (textures.cpp) as pivol's image texture: the file, "wrap" (repeat or
    // clamp), "scale", with (u, v) mapping; 8-bit images are sRGB-encoded, as pbrt-v4 reads them
    // by default. Other textures are read, and refused where a material uses them.
    void texture(PbrtTokenizer& tokens, const PbrtToken& d) {
        const std::string name = string_arg(tokens, d);
        const std::string value_type = string_arg(tokens, d);
        const std::string texture_class = string_arg(tokens, d);
        PbrtParameters p = parameters(tokens, "Texture \"" + name + "\"", d.where);
        TextureSpec& spec = m_textures[name];
        spec = TextureSpec{};
        if (texture_class != "imagemap" || value_type != "spectrum") {
            spec.refusal = "a \"" + value_type + "\" \"" + texture_class +
                           "\" texture: pivol reads \"spectrum\" \"imagemap\" textures only";
            p.finish();
            return;
        }
        const std::string file = p.one_string("filename", "");
        if (file.empty()) p.fail("filename", "is missing");
        const std::string wrap = p.one_string("wrap", "repeat");
        if (wrap != "repeat" && wrap != "clamp")
            p.unsupported("wrap", "\"" + wrap + "\": pivol wraps textures by \"repeat\" or \"clamp\"");
        if (p.one_bool("invert", false)) p.unsupported("invert", "pivol does not invert textures");
        if (p.one_string("mapping", "uv") != "uv") p.unsupported("mapping", "pivol maps textures by (u, v) only");
        for (const char* k : {"uscale", "vscale"})
            if (p.one_float(k, 1.0) != 1.0) p.unsupported(k, "pivol maps (u, v) unscaled");
        for (const char* k : {"udelta", "vdelta"})
            if (p.one_float(k, 0.0) != 0.0) p.unsupported(k, "pivol maps (u, v) unshifted");
        const std::string encoding = p.one_string("encoding", "sRGB");
        if (encoding != "sRGB") p.unsupported("encoding", "pivol decodes 8-bit textures as sRGB only");
        const std::string filter = p.one_string("filter", "bilinear");
        if (filter != "bilinear")
            warn(p.where(), p.directive(), "pivol filters textures bilinearly, not \"" + filter + "\"");
        p.ignore("maxanisotropy");
        spec.json = Json{{"texture", scene_json_path(file, p.where().file, m_dir)},
                         {"wrap", wrap},
                         {"scale", p.one_float("scale", 1.0)}};
        p.finish();
    }

    // --- lights --------------------------------------------------------------------------------

    // pbrt-v4's film records radiance times exposure time times ISO / 100 (PixelSensor's
    // imaging ratio); pivol scales the lights instead, the same image.
    double imaging_ratio() const { return m_exposure_time * m_iso / 100.0; }

    void light_source(PbrtTokenizer& tokens, const PbrtToken& d) {
        in_world(d);
        const std::string type = string_arg(tokens, d);
        PbrtParameters p = parameters(tokens, "LightSource \"" + type + "\"", d.where);
        Json light = pbrt_light(type, p, m_state.ctm, imaging_ratio(), m_dir);
        p.finish();
        m_origins.emplace_back("/lights/" + std::to_string(m_lights.size()),
                               p.where().file + ": " + p.where().text() + ": " + p.directive());
        m_lights.push_back(std::move(light));
    }

    // --- shapes --------------------------------------------------------------------------------

    void shape(PbrtTokenizer& tokens, const PbrtToken& d) {
        in_world(d);
        const std::string type = string_arg(tokens, d);
        PbrtParameters p = parameters(tokens, "Shape \"" + type + "\"", d.where);
        if (p.has("alpha")) p.tolerate("alpha", "pivol's surfaces are not cut out (no alpha)");
        Json s;
        if (type == "sphere") {
            s = sphere(p);
        } else if (type == "trianglemesh") {
            s = triangle_mesh(p);
        } else if (type == "plymesh") {
            s = ply_mesh(p);
        } else {
            p.unsupported_here("pivol's shapes are \"sphere\", \"trianglemesh\" and \"plymesh\"");
        }
        p.finish();
        if (!apply_surface(s, p)) return;
        m_origins.emplace_back("/shapes/" + std::to_string(m_shapes.size()),
                               p.where().file + ": " + p.where().text() + ": " + p.directive());
        m_shapes.push_back(std::move(s));
    }

    Json sphere(PbrtParameters& p) const {
        const double radius = p.one_float("radius", 1.0);
        if (p.one_float("zmin", -radius) != -radius || p.one_float("zmax", radius) != radius ||
            p.one_float("phimax", 360.0) != 360.0)
            p.unsupported_here("pivol's spheres are whole (no zmin, zmax or phimax)");
        const Mat3 linear(m_state.ctm);
        const double s = glm::length(linear[0]);
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                if (std::abs(glm::dot(linear[i], linear[j]) - (i == j ? s * s : 0.0)) > 1e-9 * s * s)
                    p.unsupported_here(
                        "the sphere's transform scales unequally or shears (an ellipsoid); pivol's spheres "
                        "allow a rotation, a translation and a uniform scale");
        Json sphere{{"type", "sphere"},
                    {"center", vec_json(Vec3(m_state.ctm * glm::dvec4(0, 0, 0, 1)))},
                    {"radius", std::abs(radius) * s}};
        // Its texture coordinates turn with it.
        if (!m_state.material->reflectance_texture.is_null())
            if (const std::optional<Json> rotation = rotation_json(linear, p)) sphere["rotation"] = *rotation;
        return sphere;
    }

    Json triangle_mesh(PbrtParameters& p) {
        const std::vector<Vec3> positions = p.point3s("P");
        std::vector<long> indices = p.ints("indices");
        if (positions.empty()) p.fail_here("needs the vertex positions \"point3 P\"");
        if (indices.empty() && positions.size() == 3) indices = {0, 1, 2};
        if (indices.empty() || indices.size() % 3 != 0)
            p.fail("indices", "needs three vertex indices per triangle (" + std::to_string(indices.size()) + " given)");
        if (p.ignore("N"))
            warn(p.where(), p.directive(), "pivol shades with each triangle's own normal; \"N\" is not read");
        for (const char* k : {"S", "faceIndices"}) p.ignore(k);  // of shading, which pivol lacks
        const std::vector<double> uvs = p.point2s("uv");
        if (!uvs.empty() && uvs.size() != 2 * positions.size())
            p.fail("uv", "has " + std::to_string(uvs.size() / 2) + " points for " + std::to_string(positions.size()) +
                             " vertices");
        Json vertices = Json::array();
        for (const Vec3& v : positions) {
            const Vec3 w(m_state.ctm * glm::dvec4(v, 1.0));
            vertices.push_back(w.x);
            vertices.push_back(w.y);
            vertices.push_back(w.z);
        }
        Json mesh{{"type", "mesh"}, {"vertices", std::move(vertices)}, {"triangles", std::move(indices)}};
        if (!uvs.empty()) mesh["uvs"] = uvs;
        return mesh;
    }

    Json ply_mesh(PbrtParameters& p) const {
        const std::string file = p.one_string("filename", "");
        if (file.empty()) p.fail_here("needs a \"string filename\"");
        if (p.has("displacement") || p.has("edgelength")) p.unsupported_here("pivol's meshes are not displaced");
        Json s = Json{{"type", "mesh"}, {"file", scene_json_path(file, p.where().file, m_dir)}};
        if (!is_identity(m_state.ctm)) s["transform"] = Json{{"matrix", matrix_json(m_state.ctm)}};
        return s;
    }

    // The shape's material and media as pivol's "interior" and "material"; false for a shape
    // that is no boundary at all (an interface between one medium and itself).
    bool apply_surface(Json& s, const PbrtParameters& p) {
        const MaterialSpec& m = *m_state.material;
        // A MediumInterface with the same medium on both sides is no boundary of it.
        const std::string inside = m_state.inside != m_state.outside ? m_state.inside : std::string();
        switch (m.kind) {
            case MaterialSpec::Kind::interface:
                if (inside.empty()) {
                    warn(p.where(), p.directive(),
                         "an interface between the same media on both sides: not a boundary; skipped");
                    return false;
                }
                s["interior"] = use_medium(inside, p);
                return true;
            case MaterialSpec::Kind::dielectric:
                if (!inside.empty()) s["interior"] = use_medium(inside, p);
                s["material"] = dielectric_json(m);
                return true;
            case MaterialSpec::Kind::diffuse:
                if (!inside.empty())
                    p.unsupported_here("an opaque \"diffuse\" surface cannot bound the medium \"" + inside +
                                       "\" in pivol: use Material \"interface\" or \"dielectric\"");
                s["material"] = Json{
                    {"type", "diffuse"},
                    {"reflectance", m.reflectance_texture.is_null() ? rgb_json(m.reflectance) : m.reflectance_texture}};
                return true;
            case MaterialSpec::Kind::subsurface:
                s["interior"] = subsurface_medium(*m_state.material, p);
                s["material"] = dielectric_json(m);
                return true;
        }
        return false;
    }

    std::string use_medium(const std::string& name, const PbrtParameters&) {
        MediumSpec& spec = m_named_media.at(name);
        if (!spec.emitted) {
            m_origins.emplace_back("/media/" + std::to_string(m_media.size()), spec.origin);
            m_media.push_back(std::move(spec.json));  // not needed again: emitted once
            spec.emitted = true;
        }
        return name;
    }

    std::string subsurface_medium(MaterialSpec& m, const PbrtParameters& p) {
        if (m.medium_name.empty()) {
            m.medium_name = "subsurface " + std::to_string(m_media.size());
            Json medium = m.subsurface_medium;
            medium["name"] = m.medium_name;
            m_origins.emplace_back("/media/" + std::to_string(m_media.size()),
                                   p.where().file + ": " + p.where().text() + ": the subsurface material");
            m_media.push_back(std::move(medium));
        }
        return m.medium_name;
    }

    std::string m_path, m_integrator_override;
    bool m_lenient;
    fs::path m_dir;
    std::vector<std::string> m_include_stack;
    bool m_world_begun = false;
    GraphicsState m_state;
    std::vector<GraphicsState> m_stack;
    std::vector<Mat4> m_transforms;
    std::map<std::string, Mat4> m_coordinate_systems;
    std::map<std::string, std::shared_ptr<MaterialSpec>> m_named_materials;
    std::map<std::string, MediumSpec> m_named_media;
    std::map<std::string, TextureSpec> m_textures;

    // Options (before WorldBegin), with pbrt-v4's defaults.
    int m_width = 1280, m_height = 720, m_spp = 16, m_seed = 0;
    double m_iso = 100.0, m_exposure_time = 1.0, m_fov = 90.0;
    std::string m_camera_type = "perspective";
    PbrtLocation m_camera_where;
    Mat4 m_camera_from_world{1.0};
    std::optional<double> m_frame_aspect;
    std::optional<std::vector<double>> m_screen_window;
    bool m_filter_given = false;
    Json m_film, m_camera, m_integrator = Json{{"type", "volpath"}, {"max_depth", 5}};

    Json m_media = Json::array(), m_shapes = Json::array(), m_lights = Json::array();
    std::vector<std::pair<std::string, std::string>> m_origins;
    std::vector<std::string> m_warnings;
};

}  // namespace

PbrtTranslation translate_pbrt_scene(const std::string& path, const std::string& integrator, bool lenient) {
    return PbrtSceneReader(path, integrator, lenient).read();
}

bool is_pbrt_scene_path(const std::string& path) {
    const auto ends_with = [&](const std::string& tail) {
        return path.size() >= tail.size() && path.compare(path.size() - tail.size(), tail.size(), tail) == 0;
    };
    return ends_with(".pbrt") || ends_with(".pbrt.gz");
}

}  // namespace pivol
