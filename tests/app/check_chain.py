#!/usr/bin/env python3
"""End-to-end checks of the uncalibrated flight chain against the simulator's
truth (issue 5's "must show"), from the run's CSVs only: the flight code's
math is not used.

usage: check_chain.py exact RUN_DIR
       check_chain.py crb RUN_DIR

exact: multipath and noise off. Every epoch with at least two usable LOS has
       a raw solution whose error is below 0.01 arc-second; every other epoch
       is flagged invalid; every raw LOS matches the truth's body LOS to 1e-9.
crb:   noise only. The per-axis RMS of the raw attitude error over the run is
       within 1.5x of the Cramer-Rao bound computed here from the same
       geometry (truth body LOS, the scenario's baselines) and phase noise.
Exit 0 pass, 1 fail, 2 bad input.
"""
import csv
import math
import sys
import tomllib

import numpy as np

ARCSEC = math.pi / (180.0 * 3600.0)
LAMBDA = 299792458.0 / 1575.42e6


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def quat_to_matrix(w, x, y, z):
    # A = R(q), Eigen's Quaterniond(w, x, y, z).toRotationMatrix()
    n = math.sqrt(w * w + x * x + y * y + z * z)
    w, x, y, z = w / n, x / n, y / n, z / n
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])


def small_rotation(a_hat, a_true):
    """Rotation vector (body frame) of A_hat A_true^T, and its angle."""
    d = a_hat @ a_true.T
    v = np.array([d[2, 1] - d[1, 2], d[0, 2] - d[2, 0], d[1, 0] - d[0, 1]]) / 2.0
    # atan2 keeps full precision at small angles (acos of the trace does not).
    angle = math.atan2(float(np.linalg.norm(v)), (np.trace(d) - 1.0) / 2.0)
    return v, angle


def load(run):
    truth = read_csv(f"{run}/truth.csv")
    att = read_csv(f"{run}/attitude.csv")
    los = read_csv(f"{run}/los.csv")
    with open(f"{run}/scenario.toml", "rb") as f:
        scen = tomllib.load(f)
    epochs = {}
    for r in truth:
        t = round(float(r["t_s"]), 3)
        e = epochs.setdefault(t, {"q": None, "los": {}})
        e["q"] = tuple(float(r[k]) for k in ("qw", "qx", "qy", "qz"))
        e["los"][int(r["prn"])] = np.array([float(r["body_x"]), float(r["body_y"]), float(r["body_z"])])
    return epochs, att, los, scen


def check_exact(run):
    epochs, att, los, _ = load(run)
    failures = 0
    worst_att = 0.0
    solved = flagged = 0
    for r in att:
        t = round(float(r["t_s"]), 3)
        if t not in epochs:
            print(f"attitude epoch {t} not in truth")
            failures += 1
            continue
        n_sv = int(r["n_sv"])
        if n_sv >= 2:
            if r["raw_valid"] != "1":
                print(f"t={t}: {n_sv} usable LOS but no raw solution")
                failures += 1
                continue
            solved += 1
            a_hat = quat_to_matrix(*(float(r[k]) for k in ("raw_qw", "raw_qx", "raw_qy", "raw_qz")))
            _, ang = small_rotation(a_hat, quat_to_matrix(*epochs[t]["q"]))
            worst_att = max(worst_att, ang)
            if ang > 0.01 * ARCSEC:
                print(f"t={t}: raw attitude error {ang / ARCSEC:.6f} arcsec > 0.01")
                failures += 1
        else:
            flagged += 1
            if r["raw_valid"] != "0":
                print(f"t={t}: {n_sv} LOS but a solution is claimed")
                failures += 1
    if len(att) != len(epochs):
        print(f"{len(att)} attitude rows for {len(epochs)} truth epochs")
        failures += 1
    worst_los = 0.0
    for r in los:
        t = round(float(r["t_s"]), 3)
        u = np.array([float(r["raw_x"]), float(r["raw_y"]), float(r["raw_z"])])
        truth = epochs.get(t, {"los": {}})["los"].get(int(r["prn"]))
        if truth is None:
            print(f"t={t} prn {r['prn']}: LOS not in truth")
            failures += 1
            continue
        worst_los = max(worst_los, float(np.linalg.norm(u - truth)))
    if worst_los > 1e-9:
        print(f"worst raw LOS error {worst_los:.3e} > 1e-9")
        failures += 1
    print(f"exact chain: {solved} epochs solved, {flagged} flagged, worst attitude error "
          f"{worst_att / ARCSEC:.3e} arcsec (limit 0.01), worst LOS error {worst_los:.3e} (limit 1e-9), "
          f"{len(los)} LOS rows")
    return 1 if failures else 0


def los_covariance(u, baselines, sigma_m):
    """Covariance of the body LOS error from white phase noise per antenna
    (single differences share the master's noise), for the 2-D least squares
    of eq. 3.9 followed by the unit-norm constraint."""
    h = np.array([[b[0], b[1]] for b in baselines])          # 3 x 2
    pinv = np.linalg.solve(h.T @ h, h.T)                      # 2 x 3
    cov_dr = sigma_m ** 2 * (np.eye(3) + np.ones((3, 3)))     # path differences, m^2
    cov_xy = pinv @ cov_dr @ pinv.T
    # u_z = sqrt(1 - x^2 - y^2): d u = J d(x, y)
    j = np.array([[1.0, 0.0], [0.0, 1.0], [-u[0] / u[2], -u[1] / u[2]]])
    return j @ cov_xy @ j.T


def check_crb(run):
    epochs, att, _, scen = load(run)
    baselines = scen["array"]["baselines_m"]
    sigma = float(scen["noise"]["phase_sigma_m"])
    errs = []
    bound = []
    for r in att:
        t = round(float(r["t_s"]), 3)
        if r["raw_valid"] != "1" or t not in epochs:
            continue
        a_true = quat_to_matrix(*epochs[t]["q"])
        a_hat = quat_to_matrix(*(float(r[k]) for k in ("raw_qw", "raw_qx", "raw_qy", "raw_qz")))
        v, _ = small_rotation(a_hat, a_true)
        # Fisher information of the attitude: du = -[u x] dtheta (body frame).
        info = np.zeros((3, 3))
        for u in epochs[t]["los"].values():
            if u[2] < math.sin(math.radians(15.0)):
                continue
            c = los_covariance(u, baselines, sigma)
            ux = np.array([[0, -u[2], u[1]], [u[2], 0, -u[0]], [-u[1], u[0], 0]])
            info += ux.T @ np.linalg.pinv(c, rcond=1e-12) @ ux
        if np.linalg.matrix_rank(info) < 3:
            continue
        errs.append(v)
        bound.append(np.diag(np.linalg.inv(info)))
    if len(errs) < 50:
        print(f"only {len(errs)} usable epochs")
        return 1
    rms = np.sqrt(np.mean(np.array(errs) ** 2, axis=0))
    crb = np.sqrt(np.mean(np.array(bound), axis=0))
    ratio = rms / crb
    print(f"noise-only chain over {len(errs)} epochs: per-axis RMS {rms / ARCSEC} arcsec, "
          f"Cramer-Rao {crb / ARCSEC} arcsec, ratio {ratio} (limit 1.5)")
    ok = all(0.5 < x <= 1.5 for x in ratio)
    return 0 if ok else 1


def main(argv):
    if len(argv) != 3 or argv[1] not in ("exact", "crb"):
        print(__doc__.strip(), file=sys.stderr)
        return 2
    return check_exact(argv[2]) if argv[1] == "exact" else check_crb(argv[2])


if __name__ == "__main__":
    sys.exit(main(sys.argv))
