// Scene parsing: a valid scene round-trips into the expected structures, and every
// documented error names the file, the JSON pointer and the problem.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/media/slab_reflectance.h"
#include "core/scene/scene_loader.h"
#include "integrators/interface/integrator.h"
#include "tests/unit/test_scenes.h"

using namespace pivol;

namespace {

const char* k_base = R"({
  "version": 1,
  "camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0]},
  "film": {"width": 8, "height": 6, "spp": 2, "output": "out.exr"},
  "media": [{"name": "m", "type": "homogeneous", "sigma_a": [0.1, 0.2, 0.3], "sigma_s": 1.0,
             "phase": "henyey_greenstein", "g": 0.5}],
  "shapes": [{"type": "sphere", "radius": 1, "interior": "m"}],
  "lights": [{"type": "directional", "to_light": [0, 2, 0], "irradiance": 3.14}]
})";

// The error message of parsing `text` with `overrides`, or "" if it parsed.
std::string error_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
    try {
        parse_scene(text, "test.json", overrides);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST(SceneJson, ParsesTheBaseScene) {
    const Scene s = parse_scene(k_base, "test.json");
    ASSERT_EQ(s.media.size(), 1u);
    EXPECT_EQ(s.media[0].unit().sigma_s, RGB(1.0));
    EXPECT_EQ(s.media[0].unit().sigma_a, RGB(0.1, 0.2, 0.3));
    EXPECT_TRUE(s.media[0].uniform());
    EXPECT_DOUBLE_EQ(s.media[0].phase().mean_cosine(), 0.5);
    ASSERT_EQ(s.regions.size(), 1u);
    EXPECT_EQ(s.regions[0].shape, 0);
    ASSERT_EQ(s.lights.size(), 1u);
    EXPECT_FALSE(s.lights[0]->position());  // directional: infinitely far away
    EXPECT_NEAR(glm::length(s.lights[0]->arrival(Vec3(0.0)).to_light - Vec3(0, 1, 0)), 0.0, 1e-15);  // normalised
    EXPECT_EQ(s.film.width, 8);
    EXPECT_EQ(s.integrator.name, "direct");
}

TEST(SceneJson, OverridesUseJsonPointers) {
    const Scene s = parse_scene(k_base, "test.json", {"media/0/g=0.8", "/film/spp=7", "media/0/sigma_a/1=2"});
    EXPECT_DOUBLE_EQ(s.media[0].phase().mean_cosine(), 0.8);
    EXPECT_EQ(s.film.spp, 7);
    EXPECT_EQ(s.media[0].unit().sigma_a, RGB(0.1, 2.0, 0.3));
    // sigma_s is a single number, so /media/0/sigma_s/1 has no parent array to write into.
    EXPECT_NE(error_of(k_base, {"media/0/sigma_s/1=2"}).find("/media/0/sigma_s/1: override target's parent"),
              std::string::npos);
}

TEST(SceneJson, AlbedoAndSigmaT) {
    const Scene s =
        parse_scene(k_base, "test.json",
                    {"/media/0={\"name\":\"m\",\"type\":\"homogeneous\",\"albedo\":0.75,\"sigma_t\":[4,8,2]}"});
    EXPECT_EQ(s.media[0].unit().sigma_s, RGB(3, 6, 1.5));
    EXPECT_EQ(s.media[0].unit().sigma_a, RGB(1, 2, 0.5));
}

TEST(SceneJson, MeasuredPresetsAreDeReducedAndInTheScenesUnits) {
    // Jensen et al. 2001's skin1, sigma'_s = (0.74, 0.88, 1.01) and sigma_a = (0.032, 0.17, 0.48)
    // per mm: with g = 0.8 sigma_s = sigma'_s / 0.2; in centimetres ten times as much per unit.
    const std::string skin =
        "/media/0={\"name\":\"m\",\"type\":\"homogeneous\",\"preset\":\"skin1\","
        "\"phase\":\"henyey_greenstein\",\"g\":0.8}";
    const Scene mm = parse_scene(k_base, "test.json", {"/units=\"mm\"", skin});
    EXPECT_NEAR(mm.media[0].unit().sigma_s.r, 3.7, 1e-12);
    EXPECT_NEAR(mm.media[0].unit().sigma_s.b, 5.05, 1e-12);
    EXPECT_NEAR(mm.media[0].unit().sigma_a.g, 0.17, 1e-15);
    const Scene cm = parse_scene(k_base, "test.json", {"/units=\"cm\"", skin, "/media/0/scale=0.5"});
    EXPECT_NEAR(cm.media[0].unit().sigma_s.r, 3.7 * 10 * 0.5, 1e-11);
    EXPECT_NEAR(cm.media[0].unit().sigma_a.b, 0.48 * 10 * 0.5, 1e-12);
    // The scene's default unit is the metre.
    const Scene m = parse_scene(k_base, "test.json", {skin});
    EXPECT_NEAR(m.media[0].unit().sigma_a.r, 32.0, 1e-10);
}

TEST(SceneJson, ReflectanceAndMeanFreePathGiveTheExtinctionAndAnAlbedoBelowOne) {
    const Scene s = parse_scene(k_base, "test.json",
                                {"/media/0={\"name\":\"m\",\"type\":\"homogeneous\",\"reflectance\":[0.2,0.5,0.8],"
                                 "\"mfp\":[0.5,1,2],\"phase\":\"henyey_greenstein\",\"g\":0.5}"});
    const Coefficients& c = s.media[0].unit();
    EXPECT_NEAR(c.sigma_t().r, 2.0, 1e-12);
    EXPECT_NEAR(c.sigma_t().g, 1.0, 1e-12);
    EXPECT_NEAR(c.sigma_t().b, 0.5, 1e-12);
    // A brighter colour needs less absorption, and each albedo reflects what was asked for.
    const RGB albedo = c.sigma_s / c.sigma_t();
    EXPECT_LT(albedo.r, albedo.g);
    EXPECT_LT(albedo.g, albedo.b);
    EXPECT_LT(albedo.b, 1.0);
    EXPECT_NEAR(semi_infinite_diffuse_reflectance(albedo.g, 0.5), 0.5, 1e-6);
}

struct ErrorCase {
    const char* name;
    std::vector<std::string> overrides;
    const char* expected;  // a substring of the message: pointer and problem
};

TEST(SceneJson, EveryDocumentedErrorNamesFilePointerAndProblem) {
    const std::vector<ErrorCase> cases = {
        {"unknown top-level field", {"/colour=1"}, "/colour: unknown field"},
        {"unknown medium field", {"/media/0/sigma_x=1"}, "/media/0/sigma_x: unknown field"},
        {"wrong type", {"/film/width=\"wide\""}, "/film/width: expected an integer"},
        {"zero resolution", {"/film/width=0"}, "/film/width: value 0 is out of range"},
        {"negative spp", {"/film/spp=-4"}, "/film/spp: value -4 is out of range"},
        {"absurd size",
         {"/film/width=60000", "/film/height=60000"},
         "/film/width: the film of 60000 x 60000 pixels needs 1.2 TiB, but only"},
        {"negative coefficient",
         {"/media/0/sigma_a/1=-0.5"},
         "/media/0/sigma_a/1: value -0.500000 is below the minimum"},
        {"rgb of wrong length", {"/media/0/sigma_a=[1,2]"}, "/media/0/sigma_a: expected 3 numbers"},
        {"g out of range", {"/media/0/g=1.0"}, "/media/0/g: value 1 is out of range"},
        {"missing g", {"/media/0/g=null"}, "/media/0/g: expected a number"},
        {"unknown phase",
         {"/media/0/phase=\"rayleigh\""},
         "/media/0/phase: unknown value \"rayleigh\"; expected one of"},
        {"unknown medium type", {"/media/0/type=\"fog\""}, "/media/0/type: unknown value \"fog\""},
        {"albedo above one",
         {"/media/0={\"name\":\"m\",\"type\":\"homogeneous\",\"albedo\":1.5,\"sigma_t\":1}"},
         "/media/0/albedo: albedo must lie in [0, 1]"},
        {"both parametrisations",
         {"/media/0/albedo=0.5"},
         "/media/0/albedo: give one of sigma_a and sigma_s, albedo and sigma_t, reflectance and mfp, or preset, not "
         "sigma_a and albedo"},
        {"preset beside coefficients",
         {"/media/0/preset=\"skin1\""},
         "/media/0/preset: give one of sigma_a and sigma_s, albedo and sigma_t, reflectance and mfp, or preset, not "
         "sigma_a and preset"},
        {"unknown preset",
         {"/media/0={\"name\":\"m\",\"type\":\"homogeneous\",\"preset\":\"skin3\"}"},
         "/media/0/preset: unknown measured medium \"skin3\"; did you mean skin1, skin2?"},
        {"preset far from every name",
         {"/media/0={\"name\":\"m\",\"type\":\"homogeneous\",\"preset\":\"jade\"}"},
         "/media/0/preset: unknown measured medium \"jade\"; the presets are apple, chicken1"},
        {"reflectance of one",
         {"/media/0={\"name\":\"m\",\"type\":\"homogeneous\",\"reflectance\":[0.5,1,0.5],\"mfp\":1}"},
         "/media/0/reflectance: reflectance must lie in [0, 1)"},
        {"zero mean free path",
         {"/media/0={\"name\":\"m\",\"type\":\"homogeneous\",\"reflectance\":0.5,\"mfp\":[1,0,1]}"},
         "/media/0/mfp: the mean free path must be positive"},
        {"reflectance without mfp",
         {"/media/0={\"name\":\"m\",\"type\":\"homogeneous\",\"reflectance\":0.5}"},
         "/media/0/mfp"},
        {"reflectance with the gaussian lobe",
         {"/media/0={\"name\":\"m\",\"type\":\"homogeneous\",\"reflectance\":0.5,\"mfp\":1,"
          "\"phase\":\"gaussian\",\"mu\":0.3}"},
         "/media/0/reflectance: reflectance and mfp are inverted for Henyey-Greenstein scattering"},
        {"undefined medium",
         {"/shapes/0/interior=\"milk\""},
         "/shapes/0/interior: no medium named \"milk\"; media defined: m"},
        {"duplicate medium",
         {"/media/1={\"name\":\"m\",\"type\":\"homogeneous\",\"sigma_a\":0,\"sigma_s\":1}"},
         "/media/1/name: a medium named \"m\" is already defined"},
        {"unbounded homogeneous",
         {"/shapes=[]"},
         "/media/0: homogeneous medium \"m\" is not the interior of any shape"},
        {"negative radius", {"/shapes/0/radius=-1"}, "/shapes/0/radius: expected a positive number"},
        {"zero direction", {"/lights/0/to_light=[0,0,0]"}, "/lights/0/to_light: expected a non-zero direction"},
        {"two environments",
         {"/lights/1={\"type\":\"environment\",\"radiance\":1}", "/lights/2={\"type\":\"environment\",\"radiance\":1}"},
         "/lights/2/type: only one environment light"},
        {"map and radiance",
         {"/lights/1={\"type\":\"environment\",\"radiance\":1,\"file\":\"sky.exr\"}"},
         "/lights/1/radiance: give either a uniform \"radiance\" or a map \"file\", not both"},
        {"scale of a uniform sky",
         {"/lights/1={\"type\":\"environment\",\"radiance\":1,\"scale\":2}"},
         "/lights/1/scale: applies to a map (\"file\")"},
        {"missing map",
         {"/lights/1={\"type\":\"environment\",\"file\":\"nope.exr\"}"},
         "/lights/1/file: environment map \"nope.exr\" does not exist"},
        {"zero map scale",
         {"/lights/1={\"type\":\"environment\",\"file\":\"nope.exr\",\"scale\":0}"},
         "/lights/1/scale: expected a positive number"},
        {"rotation without an angle",
         {"/lights/1={\"type\":\"environment\",\"file\":\"nope.exr\",\"rotation\":[0,1,0]}"},
         "/lights/1/rotation: expected [axis_x, axis_y, axis_z, degrees]"},
        {"zero rotation axis",
         {"/lights/1={\"type\":\"environment\",\"file\":\"nope.exr\",\"rotation\":[0,0,0,30]}"},
         "/lights/1/rotation: the rotation axis is zero"},
        {"eye equals look_at", {"/camera/look_at=[0,0,5]"}, "/camera/look_at: look_at equals eye"},
        {"up along view", {"/camera/up=[0,0,1]"}, "/camera/up: up is parallel to the view direction"},
        {"bad fov", {"/camera/fov_y=180"}, "/camera/fov_y: expected a field of view in (0, 180)"},
        {"orthographic without height", {"/camera/type=\"orthographic\""}, "/camera/view_height: required"},
        {"missing film", {"/film=null"}, "/film: expected an object"},
        {"missing mesh file",
         {"/shapes/0={\"type\":\"mesh\",\"file\":\"nope.obj\",\"interior\":\"m\"}"},
         "/shapes/0/file: mesh file \"nope.obj\" does not exist"},
        {"missing vdb file",
         {"/media/0={\"name\":\"m\",\"type\":\"vdb\",\"file\":\"nope.vdb\",\"sigma_a\":0,\"sigma_s\":1}"},
         "/media/0/file: VDB file \"nope.vdb\" does not exist"},
        {"inert shape", {"/shapes/0/interior=null"}, "/shapes/0/interior: expected a string"},
        {"opaque boundary",
         {"/shapes/0/material={\"type\":\"diffuse\"}"},
         "/shapes/0/material: an opaque (diffuse) surface cannot bound"},
        {"zero ior",
         {"/shapes/0/material={\"type\":\"dielectric\",\"ior\":0}"},
         "/shapes/0/material/ior: expected a positive number"},
        {"negative ior",
         {"/shapes/0/material={\"type\":\"dielectric\",\"ior\":-1.5}"},
         "/shapes/0/material/ior: expected a positive number"},
        // 1e999 is no JSON number (nor are NaN and infinity); a finite ior is all that gets through.
        {"infinite ior",
         {"/shapes/0/material={\"type\":\"dielectric\",\"ior\":1.5}", "/shapes/0/material/ior=1e999"},
         "/shapes/0/material/ior: expected a number, got \"1e999\""},
        {"missing ior", {"/shapes/0/material={\"type\":\"dielectric\"}"}, "/shapes/0/material/ior: required"},
        {"dielectric with reflectance",
         {"/shapes/0/material={\"type\":\"dielectric\",\"ior\":1.5,\"reflectance\":1}"},
         "/shapes/0/material/reflectance: "},
        {"open dielectric mesh",
         {"/shapes/0={\"type\":\"mesh\",\"file\":\"" PIVOL_SOURCE_DIR
          "/scenes/tests/open_box.obj\",\"material\":{\"type\":\"dielectric\",\"ior\":1.5}}"},
         "/scenes/tests/open_box.obj\" bounds a dielectric but is not closed: 4 open edges"},
        {"nested dielectrics",
         {"/shapes/0/material={\"type\":\"dielectric\",\"ior\":1.3}",
          "/shapes/1={\"type\":\"sphere\",\"radius\":0.5,\"material\":{\"type\":\"dielectric\",\"ior\":1.5}}"},
         "/shapes/1/material: dielectric shape 1's bounding box overlaps dielectric shape 0's; nested or "
         "intersecting dielectrics are not supported"},
        {"inline mesh index past its vertices",
         {"/shapes/0={\"type\":\"mesh\",\"vertices\":[0,0,0,1,0,0,0,1,0],\"triangles\":[0,1,3],\"interior\":\"m\"}"},
         "/shapes/0/triangles: entry 2 (3) is not the index of one of the 3 vertices"},
        {"inline mesh and a file",
         {"/shapes/0={\"type\":\"mesh\",\"file\":\"a.obj\",\"vertices\":[0,0,0],\"triangles\":[0,0,0]}"},
         "/shapes/0/file: give the mesh either as a \"file\" or as \"vertices\" and \"triangles\", not both"},
        {"projective matrix",
         {"/media/0={\"name\":\"m\",\"type\":\"grid\",\"resolution\":[1,1,1],\"density\":[1],\"sigma_a\":1,"
          "\"sigma_s\":1,\"transform\":{\"matrix\":[1,0,0,0,0,1,0,0,0,0,1,0,0,0,1,1]}}"},
         "/media/0/transform/matrix: the last row must be 0 0 0 1 (affine)"},
        {"grid of the wrong size",
         {"/media/0={\"name\":\"m\",\"type\":\"grid\",\"resolution\":[2,1,1],\"density\":[1],\"sigma_a\":1,"
          "\"sigma_s\":1}"},
         "/media/0/density: expected 2 numbers (nx ny nz), got 1"},
        {"negative grid density",
         {"/media/0={\"name\":\"m\",\"type\":\"grid\",\"resolution\":[2,1,1],\"density\":[1,-1],\"sigma_a\":1,"
          "\"sigma_s\":1}"},
         "/media/0/density: entry 1 is not a finite, non-negative number"},
        {"override without parent", {"/nothing/here=1"}, "/nothing/here: override target's parent does not exist"},
        {"override without =", {"film/spp"}, "is not of the form path=value"},
        {"bad version", {"/version=2"}, "/version: value 2 is out of range [1, 1]"},
        {"open mesh",
         {"/shapes/0={\"type\":\"mesh\",\"file\":\"" PIVOL_SOURCE_DIR
          "/scenes/tests/open_box.obj\",\"interior\":\"m\"}"},
         "/scenes/tests/open_box.obj\" bounds a medium but is not closed: 4 open edges, e.g. ("},
    };
    for (const ErrorCase& c : cases) {
        const std::string msg = error_of(k_base, c.overrides);
        EXPECT_NE(msg.find(c.expected), std::string::npos) << c.name << ": got \"" << msg << "\"";
        EXPECT_EQ(msg.rfind("test.json: ", 0), 0u) << c.name << ": " << msg;
    }
}

TEST(SceneJson, InlineMeshesAndMatricesPlaceTheTriangles) {
    // A tetrahedron given inline, turned by a matrix (rows: x -> y, y -> -x) and moved by +2 in z.
    const Scene s = parse_scene(k_base, "test.json",
                                {"/shapes/0={\"type\":\"mesh\",\"vertices\":[0,0,0,1,0,0,0,1,0,0,0,1],"
                                 "\"triangles\":[0,2,1,0,1,3,0,3,2,1,2,3],\"interior\":\"m\","
                                 "\"transform\":{\"matrix\":[0,-1,0,0,1,0,0,0,0,0,1,2,0,0,0,1]}}"});
    ASSERT_EQ(s.shapes[0].mesh.triangles.size(), 4u);
    EXPECT_NEAR(s.shapes[0].bounds.lo.x, -1.0, 1e-12);
    EXPECT_NEAR(s.shapes[0].bounds.hi.y, 1.0, 1e-12);
    EXPECT_NEAR(s.shapes[0].bounds.lo.z, 2.0, 1e-12);
    EXPECT_NEAR(s.shapes[0].bounds.hi.z, 3.0, 1e-12);
}

TEST(SceneJson, ParsesDielectricMaterials) {
    const Scene glass = parse_scene(k_base, "test.json", {"/shapes/0/material={\"type\":\"dielectric\",\"ior\":1.35}"});
    ASSERT_TRUE(glass.shapes[0].dielectric());
    EXPECT_EQ(glass.shapes[0].dielectric()->ior, 1.35);
    EXPECT_EQ(glass.first_dielectric_shape(), 0);
    EXPECT_EQ(glass.regions.size(), 1u);  // the medium inside stays
    // Index 1 is no interface: kept as an index-matched boundary, with or without interior.
    const Scene matched = parse_scene(k_base, "test.json", {"/shapes/0/material={\"type\":\"dielectric\",\"ior\":1}"});
    EXPECT_TRUE(matched.shapes[0].index_matched());
    EXPECT_EQ(matched.first_dielectric_shape(), -1);
    const Scene empty = parse_scene(k_base, "test.json",
                                    {"/shapes/0/interior=\"m\"",
                                     "/shapes/1={\"type\":\"sphere\",\"center\":[3,0,0],"
                                     "\"radius\":1,\"material\":{\"type\":\"dielectric\",\"ior\":1.5}}"});
    EXPECT_TRUE(empty.shapes[1].dielectric());
    EXPECT_EQ(empty.regions.size(), 1u);  // glass without interior adds no region
}

TEST(SceneJson, SyntaxErrorsGiveLineAndColumn) {
    const std::string msg = error_of("{\n  \"version\": 1,\n  \"film\": {\"width\": 8,,}\n}");
    EXPECT_NE(msg.find("test.json: line 3, column"), std::string::npos) << msg;
    EXPECT_NE(error_of("{\"version\": 1").find("invalid JSON"), std::string::npos);
    EXPECT_NE(error_of("").find("invalid JSON"), std::string::npos);
    EXPECT_NE(error_of("[1, 2]").find("expected an object"), std::string::npos);
}

TEST(SceneJson, NonFiniteNumbersAreRejected) {
    // JSON has no NaN; 1e999 overflows to infinity in the parser and must not get through.
    EXPECT_NE(error_of(k_base, {"/media/0/sigma_s=1e999"}).find("/media/0/sigma_s: expected"), std::string::npos);
    const std::string in_file = std::string(k_base).replace(std::string(k_base).find("1.0"), 3, "1e999");
    EXPECT_NE(error_of(in_file).find("invalid JSON"), std::string::npos);
}

TEST(SceneJson, MissingAndFolderSceneFiles) {
    try {
        load_scene("/nonexistent/scene.json");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("/nonexistent/scene.json: the scene file does not exist"),
                  std::string::npos);
    }
    try {
        load_scene(PIVOL_SOURCE_DIR "/scenes");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("is a folder"), std::string::npos);
    }
}

TEST(SceneJson, IntegratorParametersAreChecked) {
    auto integrator_error = [](const std::vector<std::string>& ov) -> std::string {
        try {
            const Scene s = parse_scene(k_base, "test.json", ov);
            create_integrator(s.integrator, s.file);
        } catch (const InputError& e) {
            return e.what();
        }
        return "";
    };
    EXPECT_EQ(integrator_error({"/integrator={\"type\":\"direct\",\"scatter_samples\":8}"}), "");
    EXPECT_NE(integrator_error({"/integrator={\"type\":\"magic\"}"})
                  .find("/integrator/type: unknown integrator \"magic\"; known integrators: diffusion, direct"),
              std::string::npos);
    EXPECT_NE(integrator_error({"/integrator={\"type\":\"direct\",\"spp\":8}"}).find("/integrator/spp: unknown field"),
              std::string::npos);
    EXPECT_NE(integrator_error({"/integrator={\"type\":\"direct\",\"scatter_samples\":0}"})
                  .find("/integrator/scatter_samples"),
              std::string::npos);
}

TEST(SceneJson, CommandLineIntegratorStartsFromDefaults) {
    const std::string with_params =
        std::string(k_base).insert(1, "\"integrator\": {\"type\": \"direct\", \"scatter_samples\": 8},");
    const Scene same = parse_scene(with_params, "t.json", {}, "direct");
    EXPECT_EQ(same.integrator.params.value("scatter_samples", 0), 8);
}

TEST(SceneJson, ReferenceScenesParse) {
    for (const char* name : {"milk_sphere", "cloud_vdb", "cloud_sky"}) {
        const Scene s = load_scene(std::string(PIVOL_SOURCE_DIR) + "/scenes/" + name + ".json");
        EXPECT_EQ(s.film.width, 512);
        EXPECT_EQ(s.film.height, 384);
        EXPECT_EQ(s.lights.size(), 1u);
    }
}

// compare loads a scene once and makes each integrator's scene from it: the result must be the
// scene a fresh load with that integrator gives, and making it must read no file.
TEST(SceneJson, WithIntegratorEqualsAFreshLoadAndReadsNoFile) {
    const std::string dir = test::temp_path("with_integrator");
    std::filesystem::create_directories(dir);
    std::filesystem::copy_file(PIVOL_SOURCE_DIR "/scenes/cloud.vdb", dir + "/cloud.vdb",
                               std::filesystem::copy_options::overwrite_existing);
    std::filesystem::copy_file(PIVOL_SOURCE_DIR "/scenes/cloud_vdb.json", dir + "/scene.json",
                               std::filesystem::copy_options::overwrite_existing);
    const std::vector<std::string> overrides = {"/film/width=40", "/integrator/light_cache=false"};
    const std::vector<std::string> names = {"direct", "pi-wkb", "volpath", "mc-raymarch"};
    std::vector<Scene> fresh;
    for (const std::string& name : names) fresh.push_back(load_scene(dir + "/scene.json", overrides, name));
    const Scene loaded = load_scene(dir + "/scene.json", overrides);
    std::filesystem::remove(dir + "/cloud.vdb");  // nothing may read it again
    for (size_t i = 0; i < names.size(); ++i) {
        const Scene s = with_integrator(loaded, names[i]);
        EXPECT_EQ(s.integrator.name, fresh[i].integrator.name);
        EXPECT_EQ(s.integrator.params, fresh[i].integrator.params) << names[i];
        EXPECT_EQ(s.content_hash, fresh[i].content_hash) << names[i];
        EXPECT_EQ(s.scene_only_hash, fresh[i].scene_only_hash) << names[i];
        EXPECT_EQ(s.resolved_json, fresh[i].resolved_json) << names[i];
        EXPECT_EQ(s.film.width, 40);
        EXPECT_EQ(&s.media[0].density(), &loaded.media[0].density()) << "the grid was not shared";
    }
    EXPECT_NE(fresh[0].content_hash, fresh[2].content_hash);  // the integrator is part of the image
    EXPECT_EQ(fresh[0].scene_only_hash, fresh[2].scene_only_hash);
}
