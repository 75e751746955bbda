# Thin wrapper around CMake (as OpenImageIO's Makefile is): installs missing Debian packages,
# configures, builds, and runs. `cmake -S . -B build && cmake --build build` builds the same.
BUILD_DIR ?= build
JOBS ?= $(shell nproc)

.PHONY: all deps build install demo test bench bench-translucent sparse-stress check-sanitize check-thread fuzz format check-format clean

all: build

deps:
	@tools/install-deps.sh

build: deps
	@cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release > /dev/null
	@cmake --build $(BUILD_DIR) -j $(JOBS)

# Renders the default scene (skim milk sphere, paper Fig. 4 setting) with mc-similarity, the
# integrator for translucent objects, for DEMO_SECONDS at exposure 0 and half the scene's size,
# and writes its denoised image beside the unbiased one (--denoise).
# The scene's own integrator stays `direct`, single scattering: the paper's comparison and the
# benchmarks' timed render, which shows 1 % of the milk's light (scenes/README.md).
DEMO_SECONDS ?= 40
demo: build
	@mkdir -p out
	@$(BUILD_DIR)/bin/pivol render scenes/milk_sphere.json --integrator mc-similarity --time-budget $(DEMO_SECONDS) \
		--width 256 --height 192 --exposure 0 --denoise -o out/milk_sphere.exr --png out/milk_sphere.png
	@echo "Images: $(CURDIR)/out/milk_sphere.exr (linear float, unbiased) and $(CURDIR)/out/milk_sphere.png (sRGB preview);"
	@echo "denoised: $(CURDIR)/out/milk_sphere.denoised.exr and $(CURDIR)/out/milk_sphere.denoised.png"

# Installs pivol (and its OpenImageIO module) into /usr/local/bin and the Python module where
# /usr/bin/python3 finds it (docs/python.md); run as root.
install: build
	@cmake --install $(BUILD_DIR)

# Builds and runs the whole test suite.
test: build
	@cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

# Both sanitizer targets, build (its test discovery runs the tests) and run, go with
# UCX_MEM_EVENTS=no: MPICH's UCX hooks madvise and mmap as it is loaded, which crashes
# ThreadSanitizer's interceptors when a thread exits (in every process, MPI or not); pivol needs
# none of those hooks (they serve RDMA registration caches).
check-sanitize check-thread: export UCX_MEM_EVENTS = no

# The test suite under AddressSanitizer + UndefinedBehaviorSanitizer (a separate build folder,
# RelWithDebInfo); half an hour or more on 2 cores, so not part of `make test` (docs/testing.md).
check-sanitize: deps
	@cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPIVOL_SANITIZE=address,undefined > /dev/null
	@cmake --build build-asan -j $(JOBS)
	@cd build-asan && ASAN_OPTIONS=detect_leaks=1 LSAN_OPTIONS=suppressions=$(CURDIR)/tools/lsan.supp UBSAN_OPTIONS=print_stacktrace=1 ctest --output-on-failure -j $(JOBS)

# The test suite under ThreadSanitizer (build-tsan/, RelWithDebInfo). pivol's parallel loops
# run on std::threads in this build so the sanitizer sees every hand-over (core/base/parallel.h);
# tools/tsan.supp silences what happens inside Debian's uninstrumented Embree, OpenVDB and
# OpenImageIO. Any report fails the test that produced it; about 40 minutes on 2 cores.
check-thread: deps
	@cmake -S . -B build-tsan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPIVOL_SANITIZE=thread > /dev/null
	@cmake --build build-tsan -j $(JOBS)
	@cd build-tsan && TSAN_OPTIONS="suppressions=$(CURDIR)/tools/tsan.supp halt_on_error=1" ctest --output-on-failure -j $(JOBS)

# libFuzzer on the scene parser, the PLY and OBJ readers, the VDB loader and the EXR reader (clang, ASan + UBSan),
# FUZZ_SECONDS each, seeded from the shipped scenes, meshes, grids and sky map, a small render, and
# VDB files of every variant (tools/make_vdb_seeds.cpp). An input that runs past FUZZ_TIMEOUT seconds is a finding
# like a crash. Findings land in build-fuzz/crashes/; keep each as a regression file in
# tests/fuzz/regressions/ (the test suite replays them).
FUZZ_SECONDS ?= 120
FUZZ_TIMEOUT ?= 10
export UBSAN_OPTIONS = suppressions=$(CURDIR)/tools/ubsan.supp:halt_on_error=1:print_stacktrace=1
FUZZ_FLAGS = -max_total_time=$(FUZZ_SECONDS) -timeout=$(FUZZ_TIMEOUT) -rss_limit_mb=4096 \
  -artifact_prefix=build-fuzz/crashes/ -print_final_stats=1
fuzz: build
	@PIVOL_EXTRA_PACKAGES="clang-14 libclang-rt-14-dev" tools/install-deps.sh
	@CC=clang-14 CXX=clang++-14 cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPIVOL_FUZZ=ON \
	  -DPIVOL_BUILD_TESTS=OFF -DPIVOL_SANITIZE=address,undefined > /dev/null
	@cmake --build build-fuzz -j $(JOBS) --target fuzz_scene fuzz_ply fuzz_obj fuzz_vdb fuzz_exr fuzz_pbrt
	@cmake --build $(BUILD_DIR) -j $(JOBS) --target make_vdb_seeds
	@mkdir -p build-fuzz/corpus_scene build-fuzz/corpus_ply build-fuzz/corpus_obj build-fuzz/corpus_vdb build-fuzz/corpus_exr build-fuzz/corpus_pbrt build-fuzz/crashes
	@cp scenes/*.pbrt build-fuzz/corpus_pbrt/
	@cp scenes/*.json scenes/tests/*.json scenes/stress/*.json tests/fuzz/regressions/*.json build-fuzz/corpus_scene/
	@cp scenes/tests/*.ply tests/fuzz/regressions/*.ply build-fuzz/corpus_ply/
	@cp scenes/tests/*.obj tests/fuzz/regressions/*.obj build-fuzz/corpus_obj/
	@$(BUILD_DIR)/bin/make_vdb_seeds build-fuzz/corpus_vdb > /dev/null
	@cp scenes/cloud.vdb scenes/stress/grids/*.vdb build-fuzz/corpus_vdb/
	@cp scenes/sky_preetham.exr build-fuzz/corpus_exr/
	@$(BUILD_DIR)/bin/pivol render scenes/milk_sphere.json --width 8 --height 6 --samples 0:2 --aovs --no-png -q \
		-o build-fuzz/corpus_exr/feature_buffers_part.exr > /dev/null
	@$(BUILD_DIR)/bin/pivol render scenes/milk_sphere.json --width 8 --height 6 --spp 1 -q -o build-fuzz/corpus_exr/film.exr
	@$(BUILD_DIR)/bin/pivol render scenes/milk_sphere.json --width 8 --height 6 --samples 2:4 -q --no-png \
	  -o build-fuzz/corpus_exr/part.exr
	@build-fuzz/bin/fuzz_scene build-fuzz/corpus_scene $(FUZZ_FLAGS)
	@build-fuzz/bin/fuzz_ply build-fuzz/corpus_ply $(FUZZ_FLAGS)
	@build-fuzz/bin/fuzz_obj build-fuzz/corpus_obj $(FUZZ_FLAGS)
	@build-fuzz/bin/fuzz_exr build-fuzz/corpus_exr $(FUZZ_FLAGS)
	@build-fuzz/bin/fuzz_pbrt build-fuzz/corpus_pbrt $(FUZZ_FLAGS)
	@# OpenVDB aborts under ASan on sizes read from damaged data (each found file is kept and
	@# replayed by the release build, where it is a clean exit 2) and leaks the nodes it made when
	@# a damaged topology throws: fork mode goes on past such findings, leaks are not reported.
	@ASAN_OPTIONS=allocator_may_return_null=1:detect_leaks=0 build-fuzz/bin/fuzz_vdb build-fuzz/corpus_vdb \
	  $(FUZZ_FLAGS) -fork=1 -ignore_crashes=1 -ignore_ooms=1 -ignore_timeouts=1

# The C++ sources in .clang-format's style: `make format` rewrites them, `make check-format`
# (run by CI) fails on any file that differs.
FORMATTED = $(shell git ls-files '*.cpp' '*.h')
format: deps
	@clang-format -i $(FORMATTED)
check-format: deps
	@clang-format --dry-run -Werror $(FORMATTED) && echo "clang-format: $(words $(FORMATTED)) files clean"

# Micro-benchmarks and the whole-render benchmarks (each script replaces only its own marked block
# of BENCHMARKS.md, tools/benchmarks_md.py); minutes, not CI.
bench: build
	@$(BUILD_DIR)/bin/pivol_bench
	@tools/bench_render.py
	@tools/bench_volpath.py
	@tools/bench_pi_wkb.py
	@tools/pi_wkb_regimes.py
	@tools/bench_mpi.py

# Issue 11's translucent objects at 512x384 (tools/bench_time_to_rmse.py): mc-diffusion's time,
# error, blocks and speckle, and how long volpath needs to reach its RMSE, on skin_torus,
# milk_sphere and the milk lit from behind; about 45 minutes on 2 cores (the volpath references);
# writes the three tables, once all three are made, as the block `bench_translucent` of BENCHMARKS.md
# (tools/benchmarks_md.py: only that block changes).
TRANSLUCENT_ESTIMATORS = --estimator '`mc-diffusion` (depth 2)' "--integrator mc-diffusion" \
	--estimator 'depth 0' "--integrator mc-diffusion -D integrator/mc_depth=0"
bench-translucent: build
	@tools/bench_time_to_rmse.py scenes/skin_torus.json --pivol $(BUILD_DIR)/bin/pivol --reference-spp 512 \
		$(TRANSLUCENT_ESTIMATORS) > $(BUILD_DIR)/bench_translucent.md
	@echo >> $(BUILD_DIR)/bench_translucent.md
	@tools/bench_time_to_rmse.py scenes/milk_sphere.json --pivol $(BUILD_DIR)/bin/pivol --reference-spp 512 \
		$(TRANSLUCENT_ESTIMATORS) >> $(BUILD_DIR)/bench_translucent.md
	@echo >> $(BUILD_DIR)/bench_translucent.md
	@tools/bench_time_to_rmse.py scenes/milk_sphere.json --pivol $(BUILD_DIR)/bin/pivol --reference-spp 256 \
		-D "lights/0/to_light=[0.4,-0.4,-1]" $(TRANSLUCENT_ESTIMATORS) >> $(BUILD_DIR)/bench_translucent.md
	@tools/benchmarks_md.py bench_translucent BENCHMARKS.md < $(BUILD_DIR)/bench_translucent.md

# The sparse stress scene (scenes/large/sparse_cloud.json): writes its grid, 2,000^3 voxels of
# index space with 1.2 % active (a dense copy would take 32 GB; the file is 0.3 GB, so it is made
# here, into $(BUILD_DIR)/out/, never committed), then renders it under /usr/bin/time -v, which
# prints the peak memory (maximum resident set size) after pivol's build log and timings.
sparse-stress: build
	@cmake --build $(BUILD_DIR) -j $(JOBS) --target make_sparse_vdb
	@mkdir -p $(BUILD_DIR)/out
	@test -f $(BUILD_DIR)/out/sparse_cloud.vdb || $(BUILD_DIR)/bin/make_sparse_vdb $(BUILD_DIR)/out/sparse_cloud.vdb
	@/usr/bin/time -v $(BUILD_DIR)/bin/pivol render scenes/large/sparse_cloud.json

clean:
	rm -rf $(BUILD_DIR) out
