#!/usr/bin/python3
"""A stand-in for the flight chain, for trying the evaluation on real simulator output.

Reads DIR/truth.csv (and DIR/scenario.toml's [array] baselines_m if present,
else the 1 m square array) and writes DIR/attitude.csv and DIR/los.csv with
the columns of docs/interfaces.md:
  raw: LOS by the coplanar least squares of method.md eq. 3.9 from sd*_cyc,
       15 deg mask, attitude by an SVD solution of Wahba's problem;
  cal (with --ideal-cal, evaluation phase only): the same from sd*_cyc minus
       mp*_cyc, i.e. a perfect multipath calibrator (only noise is left).
Not the flight code and not a test of it: a numpy sketch that lets the
evaluation and the plots run before the flight chain exists.

Usage: stand_in_flight.py DIR [--ideal-cal]
"""
import argparse
import csv
import math
import os
import re

import numpy as np

LAMBDA = 299792458.0 / 1575.42e6
MASK = math.radians(15.0)


def baselines(d):
    p = os.path.join(d, "scenario.toml")
    if os.path.isfile(p):
        m = re.search(r"baselines_m\s*=\s*(\[.*?\]\s*\])", open(p).read(), re.S)
        if m:
            return np.array(eval(m.group(1)), dtype=float)  # a TOML array of arrays is a Python literal
    return np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 1.0, 0.0]])


def los_from_sd(a, sd):
    """eq. 3.9 on a coplanar array: 2-D least squares, u_z from the unit norm."""
    dr = LAMBDA * sd
    xy, *_ = np.linalg.lstsq(a[:, :2], dr, rcond=None)
    r2 = float(xy @ xy)
    if r2 > 1.0:
        return None
    u = np.array([xy[0], xy[1], math.sqrt(1.0 - r2)])
    return u if math.asin(u[2]) >= MASK else None


def wahba(us, ss):
    b = sum(np.outer(u, s) for u, s in zip(us, ss))
    uu, _, vt = np.linalg.svd(b)
    d = np.sign(np.linalg.det(uu) * np.linalg.det(vt))
    return uu @ np.diag([1.0, 1.0, d]) @ vt


def quat(m):
    w = math.sqrt(max(0.0, 1.0 + np.trace(m))) / 2.0
    if w > 1e-3:
        return [w, (m[2, 1] - m[1, 2]) / (4 * w), (m[0, 2] - m[2, 0]) / (4 * w), (m[1, 0] - m[0, 1]) / (4 * w)]
    i = int(np.argmax(np.diag(m)))
    j, k = (i + 1) % 3, (i + 2) % 3
    v = [0.0, 0.0, 0.0]
    v[i] = math.sqrt(max(0.0, 1.0 + m[i, i] - m[j, j] - m[k, k])) / 2.0
    v[j] = (m[j, i] + m[i, j]) / (4 * v[i])
    v[k] = (m[k, i] + m[i, k]) / (4 * v[i])
    return [(m[k, j] - m[j, k]) / (4 * v[i])] + v


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dir")
    ap.add_argument("--ideal-cal", action="store_true")
    o = ap.parse_args()
    a = baselines(o.dir)
    epochs = {}
    with open(os.path.join(o.dir, "truth.csv")) as f:
        for r in csv.DictReader(f):
            epochs.setdefault(float(r["t_s"]), []).append(r)
    att, los = [], []
    for t in sorted(epochs):
        rows = epochs[t]
        cal_on = o.ideal_cal and rows[0]["phase"] == "eval"
        used = []
        for r in rows:
            sd = np.array([float(r["sd%d_cyc" % i]) for i in (1, 2, 3)])
            mp = np.array([float(r["mp%d_cyc" % i]) for i in (1, 2, 3)])
            s = np.array([float(r["ref_" + c]) for c in "xyz"])
            ur = los_from_sd(a, sd)
            if ur is None:
                continue
            uc = los_from_sd(a, sd - mp) if cal_on else None
            used.append((int(r["prn"]), s, ur, uc))
        for prn, s, ur, uc in used:
            los.append([t, prn, *ur, int(uc is not None), *(uc if uc is not None else (0.0, 0.0, 0.0))])
        raw_ok = len(used) >= 2
        qr = quat(wahba([u[2] for u in used], [u[1] for u in used])) if raw_ok else [1.0, 0.0, 0.0, 0.0]
        cal_ok = raw_ok and cal_on and all(u[3] is not None for u in used)
        qc = quat(wahba([u[3] for u in used], [u[1] for u in used])) if cal_ok else [1.0, 0.0, 0.0, 0.0]
        att.append([t, "STANDIN", len(used), int(raw_ok), *qr, int(cal_ok), *qc])

    def write(name, header, rows):
        with open(os.path.join(o.dir, name), "w") as f:
            f.write(header + "\n")
            for r in rows:
                f.write(",".join(x if isinstance(x, str) else (str(x) if isinstance(x, int) else "%.15g" % x)
                                 for x in r) + "\n")

    write("attitude.csv", "t_s,mode,n_sv,raw_valid,raw_qw,raw_qx,raw_qy,raw_qz,cal_valid,cal_qw,cal_qx,cal_qy,"
          "cal_qz", att)
    write("los.csv", "t_s,prn,raw_x,raw_y,raw_z,cal_valid,cal_x,cal_y,cal_z", los)


if __name__ == "__main__":
    main()
