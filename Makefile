# upfc_ros: `make demo` and `make test` set everything up on first use (scripts/setup.sh)
# and reuse it afterwards (stamps keyed on requirements.txt and msg_defs/ hashes).
SHELL := /bin/bash
VENV  := $(CURDIR)/.venv
PY    := $(VENV)/bin/python
# The ROS environment the tests and the demo run in (what `. .venv/bin/activate` sets).
TESTS ?= test
ROS_ENV := VIRTUAL_ENV=$(VENV) PATH=$(VENV)/bin:$$PATH \
           AMENT_PREFIX_PATH=$(VENV)$${AMENT_PREFIX_PATH:+:$$AMENT_PREFIX_PATH} \
           CMAKE_PREFIX_PATH=$(VENV)$${CMAKE_PREFIX_PATH:+:$$CMAKE_PREFIX_PATH}

.PHONY: help setup test demo bags clean distclean

help:
	@echo "make demo       set up if needed, run the default scenario through ROS 2 in lockstep, print its metrics"
	@echo "make test       set up if needed, run the whole test suite (TESTS=test/integration, PYTEST_ARGS='-k kill')"
	@echo "make bags       regenerate the example bags in bags/ (real processes, recorded to MCAP)"
	@echo "make setup      create/refresh .venv: wheels, upfc_ros_msgs, upfc_ros, ros2 launcher"
	@echo "make clean      remove build outputs (build/, install/, log/, caches)"
	@echo "make distclean  clean, and remove .venv"

setup:
	@scripts/setup.sh

test: setup
	@echo "pytest $(TESTS) $(PYTEST_ARGS)  (ROS env of .venv)"
	@$(ROS_ENV) $(PY) -m pytest $(TESTS) $(PYTEST_ARGS)

demo: setup
	@$(ROS_ENV) $(VENV)/bin/upfc-ros demo

bags: setup
	$(ROS_ENV) scripts/make_bags.sh

clean:
	rm -rf build install log .pytest_cache *.egg-info
	find . -path ./.venv -prune -o -name __pycache__ -type d -prune -exec rm -rf {} +
	rm -rf $(VENV)/.upfc_stamps

distclean: clean
	rm -rf $(VENV)
