# railload_ros developer targets.  Needs only python3 (3.11) and make; everything else comes
# from requirements.txt into .venv.
#
#   make venv     create .venv from requirements.txt (reused while requirements.txt is unchanged)
#   make build    colcon build of railload_msgs and railload_ros (build/ install/ log/ in
#                 the repository root; colcon_defaults.yaml lists both for a plain colcon)
#   make check    ruff, mypy and the check tier (test/check_tier.txt: no colcon build, no
#                 DDS) in PYTEST_WORKERS workers: under a minute
#   make test     make check, then build, then every other test once through colcon test,
#                 in PYTEST_WORKERS (2) pytest-xdist workers (make test PYTEST_WORKERS=0: in
#                 one process; extra pytest arguments: make test PYTEST_ARGS='-k wheel -x')
#   make test-min the core, bag and offline tests in .venv-min: the oldest numpy, scipy,
#                 PyYAML, matplotlib the package states it supports (requirements-min.txt;
#                 no ROS, no colcon; .ci/run runs it after make test)
#   make demo     python -m railload_ros.cli.main demo
#   make bench    python -m railload_ros.cli.main bench
#   make accuracy python -m railload_ros.cli.main accuracy (the table of docs/accuracy.md)
#   make chromium install Debian's chromium for the cab page's test (as root, apt-get)
#   make clean    remove build/ install/ log/ out/ and caches (keeps .venv)
#   make distclean  clean, and remove .venv

SHELL := /bin/bash
.SHELLFLAGS := -o pipefail -c
.DEFAULT_GOAL := test

PYTHON ?= $(shell command -v python3.11 2>/dev/null || command -v python3)
VENV := .venv
VENV_PY := $(VENV)/bin/python
VENV_STAMP := $(VENV)/.railload-requirements.stamp
PYTEST_ARGS ?=
# Two workers, one a core: a third made the timing tests part from their bounds (a lost
# sample, a late liveliness event) in one run of four on an idle two-core machine;
# each worker has its own ROS domain, and the groups (the timing and cpu_heavy tests in
# one, every other file in its own) are made in test/conftest.py and scheduled in the
# order it gives them.
PYTEST_WORKERS ?= 2
# colcon's console output: the build shows stderr only; the test streams pytest's output.
COLCON_QUIET := console_cohesion- status- terminal_title-
COLCON_EVENTS := console_direct+ $(COLCON_QUIET)
ENV := source .ci/env.sh
COLCON_BUILD := start=$$(date +%s) && colcon build --paths . railload_msgs \
	--event-handlers $(COLCON_QUIET) \
	&& echo "build: colcon build took $$(( $$(date +%s) - start )) s"

# The check tier's paths; make test leaves them out, make check runs them.
CHECK_TIER := $(shell grep -v '^\#' test/check_tier.txt)
CHECK_XDIST := $(if $(filter 0,$(PYTEST_WORKERS)),,-n $(PYTEST_WORKERS))


VENV_MIN := .venv-min
VENV_MIN_STAMP := $(VENV_MIN)/.railload-requirements.stamp
# The tests of test-min: the core, the CDR and bag layers and the offline analysis.  Left
# out: the three analysis modules that import the synthesizer at module level (it needs
# Pinocchio, whose wheels need numpy >= 2) and test_accuracy (the truth's wheel loads are
# the simulator's contacts, railload_ros.synth); the tests of the synthesizer's demo bags
# skip, saying so, and are counted in the summary; a skip for any other reason fails.
MIN_SKIP_REASON := the synthesizer needs Pinocchio
MIN_TESTS := test/core test/cdr test/bagio test/analysis \
	--ignore=test/analysis/test_chunked.py --ignore=test/analysis/test_sensor_arrays.py \
	--ignore=test/analysis/test_summary.py --ignore=test/analysis/test_accuracy.py

.PHONY: venv venv-min build check test test-min demo bench accuracy chromium clean distclean

venv: $(VENV_STAMP)

# A changed requirements.txt (or a broken .venv) makes a new .venv from scratch, so that
# what runs here is what a fresh clone gets.  The lock on requirements.txt keeps two makes
# in one work tree from building the venv at the same time.
$(VENV_STAMP): requirements.txt
	@set -e; exec 8<requirements.txt; flock 8; \
	if [ -f $@ ] && [ $@ -nt requirements.txt ]; then exit 0; fi; \
	$(PYTHON) -c 'import sys; assert sys.version_info[:2] == (3, 11), \
	  "Python 3.11 is needed (the ROS 2 Jazzy wheels are cp311), found " + sys.version'; \
	start=$$(date +%s); \
	echo "venv: creating $(VENV) from requirements.txt with $(PYTHON)"; \
	rm -rf $(VENV); \
	$(PYTHON) -m venv $(VENV); \
	touch $(VENV)/COLCON_IGNORE; \
	for shell in sh bash zsh; do \
	  echo '# .venv is an ament prefix (on AMENT_PREFIX_PATH, see .ci/env.sh); no setup here.' \
	    > $(VENV)/local_setup.$$shell; \
	done; \
	$(VENV_PY) -m pip install --no-input --quiet --require-virtualenv -r requirements.txt \
	  2> >(grep -v "is ignored: it is neither a file nor a directory" >&2); \
	$(VENV_PY) -m pip check; \
	touch $@; \
	echo "venv: $(VENV) ready in $$(( $$(date +%s) - start )) s"

venv-min: $(VENV_MIN_STAMP)

# As $(VENV_STAMP), from requirements-min.txt; COLCON_IGNORE keeps colcon out of it.
$(VENV_MIN_STAMP): requirements-min.txt
	@set -e; exec 8<requirements-min.txt; flock 8; \
	if [ -f $@ ] && [ $@ -nt requirements-min.txt ]; then exit 0; fi; \
	start=$$(date +%s); \
	echo "venv-min: creating $(VENV_MIN) from requirements-min.txt with $(PYTHON)"; \
	rm -rf $(VENV_MIN); \
	$(PYTHON) -m venv $(VENV_MIN); \
	touch $(VENV_MIN)/COLCON_IGNORE; \
	$(VENV_MIN)/bin/python -m pip install --no-input --quiet --require-virtualenv \
	  -r requirements-min.txt 2> >(grep -v "is ignored: it is neither a file nor a directory" >&2); \
	$(VENV_MIN)/bin/python -m pip check; \
	touch $@; \
	echo "venv-min: $(VENV_MIN) ready in $$(( $$(date +%s) - start )) s"

# Without the ROS environment: nothing of .venv, the install space or ROS on the paths.
test-min: venv-min
	@start=$$(date +%s); status=0; mkdir -p build/min; \
	env -u VIRTUAL_ENV -u AMENT_PREFIX_PATH -u LD_LIBRARY_PATH -u ROS_DISTRO \
	  PYTHONPATH=$(CURDIR) MPLBACKEND=Agg PYTHONUNBUFFERED=1 \
	  $(VENV_MIN)/bin/python -m pytest -q -p no:cacheprovider -rs \
	  --junitxml=build/min/pytest.xml $(MIN_TESTS) || status=$$?; \
	$(VENV_MIN)/bin/python -c 'import numpy, scipy, yaml, matplotlib, sys; \
	  print("test-min: Python", sys.version.split()[0], "numpy", numpy.__version__, \
	        "scipy", scipy.__version__, "PyYAML", yaml.__version__, \
	        "matplotlib", matplotlib.__version__)'; \
	echo "test-min: $$(( $$(date +%s) - start )) s"; \
	$(VENV_MIN)/bin/python .ci/junit_summary.py build/min/pytest.xml --label railload_ros_min \
	  --skip-reason "$(MIN_SKIP_REASON)" || status=$$(( status ? status : 1 )); \
	exit $$status

# colcon build, under a lock on the Makefile so that two makes in one work tree take turns.
build: venv
	@exec 7<Makefile && flock 7 && $(ENV) && $(COLCON_BUILD)

# The fast gate: the linter, the type check and the tests that need no build and no DDS
# (the conftest refuses rclpy and the install space to them: RAILLOAD_CHECK_TIER=1).
check: venv
	@start=$$(date +%s) && export RAILLOAD_NO_INSTALL=1 && $(ENV) && ruff check . && mypy && \
	RAILLOAD_CHECK_TIER=1 python -m pytest -q -p no:cacheprovider $(CHECK_XDIST) $(CHECK_TIER) && \
	echo "check: passed in $$(( $$(date +%s) - start )) s"

# make check, then the rest of the suite, exactly once, through colcon test.  It fails on a failing or erroring
# test, on a pytest error exit (2, 3, 4), and on "no test ran": colcon's pytest step treats
# pytest's exit code 5 (no tests collected) as success, so the junit xml is checked after.
export PYTEST_ARGS PYTEST_WORKERS
test: check chromium
	@exec 7<Makefile && flock 7 && $(ENV) && $(COLCON_BUILD) && \
	export RAILLOAD_FRESH_DOMAIN=1 && source .ci/env.sh && \
	echo "test: ROS_DOMAIN_ID=$$ROS_DOMAIN_ID" \
	  "ROS_AUTOMATIC_DISCOVERY_RANGE=$$ROS_AUTOMATIC_DISCOVERY_RANGE" \
	  "AMENT_PREFIX_PATH=$$AMENT_PREFIX_PATH" && \
	eval "extra=(-n $(PYTEST_WORKERS) --dist loadgroup --no-loadscope-reorder $$PYTEST_ARGS)" && \
	for path in $(CHECK_TIER); do extra+=("--ignore=$$path"); done && \
	args=(--paths . --return-code-on-test-failure --python-testing pytest \
	      --event-handlers $(COLCON_EVENTS)) && \
	args+=(--pytest-args); for word in "$${extra[@]}"; do args+=(" $$word"); done && \
	status=0 && \
	{ colcon test "$${args[@]}" || status=$$?; } && \
	{ colcon test-result --all --verbose || status=$$(( status ? status : 1 )); } && \
	{ python .ci/junit_summary.py build/railload_ros/pytest.xml \
	  || status=$$(( status ? status : 1 )); } && \
	exit $$status

demo: build
	@$(ENV) && python -m railload_ros.cli.main demo

bench: build
	@$(ENV) && python -m railload_ros.cli.main bench

# Needs only the venv (no colcon build): the synthesizer and the core chain in Python.
accuracy: venv
	@$(ENV) && python -m railload_ros.cli.main accuracy

# Headless Chromium for test/logbook/test_paper_cycle.py (the cab page); Debian's package.
chromium:
	@if command -v chromium >/dev/null 2>&1; then exit 0; fi; \
	if [ "$$(id -u)" != 0 ]; then \
	  echo "chromium: not installed; as root: apt-get update && apt-get install -y chromium" \
	    "(the cab page's test fails without it)" >&2; exit 1; fi; \
	echo "chromium: installing Debian's chromium (apt-get)"; \
	apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium

clean:
	rm -rf build install log out .pytest_cache
	find . \( -path ./.venv -o -path ./.venv-min \) -prune -o -name __pycache__ -type d \
	  -prune -exec rm -rf {} +
	find . \( -path ./.venv -o -path ./.venv-min \) -prune -o -name '*.egg-info' -type d \
	  -prune -exec rm -rf {} +

distclean: clean
	rm -rf $(VENV) $(VENV_MIN)
