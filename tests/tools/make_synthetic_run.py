#!/usr/bin/python3
"""Write a synthetic run directory for the evaluation (docs/evaluation.md).

It stands in for the simulator and the flight module: truth.csv,
attitude.csv, los.csv, calibration.csv and scenario.toml with the exact
columns of docs/interfaces.md, from a fixed true attitude, GPS tracks
crossing the antenna's sky, and a known LOS distortion. It also writes
expected.json: the injected values and the figures recomputed here with
numpy, independently of gpsatt-eval, over the same sample.

Fields (--field):
  rigid   raw LOS = a 10' rotation about body x of the true LOS, calibrated
          LOS = a 2' rotation about y; raw attitude 20' off about z,
          calibrated 5' about x; no noise. Known answers.
  smooth  a smooth distortion field over the field of view plus noise
          (raw), a third of it (calibrated): pictures and numpy cross-checks.
  noise   the noise of "smooth" alone (the multipath-free twin).

Usage: make_synthetic_run.py OUT_DIR [--field rigid|smooth|noise] [--no-cal]
       [--name NAME] [--seed N]
"""
import argparse
import json
import math
import os

import numpy as np

ARCMIN = math.pi / 10800.0
STEP_S = 300.0
CAL_H = 24.0
EVAL_H = 12.0
MASK = math.radians(15.0)
LAMBDA = 0.190293672798
BASELINES = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 1.0, 0.0]])


def rot(v):
    """Rotation matrix of the rotation vector v (Rodrigues)."""
    a = float(np.linalg.norm(v))
    if a == 0.0:
        return np.eye(3)
    k = v / a
    kx = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return np.eye(3) + math.sin(a) * kx + (1.0 - math.cos(a)) * kx @ kx


def quat_to_mat(q):
    w, x, y, z = q
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def mat_to_quat(m):
    """Scalar-first unit quaternion of a rotation matrix (Shepperd)."""
    tr = np.trace(m)
    cands = [tr, m[0, 0], m[1, 1], m[2, 2]]
    i = int(np.argmax(cands))
    if i == 0:
        w = math.sqrt(1 + tr) / 2
        q = [w, (m[2, 1] - m[1, 2]) / (4 * w), (m[0, 2] - m[2, 0]) / (4 * w), (m[1, 0] - m[0, 1]) / (4 * w)]
    elif i == 1:
        x = math.sqrt(1 + 2 * m[0, 0] - tr) / 2
        q = [(m[2, 1] - m[1, 2]) / (4 * x), x, (m[0, 1] + m[1, 0]) / (4 * x), (m[0, 2] + m[2, 0]) / (4 * x)]
    elif i == 2:
        y = math.sqrt(1 + 2 * m[1, 1] - tr) / 2
        q = [(m[0, 2] - m[2, 0]) / (4 * y), (m[0, 1] + m[1, 0]) / (4 * y), y, (m[1, 2] + m[2, 1]) / (4 * y)]
    else:
        z = math.sqrt(1 + 2 * m[2, 2] - tr) / 2
        q = [(m[1, 0] - m[0, 1]) / (4 * z), (m[0, 2] + m[2, 0]) / (4 * z), (m[1, 2] + m[2, 1]) / (4 * z), z]
    q = np.array(q)
    return q if q[0] >= 0 else -q


def stereo(u):
    return 2.0 * u[:2] / (1.0 + u[2])


def field(u, scale):
    """A smooth rotation-vector field over the field of view (rad)."""
    x, y = stereo(u)
    return scale * ARCMIN * np.array([12.0 * math.sin(1.9 * x + 0.4) + 3.0,
                                      18.0 * math.cos(1.3 * y) * math.sin(0.8 * x + 0.2),
                                      10.0 * math.sin(1.1 * x * y + 0.5)])


def figures(ut, uh):
    """method.md section 7, recomputed here (numpy), arc-minutes."""
    ut = np.asarray(ut)
    uh = np.asarray(uh)
    du = uh - ut
    proj = np.eye(3)[None, :, :] - ut[:, :, None] * ut[:, None, :]
    m = proj.mean(axis=0)
    b = np.cross(ut, du).mean(axis=0)
    mis = np.linalg.solve(m, b)
    r = np.cross(ut, du) - proj @ mis
    dist = np.sqrt((r * r).mean(axis=0))
    err = np.degrees(np.arctan2(np.linalg.norm(np.cross(uh, ut), axis=1), (uh * ut).sum(axis=1))) * 60.0
    return mis / ARCMIN, dist / ARCMIN, err


def att_angle(q_hat, q_true):
    """Angle of A_hat A_true^T from the matrix (not the quaternion path of gpsatt-eval)."""
    e = quat_to_mat(q_hat) @ quat_to_mat(q_true).T
    s = 0.5 * math.sqrt((e[2, 1] - e[1, 2]) ** 2 + (e[0, 2] - e[2, 0]) ** 2 + (e[1, 0] - e[0, 1]) ** 2)
    c = 0.5 * (np.trace(e) - 1.0)
    return math.degrees(math.atan2(s, c)) * 60.0


def stats(v):
    v = np.asarray(v)
    return {"p50": float(np.percentile(v, 50)), "p80": float(np.percentile(v, 80)),
            "p95": float(np.percentile(v, 95)), "rms": float(math.sqrt((v * v).mean()))}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out")
    ap.add_argument("--field", choices=["rigid", "smooth", "noise"], default="smooth")
    ap.add_argument("--no-cal", action="store_true", help="no calibrated solution anywhere")
    ap.add_argument("--name", default="thesis-known")
    ap.add_argument("--seed", type=int, default=3)
    a = ap.parse_args()
    rng = np.random.default_rng(a.seed)
    os.makedirs(a.out, exist_ok=True)
    rigid = a.field == "rigid"

    q_true = np.array([0.9, 0.1, -0.3, 0.2])
    q_true /= np.linalg.norm(q_true)
    a_true = quat_to_mat(q_true)

    # 10 GPS tracks (about 3-5 visible at a time, as in the thesis): great
    # circles over the body-frame sky, one a PRN.
    tracks = []
    for prn in (2, 5, 7, 9, 13, 17, 20, 24, 26, 30):
        start = rng.normal(size=3)
        start /= np.linalg.norm(start)
        axis = np.cross(start, rng.normal(size=3))
        axis /= np.linalg.norm(axis)
        rate = 2 * math.pi / rng.uniform(6.0, 14.0) / 3600.0  # rad/s: a pass of a few hours
        tracks.append((prn, start, axis, rate))

    raw_rigid = np.array([10.0 * ARCMIN, 0.0, 0.0])
    cal_rigid = np.array([0.0, 2.0 * ARCMIN, 0.0])
    att_raw_off = np.array([0.0, 0.0, 20.0 * ARCMIN])
    att_cal_off = np.array([5.0 * ARCMIN, 0.0, 0.0])

    n_epochs = int(round((CAL_H + EVAL_H) * 3600.0 / STEP_S))
    n_cal = int(round(CAL_H * 3600.0 / STEP_S))
    truth, att, los = [], [], []
    cmp_true, cmp_raw, cmp_cal, cmp_att_raw, cmp_att_cal = [], [], [], [], []
    eval_epochs = calibrated_epochs = 0
    first_eval = True
    for k in range(n_epochs):
        t = k * STEP_S
        phase = "cal" if k < n_cal else "eval"
        vis = []
        for prn, start, axis, rate in tracks:
            u = rot(axis * rate * t) @ start
            if math.asin(max(-1.0, min(1.0, u[2]))) > MASK:
                vis.append((prn, u))
        vis = vis[:12]
        user = 7.0e6 * np.array([math.cos(t * 1.1e-3), math.sin(t * 1.1e-3), 0.0])
        for prn, u in vis:
            s = a_true.T @ u
            gps = user + 2.6e7 * s
            sd = BASELINES @ u / LAMBDA
            truth.append([t, phase, prn, *s, *u, *q_true, *sd, 0.0, 0.0, 0.0, *user, *gps])
        if not vis:
            continue
        # The flight side: every visible LOS is used; calibrated once "trained"
        # (the evaluation phase), except the first evaluation epoch.
        cal_ok = (phase == "eval") and not a.no_cal and not first_eval
        if phase == "eval":
            first_eval = False
            eval_epochs += 1
            calibrated_epochs += int(cal_ok)
        t_tm = t + (0.4e-3 if k % 2 else -0.3e-3)  # telemetry time tags jitter under the 1 ms tolerance
        raws, cals = [], []
        for prn, u in vis:
            if rigid:
                ur = rot(raw_rigid) @ u
                uc = rot(cal_rigid) @ u
            else:
                amp = 0.0 if a.field == "noise" else 1.0
                ur = rot(field(u, amp) + rng.normal(scale=1.5 * ARCMIN, size=3)) @ u
                uc = rot(field(u, 0.3 * amp) + rng.normal(scale=1.5 * ARCMIN, size=3)) @ u
            ur /= np.linalg.norm(ur)
            uc /= np.linalg.norm(uc)
            raws.append(ur)
            cals.append(uc)
            los.append([t_tm, prn, *ur, int(cal_ok), *(uc if cal_ok else (0.0, 0.0, 0.0))])
            if cal_ok or (a.no_cal and phase == "eval"):
                cmp_true.append(u)
                cmp_raw.append(ur)
                cmp_cal.append(uc)
        # One LOS row whose PRN the truth does not have: the join must drop it.
        if k == n_cal + 5:
            los.append([t_tm, 31, 0.0, 0.0, 1.0, int(cal_ok), 0.0, 0.0, 1.0])
        raw_ok = len(vis) >= 2
        if rigid:
            d_raw, d_cal = att_raw_off, att_cal_off
        else:
            d_raw = att_raw_off + rng.normal(scale=8.0 * ARCMIN, size=3)
            d_cal = att_cal_off + rng.normal(scale=3.0 * ARCMIN, size=3)
        q_raw = mat_to_quat(rot(d_raw) @ a_true)
        q_cal = mat_to_quat(rot(d_cal) @ a_true)
        cal_att = cal_ok and raw_ok
        att.append([t_tm, "CORRECT" if cal_ok else "COLLECT", len(vis), int(raw_ok),
                    *(q_raw if raw_ok else (1.0, 0.0, 0.0, 0.0)), int(cal_att),
                    *(q_cal if cal_att else (1.0, 0.0, 0.0, 0.0))])
        if phase == "eval" and raw_ok and (cal_att or a.no_cal):
            cmp_att_raw.append(att_angle(q_raw, q_true))
            cmp_att_cal.append(att_angle(q_cal, q_true))

    def write(name, header, rows):
        with open(os.path.join(a.out, name), "w") as f:
            f.write(header + "\n")
            for r in rows:
                f.write(",".join(x if isinstance(x, str) else
                                 (str(x) if isinstance(x, int) else "%.12g" % x) for x in r) + "\n")

    write("truth.csv", "t_s,phase,prn,ref_x,ref_y,ref_z,body_x,body_y,body_z,qw,qx,qy,qz,sd1_cyc,sd2_cyc,"
          "sd3_cyc,mp1_cyc,mp2_cyc,mp3_cyc,user_x,user_y,user_z,gps_x,gps_y,gps_z", truth)
    write("attitude.csv", "t_s,mode,n_sv,raw_valid,raw_qw,raw_qx,raw_qy,raw_qz,cal_valid,cal_qw,cal_qx,"
          "cal_qy,cal_qz", att)
    write("los.csv", "t_s,prn,raw_x,raw_y,raw_z,cal_valid,cal_x,cal_y,cal_z", los)
    if not a.no_cal:
        calib = []
        for i in range(6):
            calib.append([n_cal * STEP_S + i * STEP_S, "known", "TRAIN" if i < 5 else "CORRECT", n_cal,
                          1 + i // 3, 1 + i % 3, 10.0 / (1 + i), 0.01])
        write("calibration.csv", "t_s,mode,state,window_epochs,outer_iteration,lm_iteration,loss,mu", calib)
    with open(os.path.join(a.out, "scenario.toml"), "w") as f:
        f.write('[scenario]\nname = "%s"\nseed = %d\n\n[multipath]\nenabled = %s\n\n[noise]\nenabled = %s\n\n'
                '[flight]\ncalibration_mode = "known"\n' % (a.name, a.seed, "false" if a.field != "smooth" else "true",
                                                          "false" if rigid else "true"))

    mis_b, dis_b, err_b = figures(cmp_true, cmp_raw)
    exp = {"field": a.field, "evaluation_epochs": eval_epochs, "calibrated_epochs": calibrated_epochs,
           "compared_los": len(cmp_true), "compared_epochs": len(cmp_att_raw),
           "misalignment_before": list(mis_b) + [float(np.linalg.norm(mis_b))],
           "distortion_before": list(dis_b) + [float(np.linalg.norm(dis_b))],
           "los_error_before": stats(err_b), "attitude_error_before": stats(cmp_att_raw),
           "injected": {"raw_rotation_arcmin": list(raw_rigid / ARCMIN), "cal_rotation_arcmin":
                        list(cal_rigid / ARCMIN), "raw_attitude_offset_arcmin": list(att_raw_off / ARCMIN),
                        "cal_attitude_offset_arcmin": list(att_cal_off / ARCMIN)}}
    if not a.no_cal:
        mis_a, dis_a, err_a = figures(cmp_true, cmp_cal)
        exp.update({"misalignment_after": list(mis_a) + [float(np.linalg.norm(mis_a))],
                    "distortion_after": list(dis_a) + [float(np.linalg.norm(dis_a))],
                    "los_error_after": stats(err_a), "attitude_error_after": stats(cmp_att_cal)})
    with open(os.path.join(a.out, "expected.json"), "w") as f:
        json.dump(exp, f, indent=1, default=float)


if __name__ == "__main__":
    main()
