# Plain GNU make. Targets: all (build/render), render, test, bench, bench-tools, bench-scaling, bench-embree, bench-smallvcm,
# bench-cycles, bench-cycles-agree, bench-goal, report, stability, fuzz, footprint, test-cross, deps, deps-cross, clean.
# Options: OPENMP=0|1  SERIAL=1  SIMD=auto|scalar|sse4|avx2|avx512|neon  DEBUG=1
#          SANITIZE=address,undefined  CXX=clang++  MPI=1 (also build/render-mpi)  FUZZ_SECONDS=60
#          KERNEL_FEATURES=MASK (path-tracing kernels with only these features, src/integrator/kernel.h)
#          CYCLES_SPP, CYCLES_THREADS, CYCLES_SIZE, CYCLES_SAMPLERS, CYCLES_REFERENCE_SPP,
#          CYCLES_SAMPLE_OFFSET (make bench-cycles); CYCLES_AGREE_SCENES, CYCLES_AGREE_SPP,
#          CYCLES_AGREE_THREADS (make bench-cycles-agree)
CXX ?= g++
OPENMP ?= 1
SERIAL ?= 0
SIMD ?= auto
DEBUG ?= 0
SANITIZE ?=
MPI ?= 0
KERNEL_FEATURES ?=

BUILD := build
SCENE ?= cornell
SPP ?= 256

# --- dependencies from the OS packages ---------------------------------------
DEP_PACKAGES := libglm-dev libtinyobjloader-dev libtinygltf-dev nlohmann-json3-dev libstb-dev libpng-dev doctest-dev
DEP_HEADERS := /usr/include/glm/glm.hpp /usr/include/tiny_obj_loader.h /usr/include/tiny_gltf.h \
               /usr/include/nlohmann/json.hpp \
               /usr/include/stb/stb_image.h /usr/include/png.h /usr/include/doctest/doctest.h
MISSING_HEADERS := $(strip $(foreach h,$(DEP_HEADERS),$(if $(wildcard $h),,$h)))
# MPI: Debian's OpenMPI, used through its compiler wrapper's flags. make test tests
# render-mpi wherever mpicxx and mpirun are installed (.ci/run installs them).
HAVE_MPI := $(and $(shell command -v mpicxx 2>/dev/null),$(shell command -v mpirun 2>/dev/null))
ifeq ($(MPI),1)
  DEP_PACKAGES += libopenmpi-dev openmpi-bin
  MISSING_HEADERS += $(if $(HAVE_MPI),,mpicxx)
endif
MPI_BIN := $(if $(filter 1,$(MPI))$(HAVE_MPI),$(BUILD)/render-mpi)
# Recursive: read when used, after make deps may have installed mpicxx.
MPI_CXXFLAGS = $(shell mpicxx --showme:compile) -DOMPI_SKIP_MPICXX
MPI_LDLIBS = $(shell mpicxx --showme:link)

# --- flags -------------------------------------------------------------------
# -fno-math-errno: sqrt is the instruction alone, without a call into libm that only sets
# errno for a negative argument (nothing here reads it; make math-check).
CXXFLAGS := -std=c++17 -Wall -Wextra -Wshadow -ffp-contract=off -fno-math-errno -Isrc -I. -MMD -MP
LDFLAGS :=
LDLIBS := -ltinyobjloader -lpng -lpthread

ifeq ($(DEBUG),1)
  CXXFLAGS += -O0 -g
else
  CXXFLAGS += -O2 -g0 -DNDEBUG
endif

ifneq ($(SANITIZE),)
  CXXFLAGS += -fsanitize=$(SANITIZE) -fno-omit-frame-pointer -fno-sanitize-recover=all
  LDFLAGS += -fsanitize=$(SANITIZE)
endif
# UBSan findings in stb's code, harmless and stb's to fix, each check off for that object
# only: stb_image hands memcpy a null buffer of length 0 (a PNG whose IDAT chunk is empty;
# found by make fuzz), and stb_image_write's JPEG encoder, which only the tests use, shifts
# negative values left.
ifneq ($(findstring undefined,$(SANITIZE)),)
$(BUILD)/obj/src/scene/stb_image.o: CXXFLAGS += -fno-sanitize=nonnull-attribute
$(BUILD)/obj/tests/image_encode.o: CXXFLAGS += -fno-sanitize=shift
endif

SIMD_FLAGS_auto := -march=native
SIMD_FLAGS_scalar := -DRT_SIMD_SCALAR
SIMD_FLAGS_sse4 := -msse4.2
SIMD_FLAGS_avx2 := -mavx2 -mfma
SIMD_FLAGS_avx512 := -mavx512f -mavx512vl -mavx512bw -mavx512dq -mfma
SIMD_FLAGS_neon :=
ifeq ($(origin SIMD_FLAGS_$(SIMD)),undefined)
  $(error SIMD=$(SIMD) is not one of auto, scalar, sse4, avx2, avx512, neon)
endif
CXXFLAGS += $(SIMD_FLAGS_$(SIMD))
# ARM g++ notes where GCC 7.1 (32-bit) and 10.1 (64-bit) changed how some arguments are
# passed: noise, as everything here is built by the same compiler.
ifneq ($(filter arm-% aarch64-%,$(shell $(CXX) -dumpmachine 2>/dev/null)),)
  CXXFLAGS += -Wno-psabi
endif
ifneq ($(KERNEL_FEATURES),)
  CXXFLAGS += -DRT_KERNEL_FEATURES=$(KERNEL_FEATURES)
endif

# OpenMP when asked for and the compiler supports it; otherwise std::thread. SERIAL=1: no
# worker threads at all, for single-core boards and qemu-user (make test-cross).
ifeq ($(SERIAL),1)
  CXXFLAGS += -DRT_THREADS_SERIAL
else ifeq ($(OPENMP),1)
  HAVE_OPENMP := $(shell printf 'int main(){}' | $(CXX) -fopenmp -x c++ - -o /dev/null 2>/dev/null && echo 1)
  ifeq ($(HAVE_OPENMP),1)
    CXXFLAGS += -fopenmp -DRT_THREADS_OPENMP
    LDFLAGS += -fopenmp
  else
    $(warning $(CXX) has no OpenMP here: building the std::thread backend)
    CXXFLAGS += -DRT_THREADS_STD
  endif
else
  CXXFLAGS += -DRT_THREADS_STD
endif

# Rebuild everything when the flags change.
FLAGS_STAMP := $(BUILD)/flags.$(shell printf '%s' '$(CXX) $(CXXFLAGS) $(LDFLAGS)' | md5sum | cut -c1-12)

# --- sources -----------------------------------------------------------------
LIB_SRC := $(filter-out src/app/main.cpp src/app/mpi_main.cpp,$(wildcard src/*/*.cpp platform/*.cpp))
APP_SRC := src/app/main.cpp
TEST_SRC := $(wildcard tests/*.cpp)
BENCH_SRC := $(wildcard bench/*.cpp)

LIB_OBJ := $(LIB_SRC:%.cpp=$(BUILD)/obj/%.o)
APP_OBJ := $(APP_SRC:%.cpp=$(BUILD)/obj/%.o)
TEST_OBJ := $(TEST_SRC:%.cpp=$(BUILD)/obj/%.o)
BENCH_BIN := $(BENCH_SRC:bench/%.cpp=$(BUILD)/bench/%)
FUZZ_SRC := $(wildcard tests/fuzz/fuzz_*.cpp)
FUZZ_OBJ := $(FUZZ_SRC:%.cpp=$(BUILD)/obj/%.o)
FUZZ_BIN := $(FUZZ_SRC:tests/fuzz/%.cpp=$(BUILD)/%)

.PHONY: all render test unit-test cli-test fuzz fuzz-targets fuzz-smoke bench bench-tools deps clean

all: $(BUILD)/render $(if $(filter 1,$(MPI)),$(BUILD)/render-mpi)

render: $(BUILD)/render
	@mkdir -p out
	$(BUILD)/render $(SCENE) --spp $(SPP) -o out/$(SCENE).png

test: unit-test cli-test math-check fuzz-smoke

unit-test: $(BUILD)/unit_tests
	$(BUILD)/unit_tests

cli-test: $(BUILD)/render $(MPI_BIN)
	bash tests/cli_test.sh $(BUILD)/render $(MPI_BIN)
	bash tests/cli_corpus_test.sh $(BUILD)/render

# Own math in the render loop (issue 15): the objects of what runs for every sample (camera
# rays, tiles, film, warps and distributions, BSDFs, lights and the environment map's
# look-ups, traversal, the per-pixel integrators)
# may call no libm function whose bits could differ between C libraries: no float one at
# all (core/trig.h, core/exp_log.h and maxOf/minOf have their own) and no rounding double
# one. Scene loading and set-up, BVH and light-tree builds outside these objects, the
# radiosity solve, reports and the app keep libm. NM: the target's nm (make test-cross).
NM ?= nm
LOOP_OBJ := $(addprefix $(BUILD)/obj/src/,render/renderer.o render/tile_render.o render/edge_samples.o render/streamed_render.o \
    render/camera.o render/film.o core/warp.o core/distribution.o material/bsdf.o material/microfacet_bsdf.o light/light_set.o \
    light/light_tree.o light/environment_light.o scene/environment.o scene/texture.o scene/texture_shading.o \
    accel/accel.o accel/bvh.o accel/instance_accel.o \
    accel/wide_bvh.o $(patsubst %,integrator/%.o,kernel path pt_uniform direct_light whitted local \
    distributed radiosity))
LIBM_ROUNDING := a?(sin|cos|tan)h?|atan2|sincos|exp2?|expm1|log(2|10|1p)?|pow|sqrt|cbrt|hypot|erfc?|[lt]gamma
LIBM_FLOAT := ($(LIBM_ROUNDING)|fmod|remainder|f(max|min|dim)|floor|ceil|trunc|l?l?round|l?l?rint|nearbyint|ldexp|frexp|modf|nextafter|copysign|fabs)f
.PHONY: math-check
math-check: $(LOOP_OBJ)
	@found=$$(for o in $^; do $(NM) -u $$o | awk -v o=$$o '$$NF ~ /^($(LIBM_FLOAT)|$(LIBM_ROUNDING))$$/ {print o ": " $$NF}'; done); \
	if [ -n "$$found" ]; then echo "math-check: the render loop calls libm:"; echo "$$found"; exit 1; fi
	@echo "math-check: no libm function in the $(words $^) objects of the render loop"

# Benchmark mode (render --bench; bench/README.md): a fixed workload of about 25 s on 2 idle
# cores, a table on stdout and JSON in bench/results/. BENCH_SCALE scales its work (and
# with it the checksums). bench-tools builds the separate benches of bench/
# (rays: the BVH layouts side by side); make report and make stability run their own.
BENCH_SCALE ?= 1
bench: $(BUILD)/render
	$(BUILD)/render --bench --bench-scale $(BENCH_SCALE)

bench-tools: $(BENCH_BIN)

# Cost against scene size (bench/scaling.cpp; bench/README.md "Cost against size"): build,
# bytes, rays/s and first pixel of one procedural surface from 10^3 to SCALING_MAX triangles.
SCALING_MAX ?= 10000000
.PHONY: bench-scaling
bench-scaling: $(BUILD)/bench/scaling
	$(BUILD)/bench/scaling $(SCALING_MAX)

# The footprint table of README.md (bench/footprint.sh): binary sizes of the full build and
# of the smallest one (KERNEL_FEATURES=0, built in $(BUILD)-kernel0), peak memory of the
# Cornell box at 512x512, film bytes a pixel, scene bytes a triangle of FOOTPRINT_MESH.
FOOTPRINT_MESH ?= ../shared/meshes/bunny.obj
.PHONY: footprint
footprint: $(BUILD)/render
	@$(MAKE) --no-print-directory BUILD=$(BUILD)-kernel0 KERNEL_FEATURES=0 $(BUILD)-kernel0/render >/dev/null
	@CXX="$(CXX)" bash bench/footprint.sh $(BUILD)/render $(BUILD)-kernel0/render $(FOOTPRINT_MESH)

# Embree comparison (bench/README.md, "Ray kernels"): installs Debian's libembree-dev
# where it is missing (as root), then builds bench/rays with Embree 3 beside our
# layouts as $(BUILD)/bench/rays-embree. Never a dependency of the renderer.
.PHONY: bench-embree
bench-embree: $(BUILD)/librender.a
	@if [ ! -f /usr/include/embree3/rtcore.h ]; then \
	  if [ "$$(id -u)" = 0 ]; then \
	    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq libembree-dev; \
	  else echo "bench-embree: run: sudo apt-get install -y libembree-dev"; exit 1; fi; \
	fi
	@mkdir -p $(BUILD)/bench
	$(CXX) $(CXXFLAGS) -DRT_WITH_EMBREE bench/rays.cpp $(BUILD)/librender.a $(LDFLAGS) $(LDLIBS) -lembree3 \
	    -o $(BUILD)/bench/rays-embree
	@echo "bench-embree: built $(BUILD)/bench/rays-embree; run it from the repository root: $(BUILD)/bench/rays-embree [SIZE [SCENE]]"

# Blender Cycles side by side (bench/README.md, "Cycles side by side"): Debian's Blender
# (installed where missing, as root) renders CYCLES_SCENE with Cycles on the CPU at spp 1,
# 2, 4, ..., CYCLES_SPP on each of CYCLES_THREADS, then bench/converge renders ours on the
# same thread counts and compares both with one cached reference of ours (out/cycles/report).
# make report adds the same comparison (out/report/cycles) once out/cycles/cycles.csv exists.
# Never a dependency of the renderer or of make test.
CYCLES_SCENE ?= scenes/cornell-box.scene
CYCLES_SIZE ?= 512
CYCLES_SPP ?= 64
CYCLES_THREADS ?= 1,2
CYCLES_SAMPLERS ?= independent,sobol
CYCLES_REFERENCE_SPP ?= 1024
CYCLES_SAMPLE_OFFSET ?= 0
CYCLES_OUT ?= out/cycles
CYCLES_CONVERGE = $(BUILD)/bench/converge --scenes $(CYCLES_SCENE) --size $(CYCLES_SIZE) --methods pt-mis \
    --samplers $(CYCLES_SAMPLERS) --spp $(CYCLES_SPP) --threads $(CYCLES_THREADS) \
    --reference-spp $(CYCLES_REFERENCE_SPP) --peer $(CYCLES_OUT)/cycles.csv
.PHONY: bench-cycles
bench-cycles: $(BUILD)/bench/converge
	@if ! command -v blender > /dev/null 2>&1; then \
	  if [ "$$(id -u)" = 0 ]; then \
	    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq blender; \
	  else echo "bench-cycles: run: sudo apt-get install -y blender"; exit 1; fi; \
	fi
	bash bench/cycles/run.sh $(CYCLES_SCENE) $(CYCLES_SIZE) $(CYCLES_SPP) $(CYCLES_THREADS) $(CYCLES_OUT) $(CYCLES_SAMPLE_OFFSET)
	$(CYCLES_CONVERGE) --out $(CYCLES_OUT)/report

# Cycles agreement on textures, normal maps, alpha masks, glTF rough metals and an HDR
# environment (bench/README.md, "Cycles side by side: textures and environment"): each of
# CYCLES_AGREE_SCENES rendered twice by Cycles (with Blender's glTF importer, which needs
# numpy) and twice by ours at CYCLES_AGREE_SPP, then image means and 16x16 blocks compared
# with the noise of both (out/cycles-agree/NAME/agree.txt). Never a dependency of make test.
CYCLES_AGREE_SCENES ?= scenes/cycles-textured.scene scenes/cycles-metal.scene
CYCLES_AGREE_SPP ?= 256
CYCLES_AGREE_THREADS ?= 2
.PHONY: bench-cycles-agree
bench-cycles-agree: $(BUILD)/render $(BUILD)/bench/smallvcm_compare
	@if ! command -v blender > /dev/null 2>&1 || ! [ -d /usr/lib/python3/dist-packages/numpy ]; then \
	  if [ "$$(id -u)" = 0 ]; then \
	    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq blender python3-numpy; \
	  else echo "bench-cycles-agree: run: sudo apt-get install -y blender python3-numpy"; exit 1; fi; \
	fi
	for scene in $(CYCLES_AGREE_SCENES); do \
	  RENDER=$(BUILD)/render COMPARE=$(BUILD)/bench/smallvcm_compare \
	    bash bench/cycles/agree.sh $$scene $(CYCLES_AGREE_SPP) $(CYCLES_AGREE_THREADS) out/cycles-agree || exit 1; \
	done

# SmallVCM side by side (bench/README.md): its path tracer against ours on its Cornell
# scenes, Mpaths/s and time to equal error. SmallVCM is not part of this repository: pass
# its binary, SMALLVCM=/path/to/smallvcm. Never a dependency of the renderer or of make test.
.PHONY: bench-smallvcm
bench-smallvcm: $(BUILD)/render $(BUILD)/bench/smallvcm_compare
	@if [ -z "$(SMALLVCM)" ]; then \
	  echo "bench-smallvcm: set SMALLVCM=/path/to/smallvcm (bench/README.md, \"SmallVCM side by side\")"; exit 2; fi
	SMALLVCM="$(SMALLVCM)" RENDER=$(BUILD)/render COMPARE=$(BUILD)/bench/smallvcm_compare bash bench/smallvcm.sh

# Every figure of the convergence goal in one command (bench/README.md, "The goal against
# Cycles and SmallVCM"): make bench-cycles on the Cornell box, then make bench-smallvcm
# (SMALLVCM=/path/to/smallvcm) on SmallVCM's scenes, one after the other.
.PHONY: bench-goal
bench-goal:
	$(MAKE) bench-cycles
	$(MAKE) bench-smallvcm

# Convergence report (bench/converge): error against time of every method (the path
# tracers with both samplers) on cornell and a glossy scene, into out/report/
# (references cached in .cache/references/). make test runs it end to end on a tiny
# budget: the whole default workload on the exact furnace, then a cached reference.
# The plots need gnuplot: installed here when missing (as root), else the report has none.
.PHONY: report report-test report-deps
report: $(BUILD)/bench/converge | report-deps
	$(BUILD)/bench/converge --out out/report
	@if [ -f $(CYCLES_OUT)/cycles.csv ]; then echo "$(CYCLES_CONVERGE) --out out/report/cycles"; \
	  $(CYCLES_CONVERGE) --out out/report/cycles; fi

report-deps:
	@if ! command -v gnuplot > /dev/null 2>&1; then \
	  if [ "$$(id -u)" = 0 ]; then \
	    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq gnuplot-nox; \
	  else echo "report: no gnuplot, so no plots (sudo apt-get install -y gnuplot-nox)"; fi; \
	fi

test: report-test
report-test: $(BUILD)/bench/converge
	$(BUILD)/bench/converge --scenes furnace --size 16 --budget 0.1 --out $(BUILD)/report-test/all > /dev/null
	@test $$(grep -c '^furnace,radiosity-stochastic,independent,' $(BUILD)/report-test/all/convergence.csv) -ge 5
	@grep -q '^| pt-uniform | sobol |' $(BUILD)/report-test/all/convergence.md
	@grep -q '^- whitted independent: relMSE' $(BUILD)/report-test/all/convergence.md
	$(BUILD)/bench/converge --scenes cornell --methods pt-mis,pt-bsdf --size 16 --budget 0.1 --reference-spp 32 \
	    --out $(BUILD)/report-test/cornell --cache $(BUILD)/report-test/references > /dev/null
	@test $$(grep -c '^cornell,pt-bsdf,sobol,' $(BUILD)/report-test/cornell/convergence.csv) -ge 5
	@grep -q '^| pt-mis | independent |' $(BUILD)/report-test/cornell/convergence.md
	@echo "report-test: passed"

# Numerical stability table (bench/stability, issue 6): stiff and extreme cases against
# analytic answers, references in double and exact twins; a few minutes. Exit 1 if any
# case is outside its tolerance. The cheap versions run in make test (stability_test.cpp).
.PHONY: stability
stability: $(BUILD)/bench/stability
	$(BUILD)/bench/stability

# Cross targets (README, "Raspberry Pi class boards"): aarch64 with NEON lanes and 32-bit armhf
# with scalar ones, each cross-built by Debian's g++ into build-<arch> with the serial backend
# (qemu-user hangs on a second thread here), then math-check with the target's nm, and the
# unit tests and the benchmark's checksums under qemu-user, which must equal this machine's
# build's (tests/cross_test.sh). deps-cross installs what it needs (as root).
# Each target: arch:triple:SIMD:qemu:Debian arch.
CROSS_TARGETS := aarch64:aarch64-linux-gnu:neon:qemu-aarch64:arm64 armhf:arm-linux-gnueabihf:scalar:qemu-arm:armhf
cross_field = $(foreach t,$(CROSS_TARGETS),$(word $1,$(subst :, ,$t)))
CROSS_LIBS := libtinyobjloader-dev libtinygltf-dev libpng-dev
CROSS_PACKAGES := qemu-user $(addprefix g++-,$(call cross_field,2)) \
    $(foreach a,$(call cross_field,5),$(addsuffix :$a,$(CROSS_LIBS)))
CROSS_CHECKS := $(addprefix cross-,$(call cross_field,1))
.PHONY: test-cross deps-cross $(CROSS_CHECKS)
test-cross: $(CROSS_CHECKS)
$(CROSS_CHECKS): cross-%: $(BUILD)/render | deps-cross
	@set -e; set -- $(subst :, ,$(filter $*:%,$(CROSS_TARGETS))); \
	$(MAKE) --no-print-directory BUILD=build-$$1 CXX=$$2-g++ NM=$$2-nm SIMD=$$3 SERIAL=1 \
	    build-$$1/render build-$$1/unit_tests math-check; \
	bash tests/cross_test.sh $(BUILD)/render build-$$1 $$4 -L /usr/$$2

deps-cross:
	@if [ "$$(dpkg-query -W -f='$${Status}\n' $(CROSS_PACKAGES) 2>/dev/null | grep -c 'ok installed')" = $(words $(CROSS_PACKAGES)) ]; then \
	  echo "deps-cross: all present"; \
	elif [ "$$(id -u)" = 0 ]; then \
	  for a in $(call cross_field,5); do dpkg --add-architecture $$a; done; \
	  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $(CROSS_PACKAGES); \
	else \
	  echo "deps-cross: as root: dpkg --add-architecture for $(call cross_field,5), then apt-get update;" \
	       "apt-get install -y $(CROSS_PACKAGES)"; exit 1; \
	fi

deps:
ifeq ($(MISSING_HEADERS),)
	@echo "deps: all present ($(DEP_PACKAGES))"
else
	@if [ "$$(id -u)" = 0 ]; then \
	  echo "deps: installing $(DEP_PACKAGES)"; \
	  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $(DEP_PACKAGES); \
	else \
	  echo "deps: missing $(MISSING_HEADERS)"; \
	  echo "deps: run: sudo apt-get install -y $(DEP_PACKAGES)"; exit 1; \
	fi
endif

# Headers missing: install them before anything compiles.
ifneq ($(MISSING_HEADERS),)
$(LIB_OBJ) $(APP_OBJ) $(TEST_OBJ) $(BENCH_BIN) $(FUZZ_OBJ) $(BUILD)/obj/src/app/mpi_main.o: | deps
endif

$(FLAGS_STAMP):
	@mkdir -p $(BUILD)
	@rm -f $(BUILD)/flags.*
	@touch $@

$(BUILD)/obj/%.o: %.cpp $(FLAGS_STAMP)
	@mkdir -p $(dir $@)
	$(CXX) $(CXXFLAGS) -c $< -o $@

$(BUILD)/librender.a: $(LIB_OBJ)
	@rm -f $@
	ar rcs $@ $^

$(BUILD)/render: $(APP_OBJ) $(BUILD)/librender.a
	$(CXX) $(LDFLAGS) $^ $(LDLIBS) -o $@

$(BUILD)/obj/src/app/mpi_main.o: src/app/mpi_main.cpp $(FLAGS_STAMP)
	@mkdir -p $(dir $@)
	$(CXX) $(CXXFLAGS) $(MPI_CXXFLAGS) -c $< -o $@

$(BUILD)/render-mpi: $(BUILD)/obj/src/app/mpi_main.o $(BUILD)/librender.a
	$(CXX) $(LDFLAGS) $^ $(LDLIBS) $(MPI_LDLIBS) -o $@

$(BUILD)/unit_tests: $(TEST_OBJ) $(BUILD)/librender.a
	$(CXX) $(LDFLAGS) $^ $(LDLIBS) -o $@

$(BUILD)/bench/%: bench/%.cpp $(BUILD)/librender.a $(FLAGS_STAMP)
	@mkdir -p $(dir $@)
	$(CXX) $(CXXFLAGS) $< $(BUILD)/librender.a $(LDFLAGS) $(LDLIBS) -o $@

# --- fuzzing: libFuzzer targets of the loaders (tests/fuzz/), built by clang with ASan
# and UBSan in a build of their own, then run FUZZ_SECONDS each; make test runs them
# briefly (FUZZ_SMOKE_RUNS inputs each, reproducibly) where clang has libFuzzer.
FUZZ_CXX ?= clang++
FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 60
# make test's smoke run: this many inputs a target, from the seeds, with a fixed random seed.
FUZZ_SMOKE_RUNS ?= 5000
FUZZ_PROBE = printf 'extern "C" int LLVMFuzzerTestOneInput(const char*, unsigned long) { return 0; }' | \
             $(FUZZ_CXX) -fsanitize=fuzzer -x c++ - -o /dev/null 2>/dev/null

fuzz:
	$(MAKE) --no-print-directory CXX=$(FUZZ_CXX) OPENMP=0 SANITIZE=fuzzer-no-link,address,undefined \
	    BUILD=$(FUZZ_BUILD) fuzz-targets
	bash tests/fuzz/run.sh $(FUZZ_BUILD) $(FUZZ_SECONDS) $(FUZZ_RUNS)

fuzz-targets: $(FUZZ_BIN)

$(FUZZ_BIN): $(BUILD)/fuzz_%: $(BUILD)/obj/tests/fuzz/fuzz_%.o $(BUILD)/librender.a
	$(CXX) $(LDFLAGS) -fsanitize=fuzzer $^ $(LDLIBS) -o $@

# After deps, in this make: the sub-make reads MISSING_HEADERS when it starts, and would
# run apt-get a second time, beside this one, while deps is still installing.
fuzz fuzz-smoke: | deps

fuzz-smoke:
	@if $(FUZZ_PROBE); then $(MAKE) --no-print-directory fuzz FUZZ_SECONDS=60 FUZZ_RUNS=$(FUZZ_SMOKE_RUNS); \
	else echo "fuzz-smoke: skipped: no $(FUZZ_CXX) with libFuzzer (apt-get install clang libclang-rt-dev)"; fi

clean:
	rm -rf $(BUILD) $(FUZZ_BUILD) $(addprefix build-,$(call cross_field,1))

-include $(shell find $(BUILD)/obj $(BUILD)/bench -name '*.d' 2>/dev/null)
