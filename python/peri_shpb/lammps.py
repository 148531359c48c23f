"""Running LAMMPS decks (resources.lammps_executable, normally the checkout's bin/lmp), with
progress on long runs, and with every LAMMPS process ending when the command does.

Each run's standard output and error go to ``lammps.out`` in its directory as it runs (a
pipe read only at the end can fill and block LAMMPS). Each run is started in its own
session (process group), with the kernel told to send it SIGTERM should this process die
(prctl PR_SET_PDEATHSIG, Linux); on Ctrl-C, SIGTERM or SIGHUP, ``stop_all_runs`` ends every
run's process group (mpirun and its ranks with it) and no new run starts, so an
interrupted study leaves no LAMMPS writing into a run directory that a resume will use.
"""

from __future__ import annotations

import atexit
import ctypes
import ctypes.util
import os
import re
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

from .errors import PeriShpbError
from .resources import CHECKOUT, lammps_executable, potentials_dir

OUTPUT_FILE = "lammps.out"
PR_SET_PDEATHSIG = 1


class LammpsError(PeriShpbError):
    """LAMMPS stopped with an error."""


class RunsStopped(PeriShpbError):
    """A run was asked for after the command was interrupted."""


def __getattr__(name):
    # ROOT and LMP were module constants; they are looked up when asked for now, so that
    # importing the package needs neither decks nor LAMMPS
    if name == "ROOT":
        from .resources import data_root
        return data_root()
    if name == "LMP":
        return lammps_executable()
    raise AttributeError(name)


def environment():
    env = dict(os.environ)
    env.update(OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMPI_MCA_rmaps_base_oversubscribe="1", OMP_NUM_THREADS="1")
    # the material and bar files of the decks (bin/lmp sets this too; a plain lmp does not)
    try:
        potentials = str(potentials_dir())
    except PeriShpbError:
        potentials = None
    if potentials:
        env["LAMMPS_POTENTIALS"] = potentials + (
            os.pathsep + env["LAMMPS_POTENTIALS"] if env.get("LAMMPS_POTENTIALS") else "")
    return env


# --------------------------------------------------------------------------- the children

_lock = threading.Lock()
_running: set = set()
_stopping = threading.Event()
_libc = None
if sys.platform.startswith("linux"):
    try:
        _libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6", use_errno=True)
    except OSError:                                   # pragma: no cover
        _libc = None


def _die_with_parent():
    """preexec_fn: the child gets SIGTERM when its parent dies (Linux). Only a C call: code
    run between fork and exec must not take locks."""
    if _libc is not None:
        _libc.prctl(PR_SET_PDEATHSIG, signal.SIGTERM, 0, 0, 0)


def _kill_group(proc, sig):
    try:
        os.killpg(proc.pid, sig)
    except (ProcessLookupError, PermissionError):
        pass


def stop_all_runs(grace_s: float = 3.0) -> int:
    """End every running LAMMPS (its whole process group) and refuse new runs; returns how
    many were running."""
    _stopping.set()
    with _lock:
        procs = list(_running)
    for proc in procs:
        _kill_group(proc, signal.SIGTERM)
    deadline = time.time() + grace_s
    for proc in procs:
        try:
            proc.wait(timeout=max(0.0, deadline - time.time()))
        except subprocess.TimeoutExpired:
            _kill_group(proc, signal.SIGKILL)
    return len(procs)


def running_count() -> int:
    with _lock:
        return len(_running)


atexit.register(stop_all_runs, 1.0)


def _start(cmd, workdir: Path, output) -> subprocess.Popen:
    if _stopping.is_set():
        raise RunsStopped("interrupted: no new LAMMPS run is started")
    proc = subprocess.Popen(cmd, cwd=workdir, env=environment(), stdin=subprocess.DEVNULL,
                            stdout=output, stderr=subprocess.STDOUT, start_new_session=True,
                            preexec_fn=_die_with_parent if _libc is not None else None)
    with _lock:
        _running.add(proc)
    if _stopping.is_set():        # interrupted while it was starting
        _kill_group(proc, signal.SIGTERM)
    return proc


def run_deck(deck: Path, workdir: Path, variables: dict, nranks: int = 1, label: str = "",
             total_time: float | None = None, quiet: bool = False) -> tuple[str, float]:
    """Run `deck` in `workdir` with -var overrides; show progress as the specimen time
    advances towards `total_time` (from the log's thermo lines). Returns (log, wall seconds).
    LAMMPS's own output goes to workdir/lammps.out while it runs."""
    workdir = Path(workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    cmd = [str(lammps_executable()), "-in", str(deck), "-log", "log.lammps", "-screen", "none"]
    for key, value in variables.items():
        cmd += ["-var", key, str(value)]
    if nranks > 1:
        cmd = ["mpirun", "-np", str(nranks), *cmd]
    start = time.time()
    log = workdir / "log.lammps"
    if log.exists():
        log.unlink()
    output_path = workdir / OUTPUT_FILE
    with open(output_path, "w") as output:
        proc = _start(cmd, workdir, output)
        try:
            while proc.poll() is None:
                try:
                    proc.wait(timeout=0.5)
                except subprocess.TimeoutExpired:
                    pass
                if quiet or not log.exists() or not total_time:
                    continue
                times = re.findall(r"^\s+\d+\s+([0-9.eE+-]+)\s", log.read_text(errors="replace"),
                                   re.M)
                if times:
                    frac = min(float(times[-1]) / total_time, 1.0)
                    sys.stderr.write(f"\r  {label} specimen time {float(times[-1]) * 1e6:7.2f} µs "
                                     f"(at most {frac:5.1%} of {total_time * 1e6:.0f} µs), "
                                     f"{time.time() - start:5.0f} s")
                    sys.stderr.flush()
        finally:
            if proc.poll() is None:       # this thread was interrupted: the run goes too
                _kill_group(proc, signal.SIGTERM)
                proc.wait()
            with _lock:
                _running.discard(proc)
    if not quiet and total_time:
        sys.stderr.write("\n")
    text = log.read_text(errors="replace") if log.exists() else ""
    if proc.returncode != 0:
        if _stopping.is_set():
            raise RunsStopped(f"interrupted: the LAMMPS run in {workdir} was stopped")
        output_text = output_path.read_text(errors="replace")
        error = next((l for l in (output_text + text).splitlines() if l.startswith("ERROR")),
                     None)
        raise LammpsError(f"LAMMPS failed in {workdir}: {error or output_text[-500:]}")
    return text, time.time() - start


# --------------------------------------------------------------------------- signals


class Interrupted(KeyboardInterrupt):
    """Ctrl-C, SIGTERM or SIGHUP: the runs are stopped; `signal` is the one received."""

    def __init__(self, signum: int, stopped: int = 0):
        super().__init__(signal.Signals(signum).name)
        self.signum = signum
        self.stopped = stopped        # LAMMPS runs that were ended


def _on_signal(signum, frame):
    raise Interrupted(signum, stop_all_runs())


def install_signal_handlers():
    """Ctrl-C, SIGTERM and SIGHUP stop every run and raise Interrupted in the main thread
    (only there can Python take signals); a new command may start runs again. Returns the
    handlers they replace (restore_signal_handlers)."""
    _stopping.clear()
    if threading.current_thread() is not threading.main_thread():
        return {}
    previous = {sig: signal.getsignal(sig) for sig in (signal.SIGINT, signal.SIGTERM,
                                                       signal.SIGHUP)}
    for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP):
        signal.signal(sig, _on_signal)
    return previous


def restore_signal_handlers(previous: dict):
    for sig, handler in previous.items():
        signal.signal(sig, handler)


__all__ = ["CHECKOUT", "LammpsError", "RunsStopped", "Interrupted", "run_deck",
           "stop_all_runs", "install_signal_handlers", "restore_signal_handlers", "environment", "running_count"]
