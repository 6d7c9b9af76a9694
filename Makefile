# The one entry point for people and CI: `make run` (the main job) and `make test` (every test).
# Both do their own set-up: a virtual environment in .venv, the Rust build, the Python package.

VENV    ?= .venv
PY      := $(VENV)/bin/python
CARGO   ?= cargo
# Serializes concurrent set-ups of the shared virtual environment (parallel make, several shells).
LOCK    := flock $(VENV).lock
OUT     ?= out
SWEEP   ?= 2000
# Examples of the Python API fuzz (tests/python/test_fuzz.py): a small budget in `make test`
# (about 20 s), 10^5 in `make fuzz`.
TEST_FUZZ_EXAMPLES ?= 1500
FUZZ_EXAMPLES ?= 100000

.PHONY: run test fuzz-rust test-rust test-python fuzz py-dev venv browser bench fmt clippy doc clean

# The main job: the lecture's PDL2 program (examples/pezzo.pdl) with its taught positions and an
# I/O scenario, four cycles on the default arm; the three files of the run, a plot and the HTML
# report into $(OUT)/, and the cycle time.
CYCLES ?= 4

run:
	$(CARGO) run --release -q -p soave-cli -- run examples/pezzo.pdl --var examples/pezzo.lsv \
		--io examples/pezzo.toml --cycles $(CYCLES) --out $(OUT) --plot $(OUT)/pezzo.png
	$(CARGO) run --release -q -p soave-cli -- view $(OUT) --out $(OUT)/report.html
	@awk -F': ' '/^  "cycle_time"/ { sub(",", "", $$2); printf "cycle time %.3f s (mean of $(CYCLES) cycles, $(OUT)/summary.json)\n", $$2 }' $(OUT)/summary.json

$(VENV)/.stamp: tests/requirements.txt
	$(LOCK) sh -c 'test -x $(PY) || python3 -m venv $(VENV); $(PY) -m pip install -q --upgrade pip; $(PY) -m pip install -q -r tests/requirements.txt'
	touch $@

venv: $(VENV)/.stamp

py-dev: venv
	@# An extension built for another ABI (abi3, another Python) would shadow or be shadowed by
	@# the new one: Python prefers the version-specific file name. Keep only the one built here.
	$(LOCK) sh -c 'rm -f python/soave/_soave.*.so && env VIRTUAL_ENV=$(abspath $(VENV)) PATH=$(abspath $(VENV))/bin:$$PATH $(VENV)/bin/maturin develop --release -q'

# Tests run in release: the sweeps are 10-50x faster, and the release build is the one that
# `make run` and the Python package need anyway, so CI compiles one profile instead of two.
# Then one short pass of the core crates with debug assertions and overflow checks on (cargo
# profile ci-debug), small sweeps and fuzz runs: it catches a wrapped size or a broken
# invariant that the release build would let through.
# The proptest fuzz targets draw from a fixed seed here, as the Python fuzz does in CI, so that
# a run is repeatable; `make fuzz-rust` draws new cases each time (a seed of its own).
PROPTEST_SEED ?= 20261216

test-rust:
	PROPTEST_RNG_SEED=$(PROPTEST_SEED) SOAVE_SWEEP=$(SWEEP) $(CARGO) test -q --release
	PROPTEST_RNG_SEED=$(PROPTEST_SEED) SOAVE_SWEEP=100 SOAVE_FUZZ=64 $(CARGO) test -q --profile ci-debug \
		-p soave-traj -p soave-geom -p soave-robot -p soave-testkit

# The Rust fuzz targets with 10^5 cases each and fresh random cases, in release and then with
# debug assertions on.
fuzz-rust:
	SOAVE_FUZZ=100000 $(CARGO) test -q --release --test fuzz_traj --test fuzz_geom --test fuzz_robot -p soave-traj -p soave-geom -p soave-robot
	SOAVE_FUZZ=5000 $(CARGO) test -q --profile ci-debug --test fuzz_traj --test fuzz_geom --test fuzz_robot -p soave-traj -p soave-geom -p soave-robot

# Debian's Chromium for the report's browser tests (tests/python/test_report.py): Playwright
# drives this system browser and never downloads one. Installed with apt-get where missing
# (as root); elsewhere the tests skip, except under CI=true, where a missing browser fails.
CHROMIUM ?= /usr/bin/chromium
browser:
	@if [ ! -x $(CHROMIUM) ]; then \
		if command -v apt-get >/dev/null 2>&1 && [ "$$(id -u)" = 0 ]; then \
			apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null; \
		elif [ "$$CI" = true ]; then \
			echo "make browser: $(CHROMIUM) is missing and cannot be installed here (needs root and apt-get)"; exit 1; \
		else \
			echo "make browser: $(CHROMIUM) is missing (install Debian's chromium); the browser tests will skip"; \
		fi; \
	fi

test-python: py-dev browser
	SOAVE_SWEEP=$(SWEEP) SOAVE_FUZZ_EXAMPLES=$(TEST_FUZZ_EXAMPLES) $(PY) -m pytest -q

# The fuzz at its full budget, with its report (examples, refusals, slowest call per name).
fuzz: py-dev
	mkdir -p $(OUT)
	SOAVE_FUZZ_EXAMPLES=$(FUZZ_EXAMPLES) SOAVE_FUZZ_RANDOM=1 SOAVE_FUZZ_REPORT=$(OUT)/fuzz-report.json \
		$(PY) -m pytest -q -p no:cacheprovider tests/python/test_fuzz.py
	@$(PY) -c "import json; r = json.load(open('$(OUT)/fuzz-report.json')); print(f\"fuzz: {r['examples']} examples over {r['targets']} targets, {len(r['failures'])} failures, slowest call {r['slowest_s']:.3f} s\")"

test: test-rust test-python

bench: py-dev
	$(CARGO) bench
	for b in bench/bench_*.py; do $(PY) $$b || exit 1; done

fmt:
	$(CARGO) fmt --all --check

clippy:
	$(CARGO) clippy --all-targets -- -D warnings
	# The Python extension is outside the default members (see Cargo.toml); lint it too.
	$(CARGO) clippy -p soave-py --all-targets -- -D warnings

doc:
	RUSTDOCFLAGS="-D warnings" $(CARGO) doc --no-deps -p soave-traj -p soave-geom -p soave-robot -p soave-alloc

clean:
	rm -rf target $(VENV) $(OUT)
