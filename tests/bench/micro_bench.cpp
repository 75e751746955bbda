// Google Benchmark micro-benchmarks of the hot loops: density lookup, phase and free-flight sampling,
// transmittance estimators through the reference cloud, boundary queries, and pi-wkb's per-step
// pieces (a quasi-MPP through the cloud, the angular table) and its table build.
// Run: build/bin/pivol_bench (make bench); not part of the test suite.
#include <benchmark/benchmark.h>

#include "accel/scene_transmittance.h"
#include "core/base/sampling.h"
#include "core/media/grid_density.h"
#include "core/media/grid_sources.h"
#include "core/media/phase.h"
#include "core/scene/scene_loader.h"
#include "integrators/multiple_scattering/ms_phase.h"
#include "integrators/pi_wkb/mpp.h"

using namespace pivol;

namespace {
std::shared_ptr<const DensityGrid> cloud_density() {
    static auto grid = load_vdb_density(PIVOL_SOURCE_DIR "/scenes/cloud.vdb", "density", Mat4(1.0),
                                        BadVoxelPolicy::reject, "bench", "/");
    return grid;
}
Medium cloud_medium() {
    return Medium("cloud", PhaseFunction(HenyeyGreensteinPhase{0.85}), {RGB(0.2), RGB(19.8)},
                  std::make_shared<GridDensity>(cloud_density(), "bench", 0.0));
}
}  // namespace

static void BM_DensityLookup(benchmark::State& state) {
    const auto grid = cloud_density();
    SampleStream s(1);
    const Vec3 ext = grid->index_bounds().extent();
    double sum = 0.0;
    for (auto _ : state) sum += grid->lookup_index(Vec3(s.next(), s.next(), s.next()) * ext);
    benchmark::DoNotOptimize(sum);
}
BENCHMARK(BM_DensityLookup);

static void BM_HenyeyGreensteinSample(benchmark::State& state) {
    const PhaseFunction p(HenyeyGreensteinPhase{0.9});
    SampleStream s(2);
    Vec3 w(0, 0, 1);
    for (auto _ : state) w = p.sample(w, s).dir;
    benchmark::DoNotOptimize(w);
}
BENCHMARK(BM_HenyeyGreensteinSample);

static void BM_UnitExponentialSample(benchmark::State& state) {  // every free flight and tentative collision
    SampleStream s(4);
    double sum = 0.0;
    for (auto _ : state) sum += sample_unit_exponential(s.next());
    benchmark::DoNotOptimize(sum);
}
BENCHMARK(BM_UnitExponentialSample);

static void BM_CloudTransmittance(benchmark::State& state) {
    const Medium m = cloud_medium();
    const bool ratio = state.range(0) == 1;
    SampleStream s(3);
    RGB sum;
    for (auto _ : state) {
        const Vec3 d = glm::normalize(Vec3(s.next() - 0.5, 1.0, s.next() - 0.5));
        const Ray r{Vec3(s.next() - 0.5, -1.5, s.next() - 0.5), d};
        sum += segment_transmittance(m, r, 0.0, 4.0,
                                     ratio ? TransmittanceMethod::ratio_tracking : TransmittanceMethod::quadrature, s);
    }
    benchmark::DoNotOptimize(sum);
    state.SetLabel(ratio ? "ratio tracking" : "quadrature");
}
BENCHMARK(BM_CloudTransmittance)->Arg(0)->Arg(1);

static void BM_SphereBoundaryTrace(benchmark::State& state) {
    const Scene scene = load_scene(PIVOL_SOURCE_DIR "/scenes/milk_sphere.json");
    const SceneAccel accel(scene);
    SampleStream s(4);
    RayPath path;
    size_t segments = 0;
    for (auto _ : state) {
        const Ray r{Vec3(0, 0, 50), glm::normalize(Vec3(s.next() - 0.5, s.next() - 0.5, -2.5))};
        accel.trace(r, k_infinity, path);
        segments += path.segments.size();
    }
    benchmark::DoNotOptimize(segments);
}
BENCHMARK(BM_SphereBoundaryTrace);

// One quasi-MPP of l_tot = 20 from the cloud's centre, turning by 90 degrees; items = steps.
static void BM_MppMarchThroughCloud(benchmark::State& state) {
    const Scene scene = load_scene(PIVOL_SOURCE_DIR "/scenes/cloud_vdb.json");
    const SceneAccel accel(scene);
    MppMarchParams params;
    params.max_step = 2.0 * scene.media[0].density().feature_size();
    const MppDirection dir(Vec3(0, 0, -1), Vec3(1, 0, 0));
    int64_t steps = 0;
    Scratch scratch;
    for (auto _ : state)
        steps += march_mpp(scene, accel, 0, Vec3(0.01, 0.02, 0.03), dir, 20.0 / 19.8, 19.8, params, scratch,
                           [](const MppStep&) { return true; })
                     .steps;
    state.SetItemsProcessed(steps);
}
BENCHMARK(BM_MppMarchThroughCloud);

// C(cos gamma; l) per channel at one angle, as each pi-wkb step asks for it.
static void BM_MsAngularTableEval(benchmark::State& state) {
    const MsAngularTable table(PhaseFunction(HenyeyGreensteinPhase{0.85}));
    SampleStream s(5);
    RGB sum;
    for (auto _ : state) sum += table.eval(2.0 * s.next() - 1.0, RGB(7.0, 12.2, 19.0) * (50.0 * s.next()));
    benchmark::DoNotOptimize(sum);
}
BENCHMARK(BM_MsAngularTableEval);

// Building the numeric table (eq. 12, or the Gaussian): part of pi-wkb's preparation.
static void BM_MsAngularTableBuild(benchmark::State& state) {
    const bool gaussian = state.range(0) == 1;
    const PhaseFunction phase =
        gaussian ? PhaseFunction(GaussianPhase(0.11)) : PhaseFunction(HenyeyGreensteinPhase{0.85});
    for (auto _ : state) benchmark::DoNotOptimize(MsAngularTable(phase, MsPhaseMode::paper, MsAngularMode::table));
    state.SetLabel(gaussian ? "Gaussian mu 0.11" : "HG 0.85, eq. 12");
}
BENCHMARK(BM_MsAngularTableBuild)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(1);

BENCHMARK_MAIN();
