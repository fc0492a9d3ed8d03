# Build, test and run the wheelchair stack. The first two targets a new user needs:
# `make demo` and `make test` (both install what they need first).
SHELL := /bin/bash
# Debian's python3 has catkin_pkg and the ROS python packages; a pyenv one may not.
export PATH := /usr/bin:/bin:$(PATH)
export PYTHONNOUSERSITE := 1

BUILD := $(CURDIR)/build
JOBS ?= 2
SETUP_STAMP := $(BUILD)/.setup-done
DEVEL := source $(BUILD)/devel/setup.bash
VENV := $(BUILD)/venv
EVO_VERSION := 1.38.1

# The one list of system packages (Debian bookworm).
APT_PACKAGES := \
  build-essential cmake pkg-config git \
  catkin python3-catkin-pkg python3-empy python3-rospkg python3-nose python3-pytest \
  python3-yaml python3-numpy python3-matplotlib python3-venv \
  ros-base-dev libroscpp-dev rosbash python3-rospy python3-roslaunch python3-rostest python3-rosunit \
  python3-rosbag python3-rosmsg python3-rosgraph python3-tf2-ros tf2-tools \
  python3-sensor-msgs python3-nav-msgs python3-geometry-msgs python3-rosgraph-msgs \
  libnodelet-dev libnodeletlib-dev libnodeletlib-tools pluginlib-dev \
  libtf2-ros-dev libtf2-dev libtf2-geometry-msgs-dev librostest-dev \
  librosbag-dev librosbag-storage-dev \
  libsensor-msgs-dev libnav-msgs-dev libgeometry-msgs-dev libstd-msgs-dev libstd-srvs-dev python3-std-srvs python3-std-msgs \
  libros-rosgraph-msgs-dev libvisualization-msgs-dev libactionlib-dev \
  libactionlib-msgs-dev libmove-base-msgs-dev libmap-msgs-dev \
  liburdfdom-dev liburdfdom-headers-dev liburdfdom-tools libeigen3-dev libyaml-cpp-dev \
  libgtest-dev googletest libsqlite3-dev sqlite3 zlib1g-dev libpng-dev \
  libceres-dev liboctomap-dev octomap-tools libompl-dev libmrpt-dev liblcm-dev liblcm-bin libglib2.0-dev \
  python3-can python3-serial python3-pil rviz libgl1-mesa-dri xvfb xterm clang-14 libfuzzer-14-dev libclang-rt-14-dev

.PHONY: all setup build test demo bench fuzz clean

all: build

# Installs every system dependency; idempotent (apt-get only runs for missing packages).
# Then evo (PyPI), for the metrics cross-check, into a virtualenv of its own: $(VENV).
setup:
	@missing=""; \
	for p in $(APT_PACKAGES); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "ok installed" || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  echo "make setup: installing$$missing"; \
	  SUDO=$$([ "$$(id -u)" = 0 ] || echo sudo); \
	  $$SUDO apt-get update && \
	  DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y --no-install-recommends $$missing; \
	else echo "make setup: all system packages present"; fi
	@[ -e $(VENV)/.evo-$(EVO_VERSION) ] || { echo "make setup: installing evo==$(EVO_VERSION) into $(VENV)"; \
	  [ -x $(VENV)/bin/python ] || /usr/bin/python3 -m venv $(VENV); \
	  $(VENV)/bin/pip install --quiet --disable-pip-version-check evo==$(EVO_VERSION) && \
	  touch $(VENV)/.evo-$(EVO_VERSION); }

build:
	@mkdir -p $(BUILD)
	cd $(BUILD) && cmake $(CURDIR) -DCMAKE_BUILD_TYPE=Release \
	  -DPYTHON_EXECUTABLE=/usr/bin/python3 -DCATKIN_DEVEL_PREFIX=$(BUILD)/devel \
	  -DCATKIN_ENABLE_TESTING=ON > $(BUILD)/cmake.log || { cat $(BUILD)/cmake.log; exit 1; }
	$(MAKE) -C $(BUILD) -j$(JOBS) --no-print-directory

# setup + build + every gtest, rostest and Python test; fails on any failure.
test: setup build
	@rm -rf $(BUILD)/test_results
	@$(DEVEL) && $(MAKE) -C $(BUILD) -j$(JOBS) --no-print-directory tests > $(BUILD)/tests-build.log 2>&1 \
	  || { tail -50 $(BUILD)/tests-build.log; exit 1; }
	@echo "running tests (full log: $(BUILD)/run_tests.log)"
	@$(DEVEL) && $(MAKE) -C $(BUILD) -j1 -k --no-print-directory run_tests > $(BUILD)/run_tests.log 2>&1 || true
	@grep -E "^\[  FAILED  \] [A-Za-z]|FAILURE:|ERROR:" $(BUILD)/run_tests.log | sort -u || true
	@$(DEVEL) && /usr/bin/python3 $(CURDIR)/.ci/test_summary.py $(BUILD)/test_results

# The main job: the placement optimisation of the dissertation's use case 1
# (one LiDAR; perimeter, orientation and FOV free) with a budget that takes
# about three minutes on two cores; writes build/demo/report.md and prints the best placement.
DEMO_BUDGET ?= 4200
demo: setup build
	@rm -rf $(BUILD)/demo
	@$(DEVEL) && rosrun placement_opt optimise --config $(CURDIR)/placement_opt/config/use_case_1.yaml \
	  --out $(BUILD)/demo --budget $(DEMO_BUDGET) --workers $(JOBS)
	@echo "demo report: $(BUILD)/demo/report.md"

# Benchmarks: prints their JSON lines and keeps a record in docs/benchmarks.md.
# Optuna (for the optimiser comparison) lives only in its own virtualenv.
BENCH_VENV := $(BUILD)/bench_venv
OPTUNA_VERSION := 5.0.0
bench: setup build
	@[ -e $(BENCH_VENV)/.optuna-$(OPTUNA_VERSION) ] || { echo "make bench: installing optuna==$(OPTUNA_VERSION) into $(BENCH_VENV)"; \
	  [ -x $(BENCH_VENV)/bin/python ] || /usr/bin/python3 -m venv $(BENCH_VENV); \
	  $(BENCH_VENV)/bin/pip install --quiet --disable-pip-version-check optuna==$(OPTUNA_VERSION) && \
	  touch $(BENCH_VENV)/.optuna-$(OPTUNA_VERSION); }
	@$(DEVEL) && BENCH_PYTHON=$(BENCH_VENV)/bin/python bash $(CURDIR)/docs/run_benchmarks.sh $(CURDIR)/docs/benchmarks.md

# libFuzzer targets of the drivers' decoders (wheelchair_hw/fuzz), FUZZ_SECONDS each (default 300).
fuzz: setup
	@FUZZ_OUT=$(BUILD)/fuzz bash $(CURDIR)/wheelchair_hw/fuzz/run_fuzzers.sh

clean:
	rm -rf $(BUILD)
