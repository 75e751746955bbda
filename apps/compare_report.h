// The files of a comparison: results.csv, results.json, error_vs_time.png (gnuplot),
// strip.png and report.md, all in the output folder.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "apps/metrics.h"
#include "core/base/json_reader.h"

namespace pivol {

// One integrator's image at one time budget.
struct ComparisonRow {
    std::string integrator;
    double budget = 0.0;           // seconds asked for
    double render_seconds = 0.0;   // of the progressive render when the image was taken (and its denoising)
    double prepare_seconds = 0.0;  // BVH, caches and tables before the first sample
    int spp = 0;
    ImageMetrics metrics;
    RGB relative_bias;  // mean bias / reference mean, per channel
    std::string image;  // the EXR of this row, relative to the output folder
};

struct ReferenceInfo {
    std::string path;  // relative to the output folder, or as given
    std::string description;
    RGB mean;
    std::optional<ReferenceNoise> noise;  // none for a reference without variance channels
};

struct Comparison {
    std::string scene_file, scene_hash, machine;
    int threads = 0, width = 0, height = 0;
    double epsilon = 0.01;
    ReferenceInfo reference;
    std::vector<ComparisonRow> rows;
    std::string strip;  // file name of the image strip
    std::string strip_description;
};

void write_results_csv(const std::string& path, const Comparison& c);
// What results.json holds (and report.html shows).
Json results_json(const Comparison& c);
void write_results_json(const std::string& path, const Comparison& c);
// Runs gnuplot; returns false (with the reason in `why`) if no plot could be made.
bool plot_error_vs_time(const std::string& folder, const Comparison& c, std::string& why);
void write_report_markdown(const std::string& path, const Comparison& c, bool have_plot, const std::string& plot_note);

// "Intel(R) Xeon(R) ... (2 cores)" from /proc/cpuinfo.
std::string describe_machine();

}  // namespace pivol
