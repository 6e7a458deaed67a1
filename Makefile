# twofold: `make demo` renders the bundled sample, `make test` runs the tests, `make bench` the benchmarks.
# Each target creates the virtual environment .venv on first use (Python 3.11+ needed, no root).

PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin

.PHONY: demo test bench lint readme-images clean

$(BIN)/python:
	@$(PYTHON) -c 'import sys; sys.exit(0 if sys.version_info >= (3, 11) else "twofold needs Python 3.11 or newer; set PYTHON=python3.11")'
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip

$(VENV)/.installed: $(BIN)/python pyproject.toml
	$(BIN)/python -m pip install --quiet -e .
	@touch $@

$(VENV)/.installed-test: $(VENV)/.installed
	$(BIN)/python -m pip install --quiet -e '.[test]'
	@touch $@

demo: $(VENV)/.installed
	$(BIN)/twofold demo

test: $(VENV)/.installed-test
	$(BIN)/python -m pytest

bench: $(VENV)/.installed
	$(BIN)/python benchmarks/run.py
	$(BIN)/python benchmarks/bench_scene.py
	$(BIN)/python benchmarks/bench_skeleton.py
	$(BIN)/python benchmarks/bench_sheet_arap.py
	$(BIN)/python benchmarks/bench_sheet.py
	$(BIN)/python benchmarks/bench_batch.py

# the pictures in README.md, made by the tool itself from the bundled sample
readme-images: $(VENV)/.installed
	mkdir -p build
	$(BIN)/twofold demo -o build/readme --size 384
	mkdir -p docs/images
	cp build/readme/head-views.png docs/images/head-views.png
	$(BIN)/twofold turntable head -o docs/images/head-turntable.gif --frames 36 --pitch 10 --size 256 --no-progress
	$(BIN)/twofold import svg docs/examples/svg-views/front.svg@0,0 docs/examples/svg-views/side.svg@90,0 \
		docs/examples/svg-views/top.svg@0,-90 -o build/readme/pip.json
	$(BIN)/twofold views build/readme/pip.json -o docs/images/pip-views.png --columns 6 --size 160
	$(BIN)/twofold views hand --time 0.5 -o docs/images/hand-fist-views.png --columns 6 --size 160
	$(BIN)/twofold animate orange -o docs/images/orange-peel.gif --fps 8 --size 220 --no-progress
	$(BIN)/twofold animate ribbon -o docs/images/ribbon-twist.gif --fps 8 --size 300 --no-progress
	$(BIN)/twofold animate bottle -o docs/images/bottle-roll.gif --fps 8 --size 200 --no-progress
	$(BIN)/twofold render-scene house-flyby -o docs/images/house-flyby.gif --size 320 --fps 12 --no-progress
	$(BIN)/twofold export sprites head -o build/readme/head-sprites.png --yaws 16 --pitches 0,30 --size 96
	cp build/readme/head-sprites.png docs/images/head-sprites.png
	$(BIN)/twofold turntable rocket -o build/readme/rocket.apng --transparent --size 160 --frames 24 --fps 12 --no-progress
	cp build/readme/rocket.apng docs/images/rocket-turntable-apng.png

lint: $(VENV)/.installed-test
	$(BIN)/python -m mypy src/twofold

clean:
	rm -rf $(VENV) twofold-demo build .pytest_cache .hypothesis .mypy_cache
