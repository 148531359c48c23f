"""pytest set-up: import peri_shpb from the repository's python/ directory."""

import sys
from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO_ROOT / "python"))

from peri_shpb.synthetic import SyntheticSpec, write_synthetic_test  # noqa: E402


@pytest.fixture
def make_test_dir(tmp_path):
    """Factory: write a synthetic test directory and return (path, truth)."""
    def make(name="test", **spec_fields):
        directory = tmp_path / name
        truth = write_synthetic_test(directory, SyntheticSpec(**spec_fields))
        return directory, truth
    return make


@pytest.fixture
def simulator(tmp_path):
    """diagnose's Simulator on a scratch directory (quick resolution, one rank, one job,
    quiet), its thread pool shut down afterwards."""
    from peri_shpb.diagnose import Simulator
    sim = Simulator(tmp_path, "quick", 1, 1, True)
    yield sim
    sim.pool.shutdown()


def pytest_terminal_summary(terminalreporter):
    """The generated malformed-input set (test_malformed_inputs.py): how many cases, and
    what became of them."""
    import collections

    module = sys.modules.get("test_malformed_inputs")
    if module is None or not module.OUTCOMES:
        return
    counts = collections.Counter(outcome.split(":")[0] for _, outcome in module.OUTCOMES)
    terminalreporter.write_sep("-", "malformed CLI inputs")
    terminalreporter.write_line(f"{len(module.OUTCOMES)} cases: " + ", ".join(
        f"{n} {outcome}" for outcome, n in counts.most_common()))
    for case, outcome in module.OUTCOMES:
        if not outcome.startswith("refused"):
            terminalreporter.write_line(f"  {case}: {outcome}")
