"""The pulse of a summary row's runs (diagnose.Simulator): the study's half-sine
(simulate.SUMMARY_PULSE_S), both for a row tuned to its rate and for the surrogate's runs,
and their runs kept apart from runs of any other pulse."""

import numpy as np
import pytest

import peri_shpb.diagnose as diagnose_module
from peri_shpb.diagnose import MeasuredTest, Simulator
from peri_shpb.simulate import SUMMARY_PULSE_S, default_tmax
from peri_shpb.study import PULSE_DURATION_S


class Stop(Exception):
    """Raised by the fake runner in place of a LAMMPS run, carrying what it was asked."""


def row(rate=13.48):
    one = np.array([220.0])
    return MeasuredTest("summary_1", "summary", rate, one, one * 0.05, one * 0.05)


def test_the_study_and_diagnose_drive_a_row_with_one_pulse():
    assert PULSE_DURATION_S == SUMMARY_PULSE_S == 200e-6


def test_a_tuned_row_runs_the_summary_pulse(simulator, monkeypatch):
    def fake_simulate(rate, where, **options):
        raise Stop(options)

    monkeypatch.setattr(diagnose_module, "simulate", fake_simulate)
    with pytest.raises(Stop) as asked:
        simulator.run_summary_row(row(), {}, simulator.directory(row(), {}))
    assert asked.value.args[0]["duration"] == SUMMARY_PULSE_S


def test_a_surrogate_run_runs_the_summary_pulse(tmp_path, monkeypatch):
    pytest.importorskip("sklearn")
    sim = Simulator(tmp_path, "quick", 1, 1, True, surrogate=True)

    def fake_run_once(amplitude, resolution, rate, where, nranks, duration, tmax, *rest,
                      **options):
        raise Stop(duration, tmax)

    monkeypatch.setattr(diagnose_module, "run_once", fake_run_once)
    try:
        with pytest.raises(Stop) as asked:
            sim.surrogate_run(row(), {}, diagnose_module.GC_FAMILY, 6.9)
    finally:
        sim.pool.shutdown()
    duration, tmax = asked.value.args
    assert duration == SUMMARY_PULSE_S
    assert tmax == default_tmax(SUMMARY_PULSE_S, 13.48)
    assert sim.surrogate_root().name == f"surrogate-{diagnose_module.SUMMARY_PULSE_TAG}"


def test_summary_rows_and_waveform_tests_keep_their_runs_apart(simulator):
    summary = simulator.directory(row(), {"rate_gc_linear": 20.0})
    waveform = MeasuredTest("test1", "waveforms", 30.0, np.ones(3), np.ones(3), np.ones(3))
    assert summary.parent.name == "summary_1-pulse200us"
    assert simulator.directory(waveform, {}).parent.name == "test1"
