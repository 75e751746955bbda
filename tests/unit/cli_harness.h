// Runs the real pivol binary for the command-line tests, the way a user's shell does, and
// builds the tiny scene they render.
#pragma once
#include <sys/wait.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>

namespace pivol::test {

struct RunResult {
    int exit_code;
    std::string output;  // stdout and stderr
    double seconds = 0.0;
};

// Runs a shell command line and collects what it writes.
inline RunResult run_shell(const std::string& command) {
    const auto start = std::chrono::steady_clock::now();
    FILE* pipe = popen(command.c_str(), "r");
    std::string output;
    char buf[4096];
    for (size_t n; pipe && (n = fread(buf, 1, sizeof buf, pipe)) > 0;) output.append(buf, n);
    const int status = pipe ? pclose(pipe) : -1;
    return {WEXITSTATUS(status), output,
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()};
}

// One shell word, whatever `text` holds: single quotes, with each quote closed, escaped and
// reopened.
inline std::string shell_quoted(const std::string& text) {
    std::string q = "'";
    for (char c : text) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

// pivol with these arguments; stderr is a pipe, not a terminal.
inline RunResult run_pivol(const std::string& args) {
    return run_shell(std::string(PIVOL_BINARY) + " " + args + " 2>&1");
}

// pivol with these arguments (quiet), sent SIGINT after `seconds`.
inline RunResult run_pivol_interrupted(const std::string& args, int seconds) {
    return run_shell("timeout --preserve-status -s INT " + std::to_string(seconds) + " " + std::string(PIVOL_BINARY) +
                     " " + args + " --quiet 2>&1");
}

// A homogeneous sphere, 12x8 pixels at 2 spp: renders in milliseconds.
inline std::string tiny_scene(const std::string& output, const std::string& extra = "") {
    return R"({"version":1, "camera":{"eye":[0,0,40],"look_at":[0,0,0],"fov_y":35},
      "film":{"width":12,"height":8,"spp":2,"output":")" +
           output + R"("},
      "media":[{"name":"m","type":"homogeneous","sigma_a":0.01,"sigma_s":1,"phase":"henyey_greenstein","g":0.9}],
      "shapes":[{"type":"sphere","radius":10,"interior":"m"}],
      "lights":[{"type":"directional","to_light":[-1,1,1],"irradiance":3.14}])" +
           extra + "}";
}

inline std::string read_text(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace pivol::test
