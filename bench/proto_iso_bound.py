#!/usr/bin/env python3
"""Per-point lower bound of the isotropic fit with nonnegative bond moduli: NNLS of one point's
stiffness tensor against the isotropic one with all of its bonds free (no sharing, no
regularisation), at a face, an edge and a corner point of the 12^3 block (m = 3, gauss 3)."""
import sys; sys.path.insert(0, __import__('os').path.dirname(__file__))
from proto_iso_corr import *
from scipy.optimize import nnls
b=Body((13,13,13)); ns=b.nsurf(); dep=b.depth()
sq=np.sqrt(MULT)
d=np.ones(3)/np.sqrt(3); dq=MULT*quartic(d[None])[0]
for name,pt in (("face",np.nonzero((dep==0)&(ns==1))[0][40]),("edge",np.nonzero(ns==2)[0][5]),("corner",np.nonzero(ns==3)[0][0])):
    sel=(b.i==pt)|(b.j==pt)
    A=(b.a[sel,None]*b.T[sel]*sq).T
    x,r=nnls(A,C_ISO*sq)
    D=(b.a[sel]*x)@b.T[sel]
    print(name, "per-point NNLS lower bound |D-C|/|C| =", f"{r/np.sqrt(C_NORM2):.3f}", "diag W err", f"{0.5*D@dq/0.6-1:+.3%}")
