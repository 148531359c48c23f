"""A Gaussian-process surrogate of the simulator for the summary rows of diagnose (issue 15).

A summary row asks one number of a model: the peak splitting stress at the row's strain
rate. Tuning every row's pulse to its rate for every evaluation of every candidate cost 2.3
LAMMPS runs per row and evaluation (Table 2 at the quick resolution: 346 runs, 35 min). Yet
the runs of one family of models lie on one smooth surface

    ln peak = f(ln rate, z)

with `rate` the strain rate the run reached, whatever its pulse, and z the family's
coordinate: ln G_c at the row's rate for the G_c laws (both laws and the baseline are one
family: a run is fixed by its G_c), the effect's search coordinate otherwise. Every run, on
its target rate or not, is a point of that surface. A Gaussian process over the points
(a linear trend, a smooth RBF part and white noise for the simulator's own scatter)
predicts every row's peak with a standard deviation; a run is made only where that
deviation exceeds the target, at the pulse a second process (ln pulse over the same
coordinates) predicts for the row's rate.

Nothing here knows LAMMPS: diagnose.Simulator makes the runs and feeds the points in.
"""

from __future__ import annotations

import math
import threading
import warnings
from dataclasses import dataclass

import numpy as np

# the largest standard deviation of a predicted ln(peak) that stands without a new run:
# about the scatter of runs of one model (1.44%, doc/peri_shpb_diagnose.rst), a quarter of
# Table 2's 7.6% noise
STD_TARGET = 0.02
# below this many points, or this many distinct values of z, the kernel keeps its prior
# hyperparameters; from then on they are fitted within bounds. An optimiser over a handful
# of points picks any length scale, and over points at one z it shrinks the trend that no
# point constrains along z: Table 2's first make run read the modulus at 1 637, 1 810 and
# 2 000 GPa off the runs at 1 810 alone as one misfit (722.2), with standard deviations
# under 2%
FIT_FROM = 6
FIT_FROM_DISTINCT_Z = 3
# prior hyperparameters, in ln units: slopes of order one (the trend), departures from the
# trend of 0.3, over length scales of one in ln rate and in z, and the measured scatter
TREND_VARIANCE = 1.0
SMOOTH_VARIANCE = 0.3 ** 2
LENGTH_SCALE = 1.0
NOISE_VARIANCE = 0.0144 ** 2
NOISE_BOUNDS = (0.004 ** 2, 0.05 ** 2)
# a read sees the points within this distance in z of its queries only: one stationary
# kernel over a whole family is a compromise between regimes (the baseline's weak disc,
# whose rate saturates, and discs 100 times tougher). Table 2's G_c family, every run left
# out in turn and predicted from the others (z > 6): all points, median error 3.4% against
# a median standard deviation of 1.7%; within 1.0, 1.7% against 1.3%
LOCAL_WINDOW = 1.0


@dataclass(frozen=True)
class Point:
    """One run: where it landed (ln rate, z) and what it gave (ln of a positive value)."""
    ln_rate: float
    z: float
    y: float


def kernel(fitted: bool = False):
    """Linear trend + RBF + white noise (sklearn), with the prior hyperparameters; `fitted`:
    free within bounds, else held."""
    from sklearn.gaussian_process.kernels import RBF, ConstantKernel, DotProduct, WhiteKernel

    fixed = "fixed"
    return (ConstantKernel(TREND_VARIANCE, (1e-2, 1e2) if fitted else fixed)
            * DotProduct(1.0, (1e-2, 1e2) if fitted else fixed)
            + ConstantKernel(SMOOTH_VARIANCE, (1e-4, 1.0) if fitted else fixed)
            * RBF([LENGTH_SCALE, LENGTH_SCALE], (0.2, 20.0) if fitted else fixed)
            + WhiteKernel(NOISE_VARIANCE, NOISE_BOUNDS if fitted else fixed))


class Surface:
    """A Gaussian process of y over (ln rate, z), refitted when points are added."""

    def __init__(self):
        self.points: list[Point] = []
        self._model = None
        self._centre = np.zeros(2)
        self._offset = 0.0

    def add(self, point: Point):
        if all(map(math.isfinite, (point.ln_rate, point.z, point.y))):
            self.points.append(point)
            self._model = None

    def __len__(self):
        return len(self.points)

    def _inputs(self, ln_rate, z):
        return np.column_stack([np.asarray(ln_rate, float), np.asarray(z, float)]) - \
            self._centre

    def model(self):
        """The fitted process (None without points)."""
        if self._model is None and self.points:
            from sklearn.gaussian_process import GaussianProcessRegressor

            x = np.array([[p.ln_rate, p.z] for p in self.points])
            y = np.array([p.y for p in self.points])
            self._centre = x.mean(axis=0)
            self._offset = float(y.mean())
            fitted = (len(self.points) >= FIT_FROM and
                      len({round(p.z, 6) for p in self.points}) >= FIT_FROM_DISTINCT_Z)
            gp = GaussianProcessRegressor(kernel(fitted=fitted), normalize_y=False,
                                          optimizer="fmin_l_bfgs_b" if fitted else None,
                                          n_restarts_optimizer=2 if fitted else 0,
                                          random_state=0)
            with warnings.catch_warnings():   # a bound reached is a fact, not a failure
                warnings.simplefilter("ignore")
                self._model = gp.fit(x - self._centre, y - self._offset)
        return self._model

    def predict(self, ln_rate, z) -> tuple[np.ndarray, np.ndarray]:
        """Mean and standard deviation of y (the noise-free surface) at each (ln rate, z);
        (NaN, inf) without points."""
        ln_rate, z = np.atleast_1d(ln_rate), np.atleast_1d(z)
        model = self.model()
        if model is None:
            return np.full(ln_rate.size, math.nan), np.full(ln_rate.size, math.inf)
        mean, total = model.predict(self._inputs(ln_rate, z), return_std=True)
        # the white kernel is the scatter of single runs, not the surface's uncertainty
        noise = model.kernel_.k2.noise_level
        std = np.sqrt(np.clip(total ** 2 - noise, 0.0, None))
        return mean + self._offset, std

    def local(self, z_low: float, z_high: float) -> "Surface":
        """The surface of the points with z in [z_low, z_high] (itself when that is all)."""
        inside = [p for p in self.points if z_low <= p.z <= z_high]
        if len(inside) == len(self.points):
            return self
        copy = Surface()
        copy.points = inside
        return copy

    def with_pending(self, pending: list[tuple[float, float]]) -> "Surface":
        """A copy that pretends the runs at `pending` (ln rate, z) gave the predicted mean:
        where their outcome will cut the uncertainty (kriging believer), so that runs made
        side by side go to different places."""
        copy = Surface()
        copy.points = list(self.points)
        if pending:
            lr, zz = np.array(pending).T
            mean, _ = self.predict(lr, zz)
            for a, b, m in zip(lr, zz, mean):
                if math.isfinite(m):
                    copy.points.append(Point(a, b, float(m)))
        return copy


def choose_runs(surface: Surface, queries: list[tuple[float, float]], batch: int,
                pending: list[tuple[float, float]] = (), target: float = STD_TARGET,
                exclude=()) -> list:
    """Indices of up to `batch` queries (ln rate, z) to run: the most uncertain first, then
    the most uncertain once the runs chosen (and `pending`, runs under way) are pretended
    done; only queries whose standard deviation exceeds `target`, none of `exclude`."""
    chosen = []
    view = surface.with_pending(list(pending))
    for _ in range(batch):
        lr, zz = np.array(queries).T
        _, std = view.predict(lr, zz)
        std[chosen + list(exclude)] = -1.0
        k = int(np.argmax(std))
        if not std[k] > target:
            break
        chosen.append(k)
        view = view.with_pending([queries[k]])
    return chosen


class FamilySurfaces:
    """For each family, the surface of ln peak and the law of ln pulse, over (ln rate, z);
    thread-safe. The pulse law of a family without runs is that of all runs so far with
    z ignored (every family is driven by the same bars), else `first_guess`."""

    def __init__(self, first_guess):
        self.first_guess = first_guess       # rate -> pulse amplitude (Pa)
        self.peaks: dict[str, Surface] = {}
        self.pulses: dict[str, Surface] = {}
        self.pooled = Surface()
        self.pending: dict[str, list] = {}
        self.lock = threading.RLock()
        self.released = threading.Condition(self.lock)
        self._local = {}

    def add(self, family: str, z: float, amplitude: float, rate: float, peak: float):
        """A run of `family` at z: its pulse (Pa), the strain rate and peak it reached."""
        if not (rate > 0 and peak > 0 and amplitude > 0):
            return
        lr = math.log(rate)
        with self.lock:
            self.peaks.setdefault(family, Surface()).add(Point(lr, z, math.log(peak)))
            # the pulse law is the departure from proportion (the rate grows about as the
            # pulse does), so that one run already predicts the others
            excess = math.log(amplitude) - lr
            self.pulses.setdefault(family, Surface()).add(Point(lr, z, excess))
            self.pooled.add(Point(lr, 0.0, excess))

    def surface(self, family: str, queries: list) -> Surface:
        """The family's surface over the points within LOCAL_WINDOW of the queries' z
        (fitted once per set of points)."""
        z = [q[1] for q in queries]
        full = self.peaks.get(family, Surface())
        key = (family, round(min(z), 9), round(max(z), 9), len(full))
        cached = self._local.get(key)
        if cached is None:
            cached = full.local(min(z) - LOCAL_WINDOW, max(z) + LOCAL_WINDOW)
            self._local = {k: v for k, v in self._local.items() if k[3] == len(full)
                           or k[0] != family}
            self._local[key] = cached
        return cached

    def predict(self, family: str, queries: list) -> tuple[np.ndarray, np.ndarray]:
        with self.lock:
            lr, zz = np.array(queries).T
            return self.surface(family, queries).predict(lr, zz)

    def pulse(self, family: str, rate: float, z: float) -> float:
        """The pulse amplitude (Pa) predicted to reach `rate` in `family` at z."""
        with self.lock:
            own = self.pulses.get(family)
            if own is not None and len(own):
                mean, _ = own.predict(math.log(rate), z)
            elif len(self.pooled):
                mean, _ = self.pooled.predict(math.log(rate), 0.0)
            else:
                return float(self.first_guess(rate))
        return float(rate * math.exp(mean[0]))

    def claim(self, family: str, queries: list, batch: int, exclude=()) -> list:
        """Indices of the queries to run now (choose_runs; none of `exclude`), marked
        pending until release()."""
        with self.lock:
            surface = self.surface(family, queries)
            pending = self.pending.setdefault(family, [])
            if not len(surface):
                # nothing known: the middle query first, alone, so that the others start
                # from its pulse
                order = [k for k in np.argsort([q[0] for q in queries]) if k not in exclude]
                chosen = [int(order[len(order) // 2])] if order and not pending else []
            else:
                chosen = choose_runs(surface, queries, batch, pending, exclude=exclude)
            pending.extend(queries[k] for k in chosen)
            return chosen

    def release(self, family: str, query):
        with self.lock:
            pending = self.pending.get(family, [])
            if query in pending:
                pending.remove(query)
            self.released.notify_all()

    def wait(self, timeout: float = 5.0):
        """Until some pending run is released (or `timeout` s)."""
        with self.lock:
            self.released.wait(timeout)
