# nutshell: two commands do all the set-up.
#   make demo   the whole pipeline once: nodes, a goal, a bag, a summary, a plot
#   make test   lint (ruff), type check (mypy), tests (pytest)
# Both create and reuse a local virtual environment (.venv) with the pinned
# dependencies of constraints.txt.

PYTHON ?= python3
VENV ?= .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.nutshell-installed
PACKAGES := $(wildcard robot_model trajectory_node controller_node ik_node sim_node bags ros_runtime nutshell)

# DDS stays on loopback unless the caller widens it explicitly.
export ROS_AUTOMATIC_DISCOVERY_RANGE ?= LOCALHOST

# The suite also runs on Python 3.12 (the Python of Jazzy's Ubuntu 24.04) when
# that interpreter exists; here pyenv provides it. It runs every unit, property, DDS and
# interop test; the end-to-end scenarios (tests/e2e, ~1 min of launches) run on the
# default interpreter only, to keep CI short.
PYTHON312 ?= $(shell env PYENV_VERSION=3.12.1 python3.12 -c pass >/dev/null 2>&1 && echo "env PYENV_VERSION=3.12.1 python3.12")
VENV312 ?= .venv312
STAMP312 := $(VENV312)/.nutshell-installed

# The interoperability tests talk to an independent ROS 2 stack (ros2-client on RustDDS),
# built here from crates.io with the versions locked in interop/rust_peer/Cargo.lock.
CARGO ?= $(shell command -v cargo 2>/dev/null)
RUST_PEER := interop/rust_peer/target/release/rust_peer

.PHONY: venv test demo lint typecheck pytest pytest312 interop-peer test-ros clean

# The editable install maps the top-level packages that exist when it runs.
PACKAGE_INITS := $(wildcard */__init__.py)

$(STAMP): pyproject.toml constraints.txt $(PACKAGE_INITS)
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --disable-pip-version-check --upgrade "pip>=23"
	$(BIN)/python -m pip install --quiet --disable-pip-version-check -c constraints.txt -e '.[dev]'
	touch $(STAMP)

venv: $(STAMP)

lint: $(STAMP)
	$(BIN)/ruff check .

typecheck: $(STAMP)
	$(BIN)/mypy $(PACKAGES) examples tests

# make test is ROS-free even in a shell where ROS 2 is sourced: the dds backend, and the
# real-Jazzy checks of tests/ros skip with their reason.
pytest: $(STAMP)
	NUTSHELL_BACKEND=dds $(BIN)/pytest

$(STAMP312): pyproject.toml constraints.txt $(PACKAGE_INITS)
	test -x $(VENV312)/bin/python || $(PYTHON312) -m venv $(VENV312)
	$(VENV312)/bin/python -m pip install --quiet --disable-pip-version-check --upgrade "pip>=23"
	$(VENV312)/bin/python -m pip install --quiet --disable-pip-version-check -c constraints.txt -e '.[dev]'
	touch $(STAMP312)

ifneq ($(strip $(PYTHON312)),)
pytest312: $(STAMP312)
	NUTSHELL_BACKEND=dds $(VENV312)/bin/pytest -q -p no:cacheprovider --ignore=tests/e2e
else
pytest312:
	@echo "python3.12 not found: the Python 3.12 run is skipped"
endif

ifneq ($(strip $(CARGO)),)
interop-peer: $(RUST_PEER)
$(RUST_PEER): interop/rust_peer/Cargo.toml interop/rust_peer/Cargo.lock $(wildcard interop/rust_peer/src/*.rs)
	$(CARGO) build --quiet --release --locked --manifest-path interop/rust_peer/Cargo.toml
else
interop-peer:
	@echo "cargo not found: the Rust interop peer is not built and its tests are skipped"
endif

test: lint typecheck interop-peer pytest pytest312

# Checks against a real ROS 2 Jazzy; not part of `make test` nor CI. Source it through ROS_SETUP:
#   ROS_SETUP=/opt/ros/jazzy/setup.bash make test-ros
# The nodes, DDS, bag, launch and end-to-end tests run on the rclpy backend, and tests/ros
# checks our nodes and bags with the real tools (ros2cli, ros2 bag, colcon, ros2 launch).
# DDS stays on loopback: CYCLONEDDS_URI is the LOCALHOST configuration of ros_runtime.discovery.
ROS_SETUP ?=
ROS_TESTS := tests/ros tests/e2e tests/bags/test_recorder.py tests/examples \
	tests/ros_runtime/test_signals_from_scripts.py \
	$(wildcard tests/*_node/test_node.py) \
	tests/nutshell/test_launch_dds.py tests/nutshell/test_launch_runner.py \
	tests/nutshell/test_goal_joint.py tests/nutshell/test_goal_pose.py \
	tests/nutshell/test_experiment_domain.py tests/nutshell/test_launch_launch_py.py
LOOPBACK_URI = $(shell $(BIN)/python -c 'from ros_runtime.discovery import cyclonedds_config; print(cyclonedds_config("LOCALHOST"))')

test-ros: $(STAMP)
	@test -n "$(ROS_SETUP)" || { echo "usage: ROS_SETUP=/opt/ros/jazzy/setup.bash make test-ros"; exit 2; }
	bash -c 'source "$(ROS_SETUP)" && \
	  export NUTSHELL_TEST_ROS=1 NUTSHELL_BACKEND=rclpy RMW_IMPLEMENTATION=rmw_cyclonedds_cpp \
	         ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST CYCLONEDDS_URI='"'"'$(LOOPBACK_URI)'"'"' && \
	  $(BIN)/pytest -p no:cacheprovider -rfEs $(ROS_TESTS)'

# The main job: every node as its own process on a local (loopback) DDS domain,
# a pose goal, a recorded bag, a metrics summary and a plot under runs/.
demo: $(STAMP)
	$(BIN)/nutshell demo

clean:
	rm -rf $(VENV) $(VENV312) .mypy_cache .pytest_cache .ruff_cache *.egg-info
