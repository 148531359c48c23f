#!/usr/bin/env bash
# Every test, one summary: ctest (GoogleTest unit tests + LAMMPS deck tests) and pytest.
set -uo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_rmaps_base_oversubscribe=1

echo "== ctest (C++ unit tests and LAMMPS decks)"
ctest --test-dir build --output-on-failure -j "${JOBS:-2}" 2>&1 | tee build/ctest.log
ctest_rc=${PIPESTATUS[0]}

# the Debian interpreter, which has the python3-* packages tools/setup.sh installs (the first
# python3 on PATH may have no numpy); PERI_SHPB_PYTHON overrides it
python="${PERI_SHPB_PYTHON:-/usr/bin/python3}"
echo "== pytest (python/peri_shpb)"
if ls tests/python/test_*.py >/dev/null 2>&1; then
  "$python" -m pytest -q tests/python 2>&1 | tee build/pytest.log
  pytest_rc=${PIPESTATUS[0]}
else
  echo "no python tests" | tee build/pytest.log
  pytest_rc=0
fi

c_pass=$(grep -oE '[0-9]+ tests failed out of [0-9]+' build/ctest.log | awk '{print $6-$1}')
c_fail=$(grep -oE '[0-9]+ tests failed out of [0-9]+' build/ctest.log | awk '{print $1}')
if grep -q "100% tests passed" build/ctest.log; then
  c_pass=$(grep -oE '100% tests passed, 0 tests failed out of [0-9]+' build/ctest.log | awk '{print $NF}')
  c_fail=0
fi
p_pass=$(grep -oE '[0-9]+ passed' build/pytest.log | tail -1 | awk '{print $1}')
p_fail=$(grep -oE '[0-9]+ failed' build/pytest.log | tail -1 | awk '{print $1}')
pass=$(( ${c_pass:-0} + ${p_pass:-0} ))
fail=$(( ${c_fail:-0} + ${p_fail:-0} ))
echo
echo "== summary: ctest ${c_pass:-0} passed ${c_fail:-0} failed; pytest ${p_pass:-0} passed ${p_fail:-0} failed"
echo "$pass passed, $fail failed"
[ "$ctest_rc" -eq 0 ] && [ "$pytest_rc" -eq 0 ]
