# PERI-SHPB: two commands for a new user.
#   make run    set up everything that is missing, then run the main job (make run
#               RESOLUTION=default: the study at the default resolution)
#   make test   set up, then run every test (ctest: C++ unit tests and LAMMPS decks; pytest)
# the Debian interpreter: it has the python3-numpy/scipy/matplotlib/pytest that
# tools/setup.sh installs, while the first python3 on PATH may have none of them
PYTHON := $(or $(PERI_SHPB_PYTHON),/usr/bin/python3)
BUILD  := build
JOBS   ?= $(shell nproc)

.PHONY: all setup run test unit bench clean format

all: setup

setup:
	@bash tools/setup.sh

# the study's resolution: quick (0.4 mm, m = 3) for a first run; RESOLUTION=default (0.3 mm,
# m = 4, where the calibrated G_c has converged to 2-5%) for the study of doc/study.rst
RESOLUTION ?= quick

# the diagnosis stops at its first cause: on Table 2 the surrogate's search for a second
# (each value held makes new families of runs) costs more than the whole first run
run: setup
	@bin/peri-shpb study --out out/study --resolution $(RESOLUTION) --diagnose quick --surrogate --max-causes 1
	@echo "report: out/study/report.md"

test: setup
	@bash tools/run_tests.sh

bench: setup
	@$(PYTHON) bench/bench_compat.py
	@$(PYTHON) bench/bench_block.py
	@$(PYTHON) bench/bench_diagnose.py

# LAMMPS's own style file, from the LAMMPS source the build was configured against
LAMMPS_SRC = $(shell sed -n 's/^LAMMPS_SOURCE_DIR:PATH=//p' $(BUILD)/CMakeCache.txt 2>/dev/null)

format:
	@test -f "$(LAMMPS_SRC)/.clang-format" || { echo "make format: no LAMMPS source found (run make setup first)"; exit 1; }
	@clang-format -i --style=file:$(LAMMPS_SRC)/.clang-format src/PERI-SHPB/*.cpp src/PERI-SHPB/*.h tests/unit/*.cpp

clean:
	rm -rf $(BUILD)
