#!/usr/bin/env python3
"""Prototype of a sign-constrained isotropic surface correction for fix peri/dg.

Per-bond micro-modulus factors f_b = c_ij / c >= f_min, symmetric (one unknown per bond), fitted
so that every point's bond-based stiffness tensor

    D_i = 1/2 sum_j c f_ij |xi| V_j w_ij  n n n n

is as close as possible (Frobenius norm) to the isotropic C (lambda = mu = 0.4 E, nu = 1/4),
with a Tikhonov term towards the bulk (f = 1):

    F(f) = sum_i |D_i - C|^2 / |C|^2 + alpha sum_b (a_b / |C|)^2 (f_b - 1)^2,   a_b = c |xi| V w / 2

solved by a Jacobi-preconditioned projected gradient (the preconditioner is the absolute row sum
of the Hessian, exact and cheap because <nnnn, mmmm> = (n.m)^4 >= 0, so every sweep decreases F
without a line search) with Nesterov momentum. Each sweep needs only the residual tensors of a
bond's two end points: deterministic, rank-independent with one forward communication of 15
values per point and sweep.

Usage: bench/proto_iso_corr.py [--alpha A] [--fmin F] [--sweeps N]
Prints the errors under the body-diagonal uniaxial strain (the 12^3 block of
test_dg_quadrature.py: 13^3 sites, m = 3, gauss 3), the bar modulus (its 30 x 6 x 6 bar, 31 x 7 x 7
sites, under the uniaxial-stress field) and the distribution of f. fix peri/dg correction
isotropic implements the alpha = 1e-3, f_min = 0.05, 200-sweep case (same figures).
"""

import argparse
import time

import numpy as np

E = 1.0
DX = 1.0
M = 3.0
DELTA = M * DX
LAM = 0.4 * E
C_BULK = 12.0 * E / (np.pi * DELTA**4)    # continuum micro-modulus (micro_modulus_3d)

# fully symmetric 4-tensor: 15 monomials n_x^p n_y^q n_z^r, p + q + r = 4, with multiplicities
EXPS = np.array([(p, q, 4 - p - q) for p in range(4, -1, -1) for q in range(4 - p, -1, -1)])
def _mult():
    from math import factorial
    return np.array([factorial(4) / (factorial(p) * factorial(q) * factorial(r))
                     for p, q, r in EXPS])


MULT = _mult()


def iso_tensor():
    """lambda (d_ab d_cd + d_ac d_bd + d_ad d_bc) in monomial components."""
    out = np.zeros(15)
    for k, (p, q, r) in enumerate(EXPS):
        if sorted((p, q, r)) == [0, 0, 4]:
            out[k] = 3 * LAM
        elif sorted((p, q, r)) == [0, 2, 2]:
            out[k] = LAM
    return out


C_ISO = iso_tensor()
C_NORM2 = np.sum(MULT * C_ISO**2)


def quartic(n):
    """n: (..., 3) unit vectors -> (..., 15) monomials."""
    return np.prod(n[..., None, :] ** EXPS[None, :, :], axis=-1) if n.ndim == 2 else \
        np.prod(n ** EXPS, axis=-1)


def gauss_weight(offsets, npts=3):
    t, wt = np.polynomial.legendre.leggauss(npts)
    wt = wt / 2
    g = np.stack(np.meshgrid(t, t, t, indexing="ij"), -1).reshape(-1, 3) * DX / 2
    gw = np.prod(np.stack(np.meshgrid(wt, wt, wt, indexing="ij"), -1).reshape(-1, 3), axis=1)
    p = offsets[:, None, :] * DX + g[None]
    inside = np.sum(p * p, axis=2) <= DELTA**2
    return inside.astype(float) @ gw


def lattice_offsets():
    reach = DELTA + np.sqrt(3) / 2 * DX
    e = int(np.floor(reach / DX)) + 1
    r = np.arange(-e, e + 1)
    o = np.stack(np.meshgrid(r, r, r, indexing="ij"), -1).reshape(-1, 3)
    o = o[np.any(o != 0, axis=1)]
    o = o[np.linalg.norm(o, axis=1) * DX <= reach]
    w = gauss_weight(o.astype(float))
    keep = w > 0
    return o[keep], w[keep]


class Body:
    def __init__(self, shape):
        self.shape = np.array(shape)
        idx = np.stack(np.meshgrid(*[np.arange(s) for s in shape], indexing="ij"), -1)
        self.pos = idx.reshape(-1, 3)
        self.npt = len(self.pos)
        offs, w = lattice_offsets()
        half = (offs[:, 0] > 0) | ((offs[:, 0] == 0) & ((offs[:, 1] > 0) |
                                                          ((offs[:, 1] == 0) & (offs[:, 2] > 0))))
        offs, w = offs[half], w[half]
        site = lambda p: (p[:, 0] * shape[1] + p[:, 1]) * shape[2] + p[:, 2]
        I, J, O = [], [], []
        for k, o in enumerate(offs):
            q = self.pos + o
            ok = np.all((q >= 0) & (q < self.shape), axis=1)
            I.append(np.nonzero(ok)[0])
            J.append(site(q[ok]))
            O.append(np.full(ok.sum(), k))
        self.i = np.concatenate(I)
        self.j = np.concatenate(J)
        o = offs[np.concatenate(O)].astype(float) * DX
        length = np.linalg.norm(o, axis=1)
        self.n = o / length[:, None]
        self.a = 0.5 * C_BULK * length * DX**3 * w[np.concatenate(O)]
        self.T = quartic(self.n)    # (nb, 15)
        self.nb = len(self.a)
        import scipy.sparse as sp
        rows = np.concatenate([self.i, self.j])
        cols = np.concatenate([np.arange(self.nb)] * 2)
        self.P = sp.csr_matrix((np.ones(2 * self.nb), (rows, cols)), shape=(self.npt, self.nb))

    def point_tensors(self, f):
        return self.P @ ((self.a * f)[:, None] * self.T)

    def depth(self):
        p, hi = self.pos, self.shape - 1
        return np.min(np.concatenate([p, hi - p], axis=1), axis=1)

    def nsurf(self):
        return np.sum((self.pos == 0) | (self.pos == self.shape - 1), axis=1)


def energy_factors(body):
    """The existing correction energy (Madenci-Oterkus), for comparison."""
    D = body.point_tensors(np.ones(body.nb))
    # uniaxial strain along k: W_PD = 1/2 D_kkkk, W_cl = 1/2 (lambda + 2 mu) = 1/2 * 3 lambda
    kidx = [int(np.nonzero((EXPS == 4 * np.eye(3, dtype=int)[k]).all(1))[0][0]) for k in range(3)]
    g = 3 * LAM / D[:, kidx]
    G = 0.5 * (g[body.i] + g[body.j])
    return 1.0 / np.sqrt(np.sum((body.n / G) ** 2, axis=1))


def iso_fit(body, alpha=1e-3, fmin=0.05, sweeps=2000, tol=1e-10, momentum=True, f0=None,
            verbose=False):
    a, T, i, j = body.a, body.T, body.i, body.j
    E_pt = body.point_tensors(np.ones(body.nb))    # sum a T per point
    rowsum = 2 * a * (np.sum(MULT * T * (E_pt[i] + E_pt[j]), axis=1)) / C_NORM2 \
        + 2 * alpha * a**2 / C_NORM2
    step = 1.0 / rowsum
    f = np.ones(body.nb) if f0 is None else f0.copy()
    y, tk = f.copy(), 1.0
    hist = []
    for s in range(sweeps):
        R = body.point_tensors(y) - C_ISO
        g = 2 * a * np.sum(MULT * T * (R[i] + R[j]), axis=1) / C_NORM2 \
            + 2 * alpha * a**2 / C_NORM2 * (y - 1)
        f_new = np.maximum(fmin, y - step * g)
        if momentum:
            tk1 = 0.5 * (1 + np.sqrt(1 + 4 * tk * tk))
            y = f_new + (tk - 1) / tk1 * (f_new - f)
            tk = tk1
        else:
            y = f_new
        change = np.max(np.abs(f_new - f))
        f = f_new
        if verbose and (s % 200 == 0 or s == sweeps - 1):
            Rf = body.point_tensors(f) - C_ISO
            obj = np.sum(MULT * Rf**2) / C_NORM2 + alpha * np.sum(a**2 * (f - 1) ** 2) / C_NORM2
            print(f"  sweep {s}: F = {obj:.6e}, max change {change:.2e}")
        hist.append(change)
        if change < tol:
            break
    return f, s + 1


def diag_errors(body, f):
    D = body.point_tensors(f)
    d = np.ones(3) / np.sqrt(3)
    w = 0.5 * D @ (MULT * quartic(d[None])[0]) / (0.6 * E)
    # W_PD = 1/2 D:dddd eps^2, W_cl = 0.6 E eps^2
    err = w - 1
    dep, ns = body.depth(), body.nsurf()
    classes = {"interior": dep >= 5, "face": (dep == 0) & (ns == 1), "edge": ns == 2,
               "corner": ns == 3}
    return {k: np.max(np.abs(err[v])) for k, v in classes.items()}


def bar_modulus(f, bar):
    D = bar.point_tensors(f)
    eps = np.diag([1.0, -0.25, -0.25])
    # 1/2 eps:D:eps with D fully symmetric: sum over monomials of mult * D * eps-monomial
    # (eps diagonal: eps_ab eps_cd D_abcd = sum_{a,c} e_a e_c D_aacc)
    e = np.diag(eps)
    W = np.zeros(bar.npt)
    for a_ in range(3):
        for c_ in range(3):
            p = np.zeros(3, int)
            p[a_] += 2
            p[c_] += 2
            k = int(np.nonzero((EXPS == p).all(1))[0][0])
            W += 0.5 * e[a_] * e[c_] * D[:, k]
    return 2 * W.mean() / E


def report(name, body, f, bar=None, fbar=None, extra=""):
    er = diag_errors(body, f)
    s = (f"{name:28s} interior {er['interior']:.2%}  face {er['face']:.2%}  edge {er['edge']:.2%}"
         f"  corner {er['corner']:.2%}  f in [{f.min():.3f}, {f.max():.3f}]")
    if bar is not None:
        s += f"  bar E/E0 {bar_modulus(fbar, bar):.4f}"
    print(s + extra)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--alpha", type=float, nargs="*", default=[1e-2, 1e-3])
    ap.add_argument("--fmin", type=float, nargs="*", default=[0.05])
    ap.add_argument("--sweeps", type=int, default=200)
    ap.add_argument("--verbose", action="store_true")
    args = ap.parse_args()
    block = Body((13, 13, 13))    # the deck's block: region 0..12, 13 sites per side
    bar = Body((31, 7, 7))    # block(30, 6, 6)
    print(f"block: {block.npt} points, {block.nb} bonds; bar: {bar.npt} points, {bar.nb} bonds")
    report("gauss 3", block, np.ones(block.nb), bar, np.ones(bar.nb))
    report("gauss 3 + energy", block, energy_factors(block), bar, energy_factors(bar))
    for fmin in args.fmin:
        for alpha in args.alpha:
            t0 = time.time()
            f, ns = iso_fit(block, alpha, fmin, args.sweeps, verbose=args.verbose)
            fb, nsb = iso_fit(bar, alpha, fmin, args.sweeps)
            t1 = time.time()
            q = np.percentile(f, [1, 5, 50, 95, 99])
            report(f"iso a={alpha:g} fmin={fmin:g}", block, f, bar, fb,
                   f"  sweeps {ns}/{nsb} ({t1 - t0:.1f}s); f pct 1/5/50/95/99 "
                   + "/".join(f"{v:.2f}" for v in q)
                   + f"; at fmin {np.mean(f <= fmin + 1e-12):.1%}")


if __name__ == "__main__":
    main()
