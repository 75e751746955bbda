// Runs the pivol binary as a user would, for the end-to-end tests: the exit code and
// everything it printed.
#pragma once
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace pivol::test {

struct RunResult {
    int exit_code;
    std::string output;  // stdout and stderr
};

// `args` go through the shell as written.
inline RunResult run_pivol(const std::string& args) {
    const std::string cmd = std::string(PIVOL_BINARY) + " " + args + " 2>&1";
    FILE* pipe = popen(cmd.c_str(), "r");
    std::string out;
    std::array<char, 4096> buf;
    while (size_t n = fread(buf.data(), 1, buf.size(), pipe)) out.append(buf.data(), n);
    const int status = pclose(pipe);
    return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), out};
}

// A small, valid scene (a scattering sphere under the sun) rendering to `output`; `extra`
// (starting with a comma) adds top-level members.
inline std::string tiny_scene_json(const std::string& output, const std::string& extra = "") {
    return R"({"version":1, "camera":{"eye":[0,0,40],"look_at":[0,0,0],"fov_y":35},
      "film":{"width":12,"height":8,"spp":2,"output":")" + output + R"("},
      "media":[{"name":"m","type":"homogeneous","sigma_a":0.01,"sigma_s":1,"phase":"henyey_greenstein","g":0.9}],
      "shapes":[{"type":"sphere","radius":10,"interior":"m"}],
      "lights":[{"type":"directional","to_light":[-1,1,1],"irradiance":3.14}])" + extra + "}";
}

}  // namespace pivol::test
