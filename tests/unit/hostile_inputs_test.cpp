// Every hostile input of tests/hostile/cases.json, given to the pivol binary as a user would: each
// must end with the expected exit code and a message that names the damaged file and says what
// is wrong, and no image may appear. Cases of kind "command" run any pivol command in a folder
// holding a copy of the shipped scenes, after `setup` commands and an optional forged film
// state; they may send a signal and bound how long pivol takes to stop, and name files that must
// be left as they were. The table of hostile inputs in docs/robustness.md is generated from the
// same list (PIVOL_UPDATE_DOCS=1 rewrites it), so the table cannot drift from what is tested.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include "apps/film_state.h"
#include "core/base/json_reader.h"
#include "tests/unit/cli_harness.h"
#include "tests/unit/test_scenes.h"

using namespace pivol;
namespace fs = std::filesystem;

namespace {

const std::string k_source = PIVOL_SOURCE_DIR;
const std::string k_table_begin = "<!-- hostile-inputs: generated from tests/hostile/cases.json -->";
const std::string k_table_end = "<!-- hostile-inputs: end -->";

Json load_cases() { return Json::parse(test::read_text(k_source + "/tests/hostile/cases.json"))["cases"]; }

std::string from_hex(const std::string& hex) {
    std::string bytes;
    for (size_t i = 0; i + 1 < hex.size(); i += 2) bytes += char(std::stoi(hex.substr(i, 2), nullptr, 16));
    return bytes;
}

// The damaged bytes: a shipped file cut short or patched, or text (plus binary data) given inline.
std::string damaged_bytes(const Json& c) {
    std::string bytes = c.contains("from") ? test::read_text(k_source + "/" + c["from"].get<std::string>())
                                           : c.value("text", std::string()) + from_hex(c.value("hex", std::string()));
    if (c.contains("truncate")) bytes.resize(c["truncate"].get<size_t>());
    for (const Json& p : c.value("patch", Json::array())) {
        const std::string patch = from_hex(p["hex"].get<std::string>());
        bytes.replace(p["offset"].get<size_t>(), patch.size(), patch);
    }
    return bytes;
}

std::string scene_with(const std::string& output, const std::string& member) {
    return R"({"version":1, "camera":{"eye":[0,0,40],"look_at":[0,0,0],"fov_y":35},
      "film":{"width":12,"height":8,"spp":1,"output":")" +
           output + R"("},)" + member + R"(,
      "lights":[{"type":"directional","to_light":[-1,1,1],"irradiance":3.14}]})";
}

struct Invocation {
    std::string args;        // what follows `pivol`
    std::string named_file;  // the file (or folder) the message must name
    std::string image;       // the image that must not appear
};

// A film state no render writes, in place of a real one: one pixel's sum, count or next sample
// index set to `value` (a number, or "nan"), through pivol's own writer.
void forge_film_state(const Json& forge, const fs::path& dir) {
    const std::string path = (dir / forge["file"].get<std::string>()).string();
    StoredFilm stored = read_film_state(path);
    Film::Pixel& p = stored.film.pixel(forge["pixel"][0].get<int>(), forge["pixel"][1].get<int>());
    const std::string field = forge["set"];
    const Json& value = forge["value"];
    const double number = value.is_string() ? std::nan("") : value.get<double>();
    if (field == "sumR")
        p.sum.r = number;
    else if (field == "count")
        p.count = uint32_t(number);
    else if (field == "taken")
        p.taken = uint32_t(number);
    else
        ADD_FAILURE() << "cannot forge " << field;
    write_film_exr(path, stored.film, stored.metadata, true);
}

// Kind "command": the files it writes and copies, then the setup's commands, which must succeed;
// the case's command is then what is judged.
Invocation prepare_command(const Json& c, const fs::path& dir) {
    fs::copy(k_source + "/scenes", dir / "scenes", fs::copy_options::recursive);
    const Json files = c.value("write", Json::object());
    for (const auto& [name, text] : files.items())
        std::ofstream((dir / name).string(), std::ios::binary) << text.get<std::string>();
    const Json copies = c.value("copy", Json::object());  // name: the shipped file it copies
    for (const auto& [name, from] : copies.items()) {
        fs::create_directories((dir / name).parent_path());
        fs::copy_file(k_source + "/" + from.get<std::string>(), dir / name);
    }
    for (const Json& step : c.value("setup", Json::array())) {  // pivol's arguments, or {"shell": ...}
        const std::string command = step.is_object() ? step["shell"].get<std::string>()
                                                     : std::string(PIVOL_BINARY) + " " + step.get<std::string>();
        const test::RunResult r =
            test::run_shell("cd " + test::shell_quoted(dir.string()) + " && " + command + " 2>&1");
        EXPECT_EQ(r.exit_code, 0) << step << "\n" << r.output;
    }
    if (c.contains("forge")) forge_film_state(c["forge"], dir);
    return {c["command"], c["names"], c.value("absent", std::string())};
}

// Writes the case's files into `dir` and says how to run it.
Invocation prepare(const Json& c, const fs::path& dir) {
    const std::string kind = c["kind"], exr = (dir / "out.exr").string(), scene = (dir / "scene.json").string();
    const std::string extra = " " + c.value("args", std::string()) + " -q";
    auto write = [&](const std::string& name, const std::string& bytes) {
        std::ofstream((dir / name).string(), std::ios::binary) << bytes;
        return (dir / name).string();
    };
    // The files a scene or pbrt case reads besides itself (textures, included files).
    const Json files = c.value("files", Json::object());
    for (const auto& [name, file] : files.items())
        write(name, file.is_string() ? file.get<std::string>() : damaged_bytes(file));
    if (kind == "command") return prepare_command(c, dir);
    if (kind == "vdb") {
        write("damaged.vdb", damaged_bytes(c));
        write(
            "scene.json",
            scene_with(
                exr,
                R"("media":[{"name":"c","type":"vdb","file":"damaged.vdb","grid":"density","sigma_a":0.1,"sigma_s":1}])"));
        return {"render " + scene + extra, "damaged.vdb", exr};
    }
    if (kind == "obj" || kind == "ply") {
        const std::string mesh = "damaged." + kind;
        write(mesh, damaged_bytes(c));
        write("scene.json", scene_with(exr, R"("media":[{"name":"m","type":"homogeneous","sigma_a":0.1,"sigma_s":1}],
            "shapes":[{"type":"mesh","file":")" +
                                                mesh + R"(","interior":"m"}])"));
        return {"render " + scene + extra, mesh, exr};
    }
    if (kind == "envmap") {  // an environment map made by oiiotool, or shipped bytes damaged
        const std::string map = c.value("map", std::string("damaged.exr"));
        if (c.contains("oiiotool"))
            EXPECT_EQ(test::run_shell("oiiotool " + c["oiiotool"].get<std::string>() + " -o " + (dir / map).string())
                          .exit_code,
                      0);
        else if (c.contains("from"))
            write(map, damaged_bytes(c));
        write("scene.json", R"({"version":1, "camera":{"eye":[0,0,4],"look_at":[0,0,0]},
            "film":{"width":12,"height":8,"spp":1,"output":")" +
                                exr + R"("}, "lights":[{"type":"environment","file":")" + map + R"("}]})");
        return {"render " + scene + extra, map, exr};
    }
    if (kind == "pbrt") {  // a pbrt-v4 scene
        const std::string pbrt = write("scene.pbrt", damaged_bytes(c));
        return {"render " + pbrt + " -o " + exr + extra, c.value("names", std::string("scene.pbrt")), exr};
    }
    if (kind == "scene") {
        write("scene.json", c.value("tiny_scene", false) ? test::tiny_scene(exr, c.value("scene_extra", std::string()))
                                                         : damaged_bytes(c));
        return {"render " + scene + extra, "scene.json", exr};
    }
    write("scene.json", test::tiny_scene(exr));
    if (kind == "resume") {
        const std::string partial = (dir / "damaged.partial.exr").string();
        if (c.value("exr_without_state", false))
            EXPECT_EQ(test::run_pivol("render " + scene + " -q -o " + partial).exit_code, 0);
        else
            write("damaged.partial.exr", damaged_bytes(c));
        return {"render " + scene + " --resume " + partial + extra, "damaged.partial.exr", exr};
    }
    std::string output = c["output"];  // kind "output"
    if (c.contains("link_to")) {
        output = (dir / output).string();
        fs::create_symlink(c["link_to"].get<std::string>(), output);
    }
    return {"render " + scene + " -o " + output + extra, c.value("names", output), ""};
}

}  // namespace

TEST(HostileInputs, EachEndsWithItsExitCodeAndAMessageNamingTheFileAndTheDamage) {
    const Json cases = load_cases();
    ASSERT_GE(cases.size(), 30u);
    int index = 0;
    for (const Json& c : cases) {
#if defined(__SANITIZE_ADDRESS__)
        // A --max-memory cap sized to the release build's resident set cannot hold in this build,
        // whose allocator holds much more: such a case says so in its skip_under_asan.
        if (c.contains("skip_under_asan")) continue;
#endif
        const fs::path dir = test::temp_path("hostile_" + std::to_string(index++));
        fs::remove_all(dir);
        fs::create_directories(dir);
        const Invocation run = prepare(c, dir);
        std::map<std::string, std::string> kept;  // files the command must leave as they were
        for (const Json& f : c.value("unchanged", Json::array())) kept[f] = test::read_text((dir / f).string());
        const std::string pivol = "cd " + test::shell_quoted(dir.string()) + " && ";
        const test::RunResult r =
            c.contains("signal")
                ? test::run_shell(pivol + "timeout --preserve-status -s " + c["signal"]["name"].get<std::string>() +
                                  " " + std::to_string(c["signal"]["after"].get<int>()) + " " + PIVOL_BINARY + " " +
                                  run.args + " 2>&1")
                : test::run_shell(pivol + PIVOL_BINARY + " " + run.args + " 2>&1");
        SCOPED_TRACE(c["input"].get<std::string>() + ": " + c["damage"].get<std::string>() + "\n" + r.output);
        EXPECT_EQ(r.exit_code, c.value("exit", 2));
        EXPECT_NE(r.output.find(c["expect"].get<std::string>()), std::string::npos);
        EXPECT_NE(r.output.find(run.named_file), std::string::npos);
        if (!run.image.empty()) {
            EXPECT_FALSE(fs::exists(dir / run.image));  // an absolute image path stays itself
        }
        for (const auto& [file, bytes] : kept) EXPECT_EQ(test::read_text((dir / file).string()), bytes) << file;
        // Stopping "within a second" of the signal, with a margin for a loaded test machine.
        if (c.contains("signal")) {
            EXPECT_LT(r.seconds, c["signal"]["after"].get<int>() + c["signal"]["within"].get<double>());
        }
    }
}

namespace {

std::string markdown_cell(std::string text) {
    for (size_t at = text.find('|'); at != std::string::npos; at = text.find('|', at + 2)) text.replace(at, 1, "\\|");
    return text;
}

std::string generated_table() {
    std::string table =
        k_table_begin + "\n\n| input | damage | pivol's answer (exit code: part of the message) |\n|---|---|---|\n";
    for (const Json& c : load_cases())
        table += "| " + c["input"].get<std::string>() + " | " + markdown_cell(c["damage"]) + " | " +
                 std::to_string(c.value("exit", 2)) + ": \"" + markdown_cell(c["expect"]) + "\" |\n";
    return table + "\n" + k_table_end;
}

}  // namespace

TEST(HostileInputs, TableInTheDocsIsGeneratedFromTheTestedList) {
    const std::string docs_path = k_source + "/docs/robustness.md";
    std::string docs = test::read_text(docs_path);
    const size_t begin = docs.find(k_table_begin), end = docs.find(k_table_end);
    ASSERT_NE(begin, std::string::npos) << "docs/robustness.md lacks the line " << k_table_begin;
    ASSERT_NE(end, std::string::npos) << "docs/robustness.md lacks the line " << k_table_end;
    const std::string current = docs.substr(begin, end + k_table_end.size() - begin), wanted = generated_table();
    if (current != wanted && std::getenv("PIVOL_UPDATE_DOCS")) {
        docs.replace(begin, current.size(), wanted);
        std::ofstream(docs_path, std::ios::binary) << docs;
        return;
    }
    EXPECT_EQ(current, wanted) << "docs/robustness.md's table of hostile inputs is out of date: rerun this test with "
                                  "PIVOL_UPDATE_DOCS=1 to regenerate it";
}
