# One-command set-up on Debian 12: `make run` and `make test` install what is missing,
# configure and build, then run the default scene or the whole test suite.
DEPS := cmake g++ make pkg-config libbullet-dev libtinyobjloader-dev libhwy-dev libgtest-dev libbenchmark-dev nlohmann-json3-dev libcli11-dev \
        libglm-dev python3 python3-vtk9 gnuplot-nox clang libclang-rt-14-dev libomp-14-dev \
        python3-dev pybind11-dev python3-numpy python3-pytest python3-matplotlib \
        libopenmpi-dev openmpi-bin libtrilinos-zoltan-dev \
        libepoxy-dev libegl-dev libegl-mesa0 libgl1 libglx-mesa0 libgl1-mesa-dri libglfw3-dev libimgui-dev libstb-dev ffmpeg xvfb xauth xdotool
JOBS ?= $(shell nproc)
BUILD ?= build
ASAN_BUILD ?= build-asan
CORE_BUILD ?= build-core
SCENE ?= scenes/ball_drop.json
OUT ?= out/$(basename $(notdir $(SCENE)))
FUZZ_SECONDS ?= 600
FUZZERS := scene world mesh

.PHONY: all deps build asan core run test test-fast fuzz format clean

all: build

deps:
	@scripts/install-deps.sh $(DEPS)

build: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release > /dev/null
	@cmake --build $(BUILD) -j $(JOBS)

# The sanitizer tree, which is also the fuzzers' (clang's libFuzzer): everything under
# AddressSanitizer and UBSan, built for what runs there: the unit and command tests and the
# three fuzzers.
asan: deps
	@grep -qs '^CMAKE_CXX_COMPILER:.*clang++' $(ASAN_BUILD)/CMakeCache.txt || rm -rf $(ASAN_BUILD)  # an older GCC tree
	@cmake -S . -B $(ASAN_BUILD) -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=Debug -DBUOY_FUZZ=ON \
		-DBUOY_BUILD_PYTHON=OFF -DBUOY_BUILD_BENCH=OFF > /dev/null
	@cmake --build $(ASAN_BUILD) -j $(JOBS) --target buoy_unit_tests buoy_cli \
		$(foreach f,$(FUZZERS),buoy_$(f)_fuzzer)

# The core, io and parallel alone (no render layer, viewer, app, Python module or bench), as a library user builds them:
# their unit tests, the layer checks and the check that nothing of GL or windows is linked.
core: deps
	@cmake -S . -B $(CORE_BUILD) -DCMAKE_BUILD_TYPE=Release -DBUOY_BUILD_RENDER=OFF \
		-DBUOY_BUILD_VIEWER=OFF -DBUOY_BUILD_APP=OFF -DBUOY_BUILD_PYTHON=OFF -DBUOY_BUILD_BENCH=OFF \
		> /dev/null
	@cmake --build $(CORE_BUILD) -j $(JOBS) --target buoy_unit_tests buoy_parallel

# With a display: the real-time viewer. Without one: the headless run, with a video of it.
run: build
	@if [ -n "$${DISPLAY:-}$${WAYLAND_DISPLAY:-}" ]; then \
		echo "./$(BUILD)/buoy view $(SCENE)   (H in the window lists the keys)"; \
		./$(BUILD)/buoy view $(SCENE); \
	else \
		echo "buoy: no display, so no viewer window: running headless and rendering a video"; \
		./$(BUILD)/buoy run $(SCENE) --out $(OUT) --render $(OUT)/video.mp4 && \
		echo "buoy: video in $(OUT)/video.mp4; output in $(OUT)/ (open $(OUT)/particles.pvd in ParaView, with container.vtu for the tank and bodies.pvd when the scene has bodies)"; \
	fi

# The whole suite: Release (everything, validation included); then the unit and command tests
# again under AddressSanitizer + UBSan so memory errors fail CI, with the short fuzz runs in
# the same tree; then the core and io built without the render layer, the viewer and the app,
# and their tests. Each tree's build and test time is printed.
test: deps
	@scripts/timed.sh "Release tree: build" $(MAKE) --no-print-directory build
	@scripts/timed.sh "sanitizer and fuzz tree: build" $(MAKE) --no-print-directory asan
	@scripts/timed.sh "core tree: build" $(MAKE) --no-print-directory core
	@test "$$(ctest --test-dir $(ASAN_BUILD) -N -L fuzz | grep -c 'Test *#')" -eq 3 || \
		{ echo "make test: the sanitizer tree has not the three fuzz tests"; exit 1; }
	@scripts/timed.sh "Release tree: tests" ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)
	@scripts/timed.sh "sanitizer and fuzz tree: tests" ctest --test-dir $(ASAN_BUILD) \
		--output-on-failure -j $(JOBS) -L "unit|cli|layers|fuzz"
	@scripts/timed.sh "core tree: tests" ctest --test-dir $(CORE_BUILD) --output-on-failure \
		-j $(JOBS) -L "unit|layers|install"

# The quick tier, from a built Release tree: the unit, command, layer, docs and Python tests;
# no validation, no sanitizer tree.
test-fast: build
	@scripts/timed.sh "test-fast" ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS) \
		-L "unit|cli|layers|docs|python"

# The fuzzers for FUZZ_SECONDS each (one after another, over the committed corpus), keeping
# what they find new in $(ASAN_BUILD)/fuzz-corpus/ for the next run.
fuzz: asan
	@for f in $(FUZZERS); do \
		BUOY_FUZZ_NEW=$(CURDIR)/$(ASAN_BUILD)/fuzz-corpus/$$f OMP_NUM_THREADS=1 OMP_WAIT_POLICY=passive \
			tests/fuzz/run_fuzzer.sh $(ASAN_BUILD)/tests/fuzz/buoy_$${f}_fuzzer -runs=-1 \
			-max_total_time=$(FUZZ_SECONDS) || exit 1; \
	done

format:
	clang-format -i $$(git ls-files '*.cpp' '*.hpp')

clean:
	rm -rf $(BUILD) $(ASAN_BUILD) $(CORE_BUILD)
