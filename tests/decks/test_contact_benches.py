"""Quick forms of the objective-specimen benchmarks in bench/ (issue 12): each runs its
script on a coarse grid and checks what it printed against the figures measured there
(doc/study.rst gives the full runs and their commands)."""

import json
import sys

from lmprun import ROOT

sys.path.insert(0, str(ROOT / "bench"))
sys.path.insert(0, str(ROOT / "python"))

import bench_contact_convergence  # noqa: E402
import bench_contact_offsets  # noqa: E402
import bench_elastic_disc  # noqa: E402
import bench_gc_resolutions  # noqa: E402


def test_offsets_quick_form(tmp_path, capsys):
    """The default model (dx = 0.3 mm, horizon 1.2 mm, m = 4, contact hertz): four lattice
    offsets within 3% in the peak and the strain rate (measured 2.4% and 1.0%). At m = 3 the
    peak is not yet invariant (4.9% at 0.4 mm, 6.0% at 0.5 mm with a 1.5 mm horizon,
    doc/study.rst)."""
    out = tmp_path / "rows.json"
    bench_contact_offsets.main(["--laws", "hertz", "--dx", "3e-4", "--horizon", "1.2e-3",
                                "--json", str(out), "--out", str(tmp_path / "runs")])
    rows = json.loads(out.read_text())
    assert len(rows) == 4
    for key, bound in (("peak_MPa", 0.03), ("rate_per_s", 0.03)):
        values = [r[key] for r in rows]
        mean = sum(values) / 4
        assert max(abs(v / mean - 1) for v in values) < bound, (key, values)
    assert "max deviation" in capsys.readouterr().out


def test_convergence_quick_form(tmp_path, capsys):
    """A 1.5 mm horizon at m = 2.5, 3, 3.5: three runs, their changes and an order line."""
    out = tmp_path / "rows.json"
    bench_contact_convergence.main(["--horizon", "1.5e-3", "--m", "2.5", "3", "3.5",
                                    "--json", str(out), "--out", str(tmp_path / "runs")])
    rows = json.loads(out.read_text())
    assert [r["m"] for r in rows] == [2.5, 3, 3.5]
    assert all(r["peak_MPa"] > 100 for r in rows)
    printed = capsys.readouterr().out
    assert printed.count("change") == 2 and "observed order" in printed


def test_elastic_disc_quick_form(tmp_path, capsys):
    """dx = 0.4 mm with the isotropic correction: the stress-strain slope of the elastic disc
    within 4% of E/(1+3 nu) on every stretch of the loading branch (measured -0.7% to +2.9%;
    at dx = 0.5 mm the same correction reads 16.8% stiff, doc/study.rst)."""
    bench_elastic_disc.main(["--laws", "hertz", "--dg",
                             "quadrature gauss 3 correction isotropic", "--dx", "4e-4",
                             "--out", str(tmp_path)])
    line = [l for l in capsys.readouterr().out.splitlines() if "max deviation" in l][0]
    worst = float(line.split("max deviation ")[1].rstrip("%)"))
    assert worst < 4.0, line


def test_gc_resolutions_quick_form(tmp_path, capsys):
    """The script's inversion at the quick resolution (penalty, its study start) for 53.61
    1/s reaches the measured peak within the study's tolerance and prints the G_c ratio (the
    two-resolution runs take 15 min and more: doc/study.rst)."""
    out = tmp_path / "rows.json"
    bench_gc_resolutions.main(["--resolutions", "quick", "--rates", "53.61", "--horizon",
                               "1.5e-3", "--contact", "penalty", "--out", str(tmp_path),
                               "--json", str(out), "--jobs", "1"])
    rows = json.loads(out.read_text())
    from peri_shpb.study import PEAK_TOL
    for r in rows:
        assert abs(r["peak_MPa"] / r["measured_MPa"] - 1) <= PEAK_TOL + 1e-9, r
    assert "G_c ratio" in capsys.readouterr().out
