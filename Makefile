# passive_force_control: the two main commands are `make demo` and `make test`.
SHELL := /bin/bash
.SHELLFLAGS := -eo pipefail -c
export PATH := /usr/bin:/bin:/usr/sbin:/sbin:$(PATH)

BUILD_DIR ?= build
JOBS ?= 2
OUT_DIR ?= out
CTEST_ARGS ?=
CMAKE_ARGS ?=
# ccache, when installed, makes rebuilds in several checkouts (worktrees, CI caches) cheap.
CCACHE := $(shell command -v ccache 2>/dev/null)
ABS_BUILD := $(abspath $(BUILD_DIR))
DEPS_STAMP := $(ABS_BUILD)/.deps-ok

.PHONY: all deps build test bench demo lint format rviz screenshots clean help sweep faults soak sanitize tsan fuzz

all: build

help:
	@echo "make demo    install what is missing, build, run the main job (plots + metrics in out/)"
	@echo "make test    install, build, run every unit test and rostest through ctest"
	@echo "make deps    install the Debian packages (and extras) the package needs"
	@echo "make build   build into $(BUILD_DIR)/ (devel space: $(BUILD_DIR)/devel)"
	@echo "make bench   run the Google Benchmarks, JSON into $(OUT_DIR)/bench/"
	@echo "make rviz [SCENARIO=transport|leash|wall_collision|force_accuracy|landing|hover|transport_n]  watch it live in rviz"
	@echo "make screenshots  rviz under Xvfb: docs/img/rviz_{transport,wall_collision,leash}.png"
	@echo "make lint    catkin_lint and clang-format check"
	@echo "make sweep GRID=config/sweeps/smoke.yaml [SWEEP_ARGS=--resume]   parameter sweep into $(OUT_DIR)/sweep/<grid>"
	@echo "make soak [SOAK_SECONDS=3600] [SOAK_SCENARIO=leash|transport]  one long unpaced leash hover (admittance engaged) or repeated transports: RSS/fds per process, $(OUT_DIR)/soak_<scenario>/soak.json"
	@echo "make faults  the fault matrix (each fault on hover and transport): $(OUT_DIR)/sweep/faults/fault_matrix.md"
	@echo "make sanitize  ASan+UBSan build in build-sanitize/: every gtest and one scenario"
	@echo "make tsan    ThreadSanitizer build of the LCM link (bridge component) in build-tsan/"
	@echo "make fuzz    libFuzzer harnesses (clang-14) in build-fuzz/, FUZZ_SECONDS=60 each"
	@echo "source scripts/env.sh   a shell where roslaunch/rostest find the package"

deps:
	@bash scripts/install_deps.sh

$(ABS_BUILD)/CMakeCache.txt:
	@# catkin snapshots the devel environment at configure time and keeps only paths that
	@# exist then: create them first, or ctest's rostests lack the generated Python messages.
	@mkdir -p $(ABS_BUILD)/devel/lib/python3/dist-packages
	env -u ROS_PACKAGE_PATH -u CMAKE_PREFIX_PATH -u ROS_MASTER_URI \
	  $(if $(wildcard .deps/prefix),CMAKE_PREFIX_PATH=$(abspath .deps/prefix)) \
	  cmake -S . -B $(ABS_BUILD) -DCMAKE_BUILD_TYPE=Release -DCATKIN_ENABLE_TESTING=ON \
	  $(if $(CCACHE),-DCMAKE_CXX_COMPILER_LAUNCHER=$(CCACHE)) \
	  -DCATKIN_DEVEL_PREFIX=$(ABS_BUILD)/devel $(CMAKE_ARGS) >$(ABS_BUILD)/configure.log 2>&1 || \
	  { tail -40 $(ABS_BUILD)/configure.log; rm -f $(ABS_BUILD)/CMakeCache.txt; exit 1; }

build: deps $(ABS_BUILD)/CMakeCache.txt
	@env -u ROS_PACKAGE_PATH -u CMAKE_PREFIX_PATH cmake --build $(ABS_BUILD) -j$(JOBS) -- --no-print-directory 2>&1 | \
	  { grep -vE '^\[ *[0-9]+%\] (Built target|Generating)' || true; }
	@env -u ROS_PACKAGE_PATH -u CMAKE_PREFIX_PATH cmake --build $(ABS_BUILD) -j$(JOBS) --target tests -- --no-print-directory 2>&1 | \
	  { grep -vE '^\[ *[0-9]+%\] (Built target|Generating)|^(Scanning|Consolidate)' || true; }
	@echo "[build] done: $(ABS_BUILD)"

test: build
	@cd $(ABS_BUILD) && env -u ROS_PACKAGE_PATH -u CMAKE_PREFIX_PATH \
	  ctest --output-on-failure --timeout 900 -j$(JOBS) $(CTEST_ARGS)

bench: build
	@env -u ROS_PACKAGE_PATH -u CMAKE_PREFIX_PATH cmake --build $(ABS_BUILD) -j$(JOBS) --target benchmarks -- --no-print-directory 2>&1 | \
	  { grep -vE '^\[ *[0-9]+%\] (Built target|Generating)' || true; }
	@PFC_BUILD_DIR=$(ABS_BUILD) OUT_DIR=$(OUT_DIR)/bench bash scripts/run_benchmarks.sh

demo: build
	@PFC_BUILD_DIR=$(ABS_BUILD) OUT_DIR=$(OUT_DIR)/demo bash scripts/demo.sh

# A parameter sweep (docs/sweep.md): GRID=config/sweeps/NAME.yaml, output in $(OUT_DIR)/sweep/NAME.
GRID ?= config/sweeps/smoke.yaml
SWEEP_ARGS ?=
sweep: build
	@PFC_BUILD_DIR=$(ABS_BUILD) /usr/bin/python3 scripts/sweep run $(GRID) \
	  -o $(OUT_DIR)/sweep/$(basename $(notdir $(GRID))) $(SWEEP_ARGS)

# The fault matrix (docs/faults.md): every fault on the hover and the transport, one seed;
# the table is OUT_DIR/sweep/faults/fault_matrix.md.
soak: build
	@PFC_BUILD_DIR=$(ABS_BUILD) /usr/bin/python3 scripts/soak.py --sim-seconds $(or $(SOAK_SECONDS),3600) \
	  --scenario $(or $(SOAK_SCENARIO),leash) --out $(OUT_DIR)/soak_$(or $(SOAK_SCENARIO),leash)

faults: build
	@PFC_BUILD_DIR=$(ABS_BUILD) /usr/bin/python3 scripts/sweep run config/sweeps/faults.yaml \
	  -o $(OUT_DIR)/sweep/faults $(SWEEP_ARGS)
	@cat $(OUT_DIR)/sweep/faults/fault_matrix.md

rviz: build
	@PFC_BUILD_DIR=$(ABS_BUILD) bash scripts/rviz.sh

screenshots: build
	@PFC_BUILD_DIR=$(ABS_BUILD) bash scripts/rviz_screenshot.sh

lint:
	@# catkin_lint wants the directory named like the package; link it from outside the tree
	@# (a link inside the tree would make roslaunch see every file twice).
	@d=$$(mktemp -d) && ln -s $(CURDIR) $$d/passive_force_control && \
	  { catkin_lint --strict -W2 $$d/passive_force_control; rc=$$?; rm -rf $$d; exit $$rc; }
	clang-format --dry-run --Werror $$(git ls-files '*.cpp' '*.h')

format:
	clang-format -i $$(git ls-files '*.cpp' '*.h')

sanitize: deps
	@bash scripts/sanitize.sh

tsan: deps
	@SANITIZE=thread bash scripts/sanitize.sh

FUZZ_SECONDS ?= 60
fuzz: deps
	@FUZZ_SECONDS=$(FUZZ_SECONDS) bash scripts/fuzz.sh

clean:
	rm -rf $(ABS_BUILD) $(OUT_DIR)
