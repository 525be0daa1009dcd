# dyncourse: everything a fresh clone needs is installed by these targets.
PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
# The student's side: the runtime alone, installed as a student's machine or a hub image installs it
# (not editable, so nothing in it points back into this checkout).
STUDENT_VENV := .venv-student
STUDENT_STAMP := $(STUDENT_VENV)/.installed
RUNTIME_FILES := $(shell find runtime -type f \( -name '*.py' -o -name '*.toml' -o -name '*.js' -o -name '*.css' \) -not -path '*/build/*' 2>/dev/null)
export PATH := $(abspath $(BIN)):$(PATH)

.PHONY: demo test lab hub lint bench clean

$(STAMP): pyproject.toml runtime/pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip
	$(BIN)/python -m pip install -q -e ./runtime -e '.[test]'
	touch $(STAMP)

$(STUDENT_STAMP): $(RUNTIME_FILES)
	test -x $(STUDENT_VENV)/bin/python || $(PYTHON) -m venv $(STUDENT_VENV)
	$(STUDENT_VENV)/bin/python -m pip install -q --upgrade pip
	rm -rf runtime/build
	$(STUDENT_VENV)/bin/python -m pip install -q --force-reinstall --no-deps ./runtime
	$(STUDENT_VENV)/bin/python -m pip install -q './runtime[lab]'
	rm -rf runtime/build runtime/*.egg-info
	touch $(STUDENT_STAMP)

demo: $(STAMP)
	$(BIN)/dyncourse demo

test: $(STAMP) $(STUDENT_STAMP)
	bash scripts/ensure-chromium.sh
	bash scripts/ensure-hub.sh $(VENV) $(STUDENT_VENV)
	bash scripts/ensure-postgres.sh
	$(BIN)/ruff check .
	$(BIN)/python -m pytest -n 2 --durations=25  # the two cores: about 18 minutes; the slowest tests listed at the end

lab: $(STAMP) $(STUDENT_STAMP)
	$(BIN)/dyncourse lab --student-env $(STUDENT_VENV)

# A class on this server, as root: its environments in $(HUB_PREFIX), made from the system's Python (which
# every account can run), the instructor side and the course closed to students (scripts/hub-envs.sh).
HUB_PREFIX ?= /opt/dyncourse
hub:
	bash scripts/hub-envs.sh $(HUB_PREFIX)
	bash scripts/ensure-hub.sh $(HUB_PREFIX)/instructor $(HUB_PREFIX)/student
	$(HUB_PREFIX)/instructor/bin/dyncourse hub start --course $(HUB_PREFIX)/course --student-env $(HUB_PREFIX)/student $(if $(INSTRUCTOR),--instructor $(INSTRUCTOR))

lint: $(STAMP)
	$(BIN)/ruff check .

bench: $(STAMP)
	for b in benchmarks/*.py; do $(BIN)/python $$b || exit 1; done

clean:
	rm -rf $(VENV) $(STUDENT_VENV) build *.egg-info runtime/build runtime/*.egg-info .pytest_cache
