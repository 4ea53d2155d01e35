# rotor_sim_ros: `make run` starts the simulator and the FFT node on the default compressor model
# with a live status line; `make test` runs the whole test suite.  Both create the virtual
# environment (.venv, pinned versions from requirements*.txt) on first use.
VENV ?= .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed

.PHONY: run test test-fast lint bench clean

$(STAMP): requirements.txt requirements-test.txt setup.py
	python3 -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -r requirements-test.txt
	$(PY) -m pip install --quiet --no-deps -e .
	$(PY) -m rotor_sim_ros.core.warmup
	touch $@

run: $(STAMP)
	$(PY) -m rotor_sim_ros.tools.bringup $(ARGS)

test: $(STAMP)
	$(PY) -m pytest $(ARGS)

test-fast: $(STAMP)
	$(PY) -m pytest -m "not slow and not ros" $(ARGS)

lint: $(STAMP)
	$(VENV)/bin/ruff check rotor_sim_ros test bench launch setup.py

bench: $(STAMP)
	$(PY) bench/bench_realtime.py

clean:
	rm -rf $(VENV) build install log
