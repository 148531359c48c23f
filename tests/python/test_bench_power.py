"""The arithmetic of bench/bench_diagnose_power.py: which strengths count as found, and what
a row takes from a diagnosis report."""

import importlib.util
import sys
from pathlib import Path

import pytest

BENCH = Path(__file__).resolve().parents[2] / "bench"
sys.path.insert(0, str(BENCH))       # it imports the coverage bench's diagnose_case
spec = importlib.util.spec_from_file_location("bench_diagnose_power",
                                              BENCH / "bench_diagnose_power.py")
power = importlib.util.module_from_spec(spec)
spec.loader.exec_module(power)


def test_the_weakest_found_is_the_start_of_the_named_run_up_to_the_strongest():
    strengths = [480.0, 450.0, 440.0, 400.0]          # from the weakest to the strongest
    rows = [{"strength": s, "noise": 0.01, "named": named}
            for s, named in zip(strengths, (True, False, True, True))]
    rows += [{"strength": s, "noise": 0.02, "named": named}
             for s, named in zip(strengths, (False, False, False, False))]
    # 480 is named but 450 is not: a lucky draw, not power
    assert power.weakest_found(rows, strengths, 0.01) == 440.0
    assert power.weakest_found(rows, strengths, 0.02) is None
    every = [{"strength": s, "noise": 0.01, "named": True} for s in strengths]
    assert power.weakest_found(every, strengths, 0.01) == 480.0


def test_a_row_names_either_law_of_gc_and_reads_the_planted_effects_fit():
    report = {"cause": "rate_gc_power",
              "parameters": {"rate_gc_linear": {"value": 21.0, "uncertainty": 2.0}},
              "evidence": {"extensions": {"rate_gc_linear": {"scaled_misfit_drop": 40.0,
                                                             "significant": True}}}}
    row = power.row_of("rate_gc_linear", 20.0, 0.01, report)
    assert row["named"] and row["fitted"] == 21.0 and row["scaled_misfit_drop"] == 40.0
    report["cause"] = "none"
    assert not power.row_of("rate_gc_linear", 20.0, 0.01, report)["named"]
    # an effect the diagnosis did not try has no fit to read
    row = power.row_of("specimen_modulus", 440.0, 0.01, report)
    assert row["fitted"] is None and not row["named"]


@pytest.mark.parametrize("tests, expected", [(2, (250e6, 400e6)),
                                             (3, (250e6, 325e6, 400e6))])
def test_the_amplitudes_spread_over_the_blind_tests_range(tests, expected):
    assert power.amplitudes(tests) == pytest.approx(expected)
