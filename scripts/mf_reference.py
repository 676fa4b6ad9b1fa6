#!/usr/bin/env python3
"""Independent reference for the Magic Formula pure longitudinal force F_x0.

A plain transcription of Pacejka, Tire and Vehicle Dynamics, 3rd ed. (2012), eqs. (4.E1)-(4.E18)
(MF-Tyre 6.1; MF 5.2 = the same without the pressure terms), written from the equations and
not from motomu's C++ (pure Python 3, standard library only). It evaluates F_x0, mu_x and K_xk
on a grid of (Fz, kappa, gamma, Vx, P) points and scaling factors for every .tir file in a
folder and writes a CSV that tests/tyre/test_tyre_mf.cpp compares with the C++ model.

Conventions (as in MF-Tyre / MFeval): LMUV = 0 so lambda*_mux = lambda'_mux = LMUX (A_mu = 1);
zeta_1 = 1; sgn(D_x) = +1 for D_x >= 0; sgn(kappa_x) = +1 for kappa_x >= 0; F_x0 changes sign
for V_x < 0; P = 0 means INFLPRES; no pressure terms for MF 5.2 (FITTYP 6 or 21, or a PAC2002
file without FITTYP); no clipping.

Usage: scripts/mf_reference.py
  reads every .tir in tests/data/tyres (the public TNO samples) and data/tyres (the motomu
  defaults) and writes tests/data/mf_reference.csv; the `file` column is the path relative to
  the repository root.
"""

import math
import os

EPS_X = 1e-6  # epsilon_x in (4.E16)
SCALES = ("LFZO", "LCX", "LMUX", "LEX", "LKX", "LHX", "LVX")


def read_tir(path):
    """Returns {KEY: float or str} of one .tir file ([UNITS] and tables skipped)."""
    values = {}
    section = None
    with open(path, "r", encoding="latin-1") as f:
        for raw in f:
            line = raw.strip()
            if not line or line[0] in "$!":
                continue
            if line.startswith("["):
                section = line[1:line.index("]")].strip().upper()
                continue
            if "=" not in line or section in ("UNITS", "SHAPE"):
                continue
            key, value = line.split("=", 1)
            key = key.strip().upper()
            value = value.strip()
            if value[0] in "'\"":
                values[key] = value[1:value.index(value[0], 1)]
            else:
                for c in "$!":
                    if c in value:
                        value = value[:value.index(c)]
                values[key] = float(value.strip())
    return values


def mf_version(v):
    if "FITTYP" in v:
        return {6: "5.2", 21: "5.2", 61: "6.1", 62: "6.2"}[int(v["FITTYP"])]
    if str(v.get("PROPERTY_FILE_FORMAT", "")).upper() == "PAC2002":
        return "5.2"
    raise ValueError("no FITTYP")


def fx0(v, scale, Fz, kappa, gamma, Vx, P):
    """(F_x0, mu_x, K_xk) per (4.E1)-(4.E18)."""
    def c(name):
        return v.get(name, 0.0)

    LFZO, LCX, LMUX, LEX, LKX, LHX, LVX = (scale[s] for s in SCALES)
    Fz0p = LFZO * v["FNOMIN"]                      # (4.E1)
    dfz = (Fz - Fz0p) / Fz0p                       # (4.E2a)
    if mf_version(v) == "5.2" or v.get("NOMPRES", 0.0) <= 0.0:
        dpi = 0.0
    else:
        p = P if P > 0 else v.get("INFLPRES", v["NOMPRES"])
        dpi = (p - v["NOMPRES"]) / v["NOMPRES"]    # (4.E2b)
    lmux_star = LMUX                               # (4.E7), LMUV = 0
    lmux_prime = lmux_star                         # (4.E8), A_mu = 1

    Cx = c("PCX1") * LCX                                                        # (4.E11)
    mux = ((c("PDX1") + c("PDX2") * dfz)
           * (1 + c("PPX3") * dpi + c("PPX4") * dpi ** 2)
           * (1 - c("PDX3") * gamma ** 2) * lmux_star)                         # (4.E13)
    Dx = mux * Fz                                                               # (4.E12)
    Kxk = (Fz * (c("PKX1") + c("PKX2") * dfz) * math.exp(c("PKX3") * dfz)
           * (1 + c("PPX1") * dpi + c("PPX2") * dpi ** 2) * LKX)                # (4.E15)
    Bx = Kxk / (Cx * Dx + EPS_X * (1.0 if Dx >= 0 else -1.0))                   # (4.E16)
    SHx = (c("PHX1") + c("PHX2") * dfz) * LHX                                   # (4.E17)
    SVx = Fz * (c("PVX1") + c("PVX2") * dfz) * LVX * lmux_prime                 # (4.E18)
    kx = kappa + SHx                                                            # (4.E10)
    Ex = ((c("PEX1") + c("PEX2") * dfz + c("PEX3") * dfz ** 2)
          * (1 - c("PEX4") * (1.0 if kx >= 0 else -1.0)) * LEX)                # (4.E14)
    Fx = Dx * math.sin(Cx * math.atan(Bx * kx - Ex * (Bx * kx - math.atan(Bx * kx)))) + SVx
    if Vx < 0:
        Fx = -Fx
    return Fx, mux, Kxk


KAPPAS = (-1.0, -0.4, -0.12, -0.03, -0.004, 0.0, 0.002, 0.04, 0.1, 0.25, 0.9)
UNIT = dict((s, 1.0) for s in SCALES)
SCALE_SETS = (
    dict(zip(SCALES, (0.9, 1.05, 0.6, 0.8, 1.2, 2.0, 1.5))),
    dict(zip(SCALES, (1.15, 0.97, 0.3, 1.3, 0.7, 0.5, 0.8))),
    dict(UNIT, LMUX=0.45),
)


def points(v):
    """(scale, Fz, kappa, gamma, Vx, P) of the grid for one tyre."""
    fn = v["FNOMIN"]
    for Fz in (0.0, 0.3 * fn, fn, 1.8 * fn):
        for kappa in KAPPAS:
            for gamma in (0.0, 0.12):
                for P in (0.0, 190000.0):
                    yield UNIT, Fz, kappa, gamma, 16.7, P
    for kappa in KAPPAS:
        yield UNIT, fn, kappa, 0.0, -5.0, 0.0
    for scale in SCALE_SETS:
        for Fz in (0.6 * fn, 1.4 * fn):
            for kappa in KAPPAS:
                yield scale, Fz, kappa, 0.05, 16.7, 0.0


def main():
    root = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
    out = os.path.join(root, "tests/data/mf_reference.csv")
    rows = ["file,Fz,kappa,gamma,Vx,P," + ",".join(SCALES) + ",Fx,mux,Kxk"]
    for folder in ("tests/data/tyres", "data/tyres"):
        for name in sorted(os.listdir(os.path.join(root, folder))):
            if not name.endswith(".tir"):
                continue
            rel = folder + "/" + name
            v = read_tir(os.path.join(root, rel))
            for scale, Fz, kappa, gamma, Vx, P in points(v):
                res = fx0(v, scale, Fz, kappa, gamma, Vx, P)
                cols = [Fz, kappa, gamma, Vx, P] + [scale[s] for s in SCALES] + list(res)
                rows.append(rel + "," + ",".join(repr(float(x)) for x in cols))
    with open(out, "w", encoding="ascii", newline="\n") as f:
        f.write("\n".join(rows) + "\n")
    print("wrote %d points to %s" % (len(rows) - 1, out))


if __name__ == "__main__":
    main()
