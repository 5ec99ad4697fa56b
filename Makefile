# make demo: sclint on the bundled fixtures, outputs under out/.
# make test: the linter, the formatter's check and the type checker, then the test suite.  Both install
# what they need on a fresh Debian machine.
# make test-fast: the unit tests alone (tests/unit); make lint: ruff's linter and its formatter's check;
# make typecheck: mypy over sclint/ ([tool.mypy] in pyproject.toml).  .pre-commit-config.yaml runs the same.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
INSTALLED := $(VENV)/.installed
# Boost headers to parse against, Graphviz to render diagrams; the tests also read
# the Boost.Statechart examples that Debian ships in libboost1.74-doc, configure the
# CMake project of fixtures/projects with cmake, build a clang plugin with gcc (to show
# that sclint loads none), and draw the Mermaid diagrams and pages in Debian's chromium,
# through node (tools/package.json); Java runs PlantUML's jar, which Maven fetches, and
# doxygen builds the project of docs/documentation-tools.md.  The recorder (sclint/include)
# is built with g++ and clang++ under the sanitizers (clang's runtimes are
# libclang-rt-14-dev), its asynchronous machines with Boost.Thread's library; the tests
# that `sclint tests` writes are built with GoogleTest (libgtest-dev).
DEMO_PACKAGES := libboost-dev graphviz
TEST_PACKAGES := $(DEMO_PACKAGES) libboost1.74-doc cmake gcc g++ chromium nodejs default-jre-headless maven doxygen \
  clang libclang-rt-14-dev libboost-thread-dev libgtest-dev
JOBS ?= 2
# The real Mermaid (mermaid-cli and puppeteer; the ELK layout mmdc registers, measured
# in bench/diagrams.py), SCXML interpreter (SCION) and XState, and @xstate/graph (its
# shortest paths, against sclint path's), pinned by tools/package-lock.json.
RENDERERS := tools/node_modules/.installed
# PlantUML itself, which draws the PlantUML export in the tests: the MIT-licensed build of
# its jar from Maven Central, by version and checksum, fetched by Maven's own client.
PLANTUML_VERSION := 1.2026.10
PLANTUML_SHA256 := b0387a5d8edf062a288017fa1b52aa1774ae6f7e90705194eaecff5ab8b80662
PLANTUML := tools/plantuml/plantuml-mit-$(PLANTUML_VERSION).jar
# pytest with Python's compiled modules written: where the environment sets
# PYTHONDONTWRITEBYTECODE, every sclint a test starts compiles its modules again, and
# each test process rewrites every test module's asserts again.  And the venvs the tests
# install into (the README's install, pre-commit's hooks) are not compiled ahead by pip:
# of every module installed, Python compiles the few a run imports, as it imports them.
PYTEST := env -u PYTHONDONTWRITEBYTECODE PIP_NO_COMPILE=1 $(BIN)/pytest

.PHONY: demo test test-fast lint typecheck soak debian-packages clean

# The bundled example machines, from the 2013 thesis on timers for Boost.Statechart and
# the Boost Statechart viewer, which sclint succeeds (README.md says what each is).
DEMO_INPUT := fixtures/document

demo: PACKAGES = $(DEMO_PACKAGES)
demo: debian-packages $(INSTALLED)
	@mkdir -p out
	$(BIN)/sclint check --exit-zero $(DEMO_INPUT)
	$(BIN)/sclint check --exit-zero --format sarif -o out/sclint.sarif $(DEMO_INPUT)
	$(BIN)/sclint model $(DEMO_INPUT) > out/model.json
	$(BIN)/sclint table $(DEMO_INPUT) -o out/table.txt
	$(BIN)/sclint diagram $(DEMO_INPUT) -o 'out/{machine}.svg'
	$(BIN)/sclint report $(DEMO_INPUT) -o out/report.html
	@echo
	@echo "outputs under out/:"
	@echo "  out/report.html    the HTML report: diagrams, findings, tables (open it in a browser)"
	@echo "  out/sclint.sarif   findings as SARIF 2.1.0 (for code scanning)"
	@echo "  out/model.json     the statechart model"
	@echo "  out/table.txt      transition table and statistics"
	@ls out/*.svg | sed 's/^/  /;s/$$/   diagram/'

# lint and typecheck first ([tool.ruff], [tool.mypy] in pyproject.toml): an error there fails in
# seconds, not after the suite.
# --durations: the 15 slowest tests close the output (bench/RESULTS.md, "Test suite time").
# --dist worksteal: a worker out of tests takes some of the other's, which may be in a long one.
# The tests also pip-install sclint into a venv of the oldest and of the newest Python
# they find (pyenv's, else python3.X on PATH; tests/integration/test_python_versions.py).
# What the suite needs is installed and checked three at a time (pip, npm and Maven wait
# on the network more than on a core), each target's output kept together.
test: PACKAGES = $(TEST_PACKAGES)
test: debian-packages
	$(MAKE) --no-print-directory --jobs=3 --output-sync=target lint typecheck $(RENDERERS) $(PLANTUML)
	$(PYTEST) -n $(JOBS) --dist worksteal -q --durations=15

# tests/unit: pure Python, no parse, renderer or browser (the pre-filter's tests read the
# C++ standard library's headers, which libboost-dev brings).
test-fast: PACKAGES = $(DEMO_PACKAGES)
test-fast: debian-packages $(INSTALLED)
	$(PYTEST) -q tests/unit

lint: $(INSTALLED)
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .

typecheck: $(INSTALLED)
	$(BIN)/mypy

# make soak: the tests whose size is the point at ten times their size in make test
# (tests/support/soak.py): 2,000 round-trip charts, 5,000 oracle charts, 2,000 fuzzed
# sources, 3,000 charts run by Boost against the simulator, 2,000 machines run by SCION,
# XState and @xstate/graph against the simulator; -rP prints the count each of them
# checked.  And the recorder built and run at every C++ standard by both compilers, and
# the comparison with and without precompiled headers over every fixture file and Boost
# example program alone, and every input's Mermaid picture drawn with ELK and measured.
SOAK_TESTS := tests/integration/test_round_trip.py tests/unit/test_reachability_oracle.py tests/cli/test_fuzz.py \
  tests/integration/test_boost_differential.py tests/integration/test_recorder.py \
  tests/integration/test_exports_simulated.py tests/integration/test_precompiled_headers.py \
  tests/browser/test_diagram_geometry.py
soak: PACKAGES = $(TEST_PACKAGES)
soak: debian-packages $(INSTALLED)
	SCLINT_SOAK=1 $(PYTEST) -n $(JOBS) -q -rP $(SOAK_TESTS)

# Installs the missing Debian packages when root, else says exactly what to install.
debian-packages:
	@missing=""; for p in $(PACKAGES); do dpkg -s $$p >/dev/null 2>&1 || missing="$$missing $$p"; done; \
	if [ -n "$$missing" ]; then \
	  if [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null; then \
	    echo "installing Debian packages:$$missing"; \
	    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $$missing >/dev/null; \
	  else \
	    echo "sclint needs these Debian packages:$$missing"; \
	    echo "install them with: sudo apt-get install$$missing"; exit 1; \
	  fi; \
	fi

# requirements.lock: the versions of everything pip installs, pyproject.toml's pins and what they pull in.
# The editable install is a path in a .pth file (compat): setuptools' default finder prints
# a banner on every install and is imported by every start of the venv's Python.
# --no-compile: of the modules installed (mypy's, networkx's, ...) Python compiles those a
# run imports, as it first imports them, rather than pip every one of them ahead.
$(INSTALLED): pyproject.toml requirements.lock
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install -q -c requirements.lock --upgrade pip
	$(BIN)/pip install -q --no-compile -c requirements.lock -e '.[test]' --config-settings editable_mode=compat
	@touch $@

# Puppeteer would download a browser of its own: there is none to download here, and
# the tests use Debian's chromium (tools/puppeteer-config.json) instead.
$(RENDERERS): tools/package.json tools/package-lock.json
	@command -v npm >/dev/null || { echo "sclint's tests need npm (sudo apt-get install npm)"; exit 1; }
	cd tools && PUPPETEER_SKIP_DOWNLOAD=1 npm ci --no-audit --no-fund --loglevel=error
	@touch $@

# The jar goes to a folder of its own (the tests take the one jar in it), checked before
# it is moved there.
$(PLANTUML):
	@command -v mvn >/dev/null || { echo "sclint's tests need Maven (sudo apt-get install maven)"; exit 1; }
	rm -rf tools/plantuml && mkdir -p tools/plantuml/.download
	mvn -q -B org.apache.maven.plugins:maven-dependency-plugin:3.6.1:copy \
	  -Dartifact=net.sourceforge.plantuml:plantuml-mit:$(PLANTUML_VERSION) -DoutputDirectory=tools/plantuml/.download
	echo "$(PLANTUML_SHA256)  tools/plantuml/.download/plantuml-mit-$(PLANTUML_VERSION).jar" | sha256sum --check --quiet
	mv tools/plantuml/.download/plantuml-mit-$(PLANTUML_VERSION).jar $@ && rm -rf tools/plantuml/.download

clean:
	rm -rf $(VENV) out .sclint_cache .mypy_cache tools/node_modules tools/plantuml
