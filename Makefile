# Plain GNU make. Targets: all (build/render), render, test, bench, deps, clean.
# Options: OPENMP=0|1  SIMD=auto|scalar|sse4|avx2|avx512  DEBUG=1
#          SANITIZE=address,undefined  CXX=clang++
CXX ?= g++
OPENMP ?= 1
SIMD ?= auto
DEBUG ?= 0
SANITIZE ?=

BUILD := build
SCENE ?= cornell

# --- dependencies from the OS packages ---------------------------------------
DEP_PACKAGES := libglm-dev libtinyobjloader-dev libstb-dev doctest-dev
DEP_HEADERS := /usr/include/glm/glm.hpp /usr/include/tiny_obj_loader.h \
               /usr/include/stb/stb_image_write.h /usr/include/doctest/doctest.h
MISSING_HEADERS := $(strip $(foreach h,$(DEP_HEADERS),$(if $(wildcard $h),,$h)))

# --- flags -------------------------------------------------------------------
CXXFLAGS := -std=c++17 -Wall -Wextra -Wshadow -ffp-contract=off -Isrc -I. -MMD -MP
LDFLAGS :=
LDLIBS := -ltinyobjloader -lpthread

ifeq ($(DEBUG),1)
  CXXFLAGS += -O0 -g
else
  CXXFLAGS += -O2 -g0 -DNDEBUG
endif

ifneq ($(SANITIZE),)
  CXXFLAGS += -fsanitize=$(SANITIZE) -fno-omit-frame-pointer -fno-sanitize-recover=all
  LDFLAGS += -fsanitize=$(SANITIZE)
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

# OpenMP when asked for and the compiler supports it; otherwise std::thread.
ifeq ($(OPENMP),1)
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
LIB_SRC := $(filter-out src/app/main.cpp,$(wildcard src/*/*.cpp platform/*.cpp))
APP_SRC := src/app/main.cpp
TEST_SRC := $(wildcard tests/*.cpp)
BENCH_SRC := $(wildcard bench/*.cpp)

LIB_OBJ := $(LIB_SRC:%.cpp=$(BUILD)/obj/%.o)
APP_OBJ := $(APP_SRC:%.cpp=$(BUILD)/obj/%.o)
TEST_OBJ := $(TEST_SRC:%.cpp=$(BUILD)/obj/%.o)
BENCH_BIN := $(BENCH_SRC:bench/%.cpp=$(BUILD)/bench/%)

.PHONY: all render test unit-test cli-test bench deps clean

all: $(BUILD)/render

render: $(BUILD)/render
	@mkdir -p out
	$(BUILD)/render $(SCENE) -o out/$(SCENE).png

test: unit-test cli-test

unit-test: $(BUILD)/unit_tests
	$(BUILD)/unit_tests

cli-test: $(BUILD)/render
	bash tests/cli_test.sh $(BUILD)/render

bench: $(BENCH_BIN) $(BUILD)/render
	@for b in $(BENCH_BIN); do echo "== $$b"; $$b || exit 1; done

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
$(LIB_OBJ) $(APP_OBJ) $(TEST_OBJ) $(BENCH_BIN): | deps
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

$(BUILD)/unit_tests: $(TEST_OBJ) $(BUILD)/librender.a
	$(CXX) $(LDFLAGS) $^ $(LDLIBS) -o $@

$(BUILD)/bench/%: bench/%.cpp $(BUILD)/librender.a $(FLAGS_STAMP)
	@mkdir -p $(dir $@)
	$(CXX) $(CXXFLAGS) $< $(BUILD)/librender.a $(LDFLAGS) $(LDLIBS) -o $@

clean:
	rm -rf $(BUILD)

-include $(shell find $(BUILD)/obj -name '*.d' 2>/dev/null)
