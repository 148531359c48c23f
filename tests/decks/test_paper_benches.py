"""Quick forms of issue 18's benchmarks, run as doc/study.rst ("The paper's configuration")
gives them, on the quick grid: the horizon scaling of a calibrated G_c (two horizons at m = 3,
one rate) and a law run unchanged with its pulses tuned (Eq 4.1 carried from the paper's
horizon, two rates). The paper's configuration itself is test_paper_configuration."""

import json
import math
import subprocess
import sys

import pytest

from lmprun import ENV, ROOT

sys.path.insert(0, str(ROOT / "python"))
from peri_shpb.simulate import PAPER_HORIZON_M  # noqa: E402
from peri_shpb.study import EQ_4_1, RATE_TOL  # noqa: E402


def bench(script, *args, timeout=1200):
    proc = subprocess.run([sys.executable, str(ROOT / "bench" / script), *args], env=ENV,
                          capture_output=True, text=True, timeout=timeout)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    return proc.stdout


def test_horizon_scaling_quick_form(tmp_path):
    out = bench("bench_gc_horizons.py", "--horizons", "1.6e-3", "1.2e-3", "--m", "3",
                "--rates", "53.61", "--out", str(tmp_path), "--json", str(tmp_path / "h.json"))
    result = json.loads((tmp_path / "h.json").read_text())
    rows = {round(r["horizon_m"] * 1e3, 3): r for r in result["rows"]}
    assert set(rows) == {1.6, 1.2} and all(r["converged"] for r in rows.values())
    assert rows[1.6]["spacing_m"] == pytest.approx(rows[1.6]["horizon_m"] / 3, rel=1e-5)
    # a larger horizon needs a larger G_c for the same peak; the exponent is the slope of
    # ln G_c on ln horizon through the two. m = 3 is not converged (its G_c is 25-36% below
    # m = 4's) and a 1.6 mm horizon at m = 3 is 19 particles across the disc: measured
    # k = 0.53 here, against 0.97 +- 0.09 at m = 4 (doc/study.rst)
    k = result["exponents"]["pooled"]["exponent"]
    assert k == pytest.approx(math.log(rows[1.6]["gc"] / rows[1.2]["gc"]) / math.log(1.6 / 1.2),
                              rel=1e-9)
    assert 0.2 < k < 1.6
    assert "all rates (one offset each): k =" in out


def test_a_carried_law_quick_form(tmp_path):
    out = bench("bench_paper_law.py", "--resolution", "quick", "--rates", "13.48", "53.61",
                "--carry-from", "paper", "--exponent", "1", "--out", str(tmp_path),
                "--json", str(tmp_path / "law.json"))
    result = json.loads((tmp_path / "law.json").read_text())
    scale = 1.2e-3 / PAPER_HORIZON_M                 # 4.62: the critical-stretch scaling
    assert result["scale"] == scale
    for row in result["rows"]:
        assert row["gc"] == scale * (EQ_4_1[0] * row["rate"] + EQ_4_1[1])
        assert row["rate_converged"] and abs(row["strain_rate"] / row["rate"] - 1) <= RATE_TOL
        assert row["error_vs_measured"] == row["peak_MPa"] / row["measured_MPa"] - 1
    assert "errors against the measured peaks (max / RMS): this law" in out
    # the error summaries are of the tests run: the paper's over these two, not Table 2's
    assert "the paper's simulation 1.98% / 1.61%" in out
