"""report.md's line on how the diagnosis ran its simulations: a summary table's rows are
tuned to their rates, waveform tests run at their measured pulses, and the count it gives
is the one of the runs that did the work."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "python"))
from peri_shpb.diagnose_report import search_sentence  # noqa: E402


def test_waveform_tests_give_their_runs_not_a_summary_rows_tuning():
    line = search_sentence({"search": {"thorough": False, "waveform_tests_only": True},
                            "runs": {"made": 38, "reused": 2, "lammps_runs": 0}})
    assert line.startswith("Runs: each evaluation simulates every waveform test")
    assert "38 runs (2 reused)" in line
    assert "summary row" not in line and "LAMMPS runs" not in line


def test_summary_rows_give_their_lammps_runs():
    line = search_sentence({"search": {"thorough": False, "rate_tolerance": 0.05},
                            "runs": {"made": 10, "reused": 0, "lammps_runs": 31}})
    assert "each evaluation of a summary row tuned to its rate" in line
    assert "31 LAMMPS runs (0 reused)" in line
    thorough = search_sentence({"search": {"thorough": True, "rate_tolerance": 0.05},
                                "runs": {"made": 10, "reused": 0, "lammps_runs": 31}})
    assert "within 5% (the long search)" in thorough


def test_no_search_record_no_line():
    assert search_sentence({}) == ""
