"""Ctrl-C and a killed CLI leave no LAMMPS behind (issue 17, item 12). LAMMPS is replaced by
a stand-in (PERI_SHPB_LMP) that notes its PID and sleeps, so that what is tested is the
process handling: Ctrl-C ends every run and exits 130 with one line; no run starts after
it; a CLI killed outright takes its runs with it (PR_SET_PDEATHSIG)."""

import os
import signal
import subprocess
import time
from pathlib import Path

import pytest

LAUNCHER = Path(__file__).resolve().parents[2] / "bin" / "peri-shpb"


@pytest.fixture
def fake_lmp(tmp_path):
    pids = tmp_path / "pids"
    script = tmp_path / "lmp"
    script.write_text(f"#!/bin/bash\necho $$ >> {pids}\nexec sleep 300\n")
    script.chmod(0o755)
    return script, pids


def alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    # a zombie is dead: its parent has not reaped it yet
    return Path(f"/proc/{pid}/stat").read_text().split()[2] != "Z"


def wait_for(condition, timeout=30.0):
    end = time.time() + timeout
    while time.time() < end:
        if condition():
            return True
        time.sleep(0.1)
    return False


def started(pids, n):
    return lambda: pids.exists() and len(pids.read_text().split()) >= n


def cli(tmp_path, script, *args):
    env = dict(os.environ, PERI_SHPB_LMP=str(script))
    return subprocess.Popen([str(LAUNCHER), *args], cwd=tmp_path, env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def test_ctrl_c_on_simulate_ends_the_run_with_one_line(tmp_path, fake_lmp):
    script, pids = fake_lmp
    proc = cli(tmp_path, script, "simulate", "--rate", "20", "--resolution", "quick", "--out",
               "sim")
    assert wait_for(started(pids, 1))
    child = int(pids.read_text().split()[0])
    assert alive(child)
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=30)
    assert proc.returncode == 130
    assert err.strip().splitlines() == ["peri-shpb: interrupted; ended 1 LAMMPS run(s)"], err
    assert wait_for(lambda: not alive(child), 10)


def test_ctrl_c_on_a_study_ends_every_run_and_starts_none(tmp_path, fake_lmp):
    script, pids = fake_lmp
    proc = cli(tmp_path, script, "study", "--resolution", "quick", "--rates", "13.48,24.47",
               "--jobs", "2", "--quiet", "--out", "study")
    assert wait_for(started(pids, 2))
    children = [int(p) for p in pids.read_text().split()]
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=30)
    assert proc.returncode == 130
    assert err.strip().splitlines() == ["peri-shpb: interrupted; ended 2 LAMMPS run(s)"], err
    assert wait_for(lambda: not any(alive(c) for c in children), 10)
    time.sleep(1.0)
    assert len(pids.read_text().split()) == 2            # no run started after Ctrl-C
    # the interrupted runs left no result.json for a resume to trust
    assert not list((tmp_path / "study").rglob("result.json"))


def test_sigterm_is_handled_like_ctrl_c(tmp_path, fake_lmp):
    script, pids = fake_lmp
    proc = cli(tmp_path, script, "simulate", "--rate", "20", "--resolution", "quick", "--out",
               "sim")
    assert wait_for(started(pids, 1))
    child = int(pids.read_text().split()[0])
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=30)
    assert proc.returncode == 128 + signal.SIGTERM
    assert err.strip().splitlines() == ["peri-shpb: stopped by SIGTERM; ended 1 LAMMPS run(s)"]
    assert wait_for(lambda: not alive(child), 10)


def test_a_killed_cli_takes_its_runs_with_it(tmp_path, fake_lmp):
    script, pids = fake_lmp
    proc = cli(tmp_path, script, "simulate", "--rate", "20", "--resolution", "quick", "--out",
               "sim")
    assert wait_for(started(pids, 1))
    child = int(pids.read_text().split()[0])
    proc.kill()                                  # SIGKILL: no handler runs
    proc.communicate(timeout=30)
    assert wait_for(lambda: not alive(child), 10), "the LAMMPS run outlived its parent"
