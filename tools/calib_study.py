#!/usr/bin/python3
"""Calibrator study: run the flight chain over scenarios x flight parameters, collect the figures.

Usage:
  tools/calib_study.py [--build DIR] [--out DIR] [--jobs N] [--timeout S] [--table FILE]
                       [--force] PLAN [PLAN ...]

PLAN is one run: CASE[:KEY=VALUE,KEY=VALUE...] with CASE a scenario of
config/scenarios/ (its stem, e.g. thesis-known) or CASE-nomp (its
multipath-free twin, same seeds: tools/scenario_tool.py twin), and KEY a
flight parameter as SECTION.KEY of config/params/default.toml
(calibration.hidden_units=20, lm.max_iterations=400, lm.rule=nielsen...).
A PLAN may also be a file name (@FILE) with one PLAN a line.
calibration.hidden_units is also written into a copy of the scenario's [flight]
table: the simulator sends that value to the flight module by telecommand at
the start of the run, which overrides the parameter file.

--offline RUN_DIR H:ITERS:SEED[:MAXFAIL] ...: retrain the network on RUN_DIR's
dump with a numpy LM (any H, not the flight code) and print the figures (JSON).

Each run goes into OUT/<tag> (tag = case and the overrides, readable):
  gpsatt-sim | gpsatt-fsw --dump-calibration OUT/<tag>/dump, gpsatt-tm, gpsatt-eval;
then this script adds OUT/<tag>/study.json with, besides report.json's figures:
  - the flight module's host CPU time (user + system, from wait4) and its
    training task timings (fsw.log), the training loss and validation loss;
  - the trained network (dump/weights.csv) applied here, with numpy, to the
    training set (dump/training_set.csv): RMS residual of the training and the
    validation samples, and of the identity, as angles;
  - the calibrated figures (misalignment, distortion, eq. 5.4/5.5) over the
    CALIBRATION phase: the final network applied to the phase's raw LOS
    (los.csv), against truth.csv (an independent reimplementation in numpy,
    checked against gpsatt-eval on the evaluation phase: "eval_check");
  - the attitude error over the evaluation phase: RMS, p50, and its mean
    rotation vector and the RMS about that mean (the unknown mode's constant
    part is the unobservable rotation).
A run whose study.json exists is not redone (unless --force). The table of
every run of the command line (markdown) goes to standard output and to
--table. Progress on standard error. Bounded: every process has --timeout.
Nothing here calls flight code: the network is re-evaluated from its weights.
"""
import argparse
import json
import math
import os
import re
import resource
import subprocess
import sys
import threading
import time
import tomllib
from concurrent.futures import ThreadPoolExecutor

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ARCMIN = 10800.0 / math.pi
LOCK = threading.Lock()


def log(msg):
    with LOCK:
        sys.stderr.write("calib_study: %s\n" % msg)
        sys.stderr.flush()


# ----------------------------------------------------------------- plans and files
def parse_plan(text):
    case, _, rest = text.partition(":")
    over = {}
    for item in filter(None, rest.split(",")):
        k, eq, v = item.partition("=")
        if not eq or "." not in k:
            raise SystemExit("calib_study: bad override '%s' in '%s'" % (item, text))
        over[k.strip()] = parse_value(v.strip())
    return case, over


def parse_value(v):
    for conv in (int, float):
        try:
            return conv(v)
        except ValueError:
            pass
    return v


def tag_of(case, over):
    if not over:
        return case
    short = {"calibration.hidden_units": "h", "lm.max_iterations": "it",
             "calibration.validation_stride": "vs", "lm.max_validation_fails": "vf",
             "lm.rule": "", "calibration.seed": "seed", "calibration.max_outer_iterations": "outer",
             "calibration.lm_iterations_per_frame": "ipf", "lm.mu_initial": "mu0",
             "calibration.outer_loss_tolerance": "oltol",
             "calibration.outer_attitude_tolerance_rad": "oatol"}
    parts = []
    for k in sorted(over):
        name = short.get(k, k.replace(".", "_"))
        parts.append("%s%s" % (name, over[k]))
    return case + "__" + "_".join(parts)


def toml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, list):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    raise ValueError(v)


def write_params(case_file, over, path):
    base = path + ".base"
    subprocess.run([sys.executable, os.path.join(ROOT, "tools/scenario_tool.py"), "params",
                    case_file, base], check=True, timeout=60)
    with open(base, "rb") as f:
        doc = tomllib.load(f)
    os.remove(base)
    for k, v in over.items():
        sec, key = k.split(".", 1)
        doc.setdefault(sec, {})[key] = v
    with open(path, "w") as f:
        f.write("# written by tools/calib_study.py\n")
        for sec, tab in doc.items():
            f.write("[%s]\n" % sec)
            for k, v in tab.items():
                f.write("%s = %s\n" % (k, toml_value(v)))
            f.write("\n")


# ----------------------------------------------------------------- geometry (numpy)
def stereo(u):
    return 2.0 * u[:, :2] / (1.0 + u[:, 2:3])


def inv_stereo(p):
    r2 = np.sum(p * p, axis=1, keepdims=True)
    return np.hstack([4.0 * p, 4.0 - r2]) / (4.0 + r2)


def angle(a, b):
    return np.arctan2(np.linalg.norm(np.cross(a, b), axis=1), np.sum(a * b, axis=1))


def mis_dist(u, uh):
    """Mean misalignment and mean distortion (method.md section 7), arc-minutes [x, y, z, total]."""
    du = uh - u
    c = np.cross(u, du)
    m = np.eye(3) - np.einsum("ni,nj->ij", u, u) / len(u)
    th = np.linalg.solve(m, c.mean(axis=0))
    r = c - (th[None, :] - u * (u @ th)[:, None])
    d = np.sqrt(np.mean(r * r, axis=0))
    f = lambda v: [float(x) for x in v * ARCMIN] + [float(np.linalg.norm(v) * ARCMIN)]
    return f(th), f(d)


class Net:
    def __init__(self, path):
        with open(path) as fh:
            head = fh.readline()
        m = re.search(r"2-(\d+)-2 .*input scale ([0-9.eE+-]+)", head)
        self.h = int(m.group(1))
        self.s = float(m.group(2))
        w = np.loadtxt(path, delimiter=",", skiprows=2)[:, 1]
        h = self.h
        self.w1 = w[:2 * h].reshape(h, 2)
        self.b1 = w[2 * h:3 * h]
        self.w2 = w[3 * h:5 * h].reshape(2, h)
        self.b2 = w[5 * h:5 * h + 2]

    def __call__(self, p):
        a = (p / self.s) @ self.w1.T + self.b1
        return p + np.tanh(a) @ self.w2.T + self.b2


def read_csv(path):
    with open(path) as f:
        names = f.readline().strip().split(",")
        rows = [ln.rstrip("\n").split(",") for ln in f if ln.strip()]
    return names, rows


def columns(path, want, numeric=True):
    names, rows = read_csv(path)
    idx = [names.index(w) for w in want]
    out = {}
    for w, i in zip(want, idx):
        col = [r[i] for r in rows]
        out[w] = np.array([float(x) if x != "" else np.nan for x in col]) if numeric else col
    return out


def quat_rotvec(qa, qb):
    """Rotation vector of q_a q_b^* (Hamilton, scalar first), rows."""
    w1, x1, y1, z1 = qa.T
    w2, x2, y2, z2 = qb.T
    x2, y2, z2 = -x2, -y2, -z2
    w = w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2
    x = w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2
    y = w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2
    z = w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2
    v = np.stack([x, y, z], axis=1)
    sgn = np.where(w < 0, -1.0, 1.0)
    v = v * sgn[:, None]
    w = np.abs(w)
    n = np.linalg.norm(v, axis=1)
    ang = 2.0 * np.arctan2(n, w)
    with np.errstate(invalid="ignore", divide="ignore"):
        axis = np.where(n[:, None] > 0, v / np.where(n > 0, n, 1.0)[:, None], 0.0)
    return axis * ang[:, None]


def analyse(d):
    """Extra figures from the run directory d (see the module docstring)."""
    out = {}
    dump = os.path.join(d, "dump")
    net = None
    if os.path.exists(os.path.join(dump, "weights.csv")):
        net = Net(os.path.join(dump, "weights.csv"))
        ts = np.loadtxt(os.path.join(dump, "training_set.csv"), delimiter=",", skiprows=1, ndmin=2)
        if len(ts):
            val = ts[:, 1] > 0.5
            pin, tgt = ts[:, 2:4], ts[:, 4:6]
            ut = inv_stereo(tgt)
            e_id = angle(inv_stereo(pin), ut) * ARCMIN
            e_net = angle(inv_stereo(net(pin)), ut) * ARCMIN
            rms = lambda x: float(np.sqrt(np.mean(x * x))) if len(x) else None
            out["trainset"] = {
                "samples": int(len(ts)), "validation": int(val.sum()),
                "identity_rms_arcmin": {"train": rms(e_id[~val]), "val": rms(e_id[val])},
                "net_rms_arcmin": {"train": rms(e_net[~val]), "val": rms(e_net[val])}}
    # truth <-> los join (both phases)
    tr = columns(os.path.join(d, "truth.csv"), ["t_s", "prn", "body_x", "body_y", "body_z",
                                                "qw", "qx", "qy", "qz"])
    ph = columns(os.path.join(d, "truth.csv"), ["phase"], numeric=False)["phase"]
    key = {}
    for i in range(len(tr["t_s"])):
        key[(round(tr["t_s"][i] * 1000.0), int(tr["prn"][i]))] = i
    lo = columns(os.path.join(d, "los.csv"), ["t_s", "prn", "raw_x", "raw_y", "raw_z", "cal_valid",
                                              "cal_x", "cal_y", "cal_z"])
    ti, li = [], []
    for j in range(len(lo["t_s"])):
        i = key.get((round(lo["t_s"][j] * 1000.0), int(lo["prn"][j])))
        if i is not None:
            ti.append(i)
            li.append(j)
    ti, li = np.array(ti), np.array(li)
    u = np.stack([tr["body_x"][ti], tr["body_y"][ti], tr["body_z"][ti]], axis=1)
    raw = np.stack([lo["raw_x"][li], lo["raw_y"][li], lo["raw_z"][li]], axis=1)
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    raw /= np.linalg.norm(raw, axis=1, keepdims=True)
    phase = np.array([ph[i] for i in ti])
    for name in ("cal", "eval"):
        sel = phase == name
        if sel.sum() < 10:
            continue
        r = {"los": int(sel.sum())}
        m0, d0 = mis_dist(u[sel], raw[sel])
        r["before"] = {"misalignment": m0, "distortion": d0,
                       "los_rms": float(np.sqrt(np.mean(angle(u[sel], raw[sel]) ** 2)) * ARCMIN)}
        if net is not None:
            cal = inv_stereo(net(stereo(raw[sel])))
            m1, d1 = mis_dist(u[sel], cal)
            r["after_final_net"] = {"misalignment": m1, "distortion": d1,
                                    "los_rms": float(np.sqrt(np.mean(angle(u[sel], cal) ** 2)) * ARCMIN)}
            if name == "eval":
                cv = lo["cal_valid"][li][sel] > 0.5
                if cv.any():
                    fc = np.stack([lo["cal_x"][li], lo["cal_y"][li], lo["cal_z"][li]], axis=1)[sel][cv]
                    fc /= np.linalg.norm(fc, axis=1, keepdims=True)
                    r["eval_check_max_diff_arcmin"] = float(np.max(angle(fc, cal[cv])) * ARCMIN)
        out["phase_" + name] = r
    # coverage: eval LOS distance to the nearest training input (stereo), error by distance bin
    if net is not None and "trainset" in out and (phase == "eval").sum() > 10:
        pin = np.loadtxt(os.path.join(dump, "training_set.csv"), delimiter=",", skiprows=1,
                         ndmin=2)[:, 2:4]
        sel = phase == "eval"
        pe = stereo(raw[sel])
        dmin = np.full(len(pe), np.inf)
        for k in range(0, len(pin), 500):
            blk = pin[k:k + 500]
            dd = np.sqrt(((pe[:, None, :] - blk[None, :, :]) ** 2).sum(axis=2)).min(axis=1)
            dmin = np.minimum(dmin, dd)
        cal = inv_stereo(net(pe))
        err = angle(u[sel], cal) * ARCMIN
        err0 = angle(u[sel], raw[sel]) * ARCMIN
        bins = [0.0, 0.01, 0.02, 0.05, 0.1, 10.0]
        cov = []
        for a, b in zip(bins[:-1], bins[1:]):
            s = (dmin >= a) & (dmin < b)
            if s.any():
                cov.append({"dist_lo": a, "dist_hi": b, "los": int(s.sum()),
                            "raw_rms": float(np.sqrt(np.mean(err0[s] ** 2))),
                            "cal_rms": float(np.sqrt(np.mean(err[s] ** 2)))})
        out["coverage_eval"] = cov
    # attitude error, evaluation phase
    at = columns(os.path.join(d, "attitude.csv"), ["t_s", "raw_valid", "raw_qw", "raw_qx", "raw_qy",
                                                   "raw_qz", "cal_valid", "cal_qw", "cal_qx",
                                                   "cal_qy", "cal_qz"])
    tq = {}
    for i in range(len(tr["t_s"])):
        tq.setdefault(round(tr["t_s"][i] * 1000.0), (i, ph[i]))
    for kind in ("raw", "cal"):
        rows, qt = [], []
        for j in range(len(at["t_s"])):
            hit = tq.get(round(at["t_s"][j] * 1000.0))
            if hit is None or hit[1] != "eval" or at[kind + "_valid"][j] < 0.5:
                continue
            rows.append([at[kind + "_q" + c][j] for c in "wxyz"])
            i = hit[0]
            qt.append([tr["qw"][i], tr["qx"][i], tr["qy"][i], tr["qz"][i]])
        if not rows:
            continue
        rv = quat_rotvec(np.array(rows), np.array(qt)) * ARCMIN
        a = np.linalg.norm(rv, axis=1)
        mean = rv.mean(axis=0)
        about = np.linalg.norm(rv - mean, axis=1)
        out["attitude_" + kind] = {
            "epochs": int(len(a)), "rms": float(np.sqrt(np.mean(a * a))),
            "p50": float(np.percentile(a, 50)), "mean_rotvec": [float(x) for x in mean],
            "mean_norm": float(np.linalg.norm(mean)),
            "rms_about_mean": float(np.sqrt(np.mean(about * about)))}
    return out


# ----------------------------------------------------------------- offline trainer (numpy)
def offline(d, hidden, iters, seed, val_stride_fails=None, mu0=0.01, scale=1.53465):
    """Retrain a 2-H-2 tanh correction network on d/dump/training_set.csv with a plain numpy
    Levenberg-Marquardt (trainlm's rule, dense Jacobian; not the flight code, any H), with or
    without the validation stop (val_stride_fails = max_fail or None), and evaluate the
    distortion of the calibration and evaluation phases against truth (as analyse())."""
    ts = np.loadtxt(os.path.join(d, "dump", "training_set.csv"), delimiter=",", skiprows=1, ndmin=2)
    val = ts[:, 1] > 0.5
    pin, tgt = ts[:, 2:4], ts[:, 4:6]
    rng = np.random.default_rng(seed)
    h = hidden
    beta = 0.7 * math.sqrt(h)
    dirs = rng.uniform(-1, 1, (h, 2))
    w1 = dirs / np.linalg.norm(dirs, axis=1, keepdims=True) * beta
    b1 = rng.uniform(-beta, beta, h)
    w = np.concatenate([w1.ravel(), b1, np.zeros(2 * h), np.zeros(2)])

    def fwd(w, p):
        W1 = w[:2 * h].reshape(h, 2)
        B1 = w[2 * h:3 * h]
        W2 = w[3 * h:5 * h].reshape(2, h)
        B2 = w[5 * h:5 * h + 2]
        x = p / scale
        t = np.tanh(x @ W1.T + B1)
        return p + t @ W2.T + B2, x, t, W2

    def res_jac(w, p, q):
        out, x, t, W2 = fwd(w, p)
        n = len(p)
        r = (out - q).reshape(-1)            # sample-major: r[2i + o]
        J = np.zeros((n, 2, 5 * h + 2))
        dt = 1.0 - t * t                      # n x h
        for o in range(2):
            g = dt * W2[o][None, :]          # n x h
            J[:, o, 0:2 * h:2] = g * x[:, 0:1]
            J[:, o, 1:2 * h:2] = g * x[:, 1:2]
            J[:, o, 2 * h:3 * h] = g
            J[:, o, 3 * h + o * h:3 * h + (o + 1) * h] = t
            J[:, o, 5 * h + o] = 1.0
        return r, J.reshape(2 * n, -1)

    tr = ~val if val_stride_fails is not None else np.ones(len(ts), bool)
    mse = lambda w, s: float(np.mean((fwd(w, pin[s])[0] - tgt[s]) ** 2))
    mu, best, best_v, fails, it = mu0, w.copy(), (mse(w, val) if val.any() else None), 0, 0
    r, J = res_jac(w, pin[tr], tgt[tr])
    loss = float(r @ r)
    t0 = time.time()
    while it < iters and mu < 1e10:
        A = J.T @ J
        gvec = J.T @ r
        ok = False
        while mu < 1e10:
            try:
                step = -np.linalg.solve(A + mu * np.eye(len(w)), gvec)
            except np.linalg.LinAlgError:
                mu *= 10
                continue
            wt = w + step
            rt = (fwd(wt, pin[tr])[0] - tgt[tr]).reshape(-1)
            lt = float(rt @ rt)
            if np.isfinite(lt) and lt < loss:
                ok = True
                break
            mu *= 10
        if not ok:
            break
        w, loss = wt, lt
        mu = max(mu * 0.1, 1e-20)
        it += 1
        r, J = res_jac(w, pin[tr], tgt[tr])
        if val_stride_fails is not None and val.any():
            v = mse(w, val)
            if v < best_v:
                best_v, best, fails = v, w.copy(), 0
            else:
                fails += 1
                if fails >= val_stride_fails:
                    break
        else:
            best = w
    cpu = time.time() - t0
    w = best
    out = {"hidden": h, "iters": it, "seed": seed, "val_stop": val_stride_fails, "wall_s": cpu,
           "train_rms_arcmin": None, "val_rms_arcmin": None}
    e = angle(inv_stereo(fwd(w, pin)[0]), inv_stereo(tgt)) * ARCMIN
    out["train_rms_arcmin"] = float(np.sqrt(np.mean(e[~val] ** 2)))
    out["val_rms_arcmin"] = float(np.sqrt(np.mean(e[val] ** 2))) if val.any() else None
    # phases against truth, as in analyse()
    tr_ = columns(os.path.join(d, "truth.csv"), ["t_s", "prn", "body_x", "body_y", "body_z"])
    ph = columns(os.path.join(d, "truth.csv"), ["phase"], numeric=False)["phase"]
    key = {(round(tr_["t_s"][i] * 1000.0), int(tr_["prn"][i])): i for i in range(len(tr_["t_s"]))}
    lo = columns(os.path.join(d, "los.csv"), ["t_s", "prn", "raw_x", "raw_y", "raw_z"])
    pairs = [(key.get((round(lo["t_s"][j] * 1000.0), int(lo["prn"][j]))), j)
             for j in range(len(lo["t_s"]))]
    pairs = [(i, j) for i, j in pairs if i is not None]
    ti = np.array([p[0] for p in pairs])
    li = np.array([p[1] for p in pairs])
    u = np.stack([tr_["body_x"][ti], tr_["body_y"][ti], tr_["body_z"][ti]], axis=1)
    raw = np.stack([lo["raw_x"][li], lo["raw_y"][li], lo["raw_z"][li]], axis=1)
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    raw /= np.linalg.norm(raw, axis=1, keepdims=True)
    phase = np.array([ph[i] for i in ti])
    for name in ("cal", "eval"):
        s = phase == name
        cal = inv_stereo(fwd(w, stereo(raw[s]))[0])
        m, dd = mis_dist(u[s], cal)
        out[name + "_distortion"] = dd[3]
        out[name + "_misalignment"] = m[3]
    return out


# ----------------------------------------------------------------- one run
def parse_fsw_log(path):
    r = {}
    try:
        text = open(path).read()
    except OSError:
        return r
    m = re.search(r"calibration (\w+), LM iterations (\d+) over (\d+) frames, outer iterations (\d+), "
                  r"loss ([-+0-9.eEnaif]+), validation ([-+0-9.eEnaif]+)", text)
    if m:
        r.update(mode=m.group(1), lm_iterations=int(m.group(2)), frames_training=int(m.group(3)),
                 outer=int(m.group(4)), loss=float(m.group(5)), validation_loss=float(m.group(6)))
    for m in re.finditer(r"gpsatt-fsw:\s+(\S+)\s+(\d+) /\s+(\d+)\s*$", text, re.M):
        r.setdefault("tasks_us", {})[m.group(1)] = [int(m.group(2)), int(m.group(3))]
    m = re.search(r"(\d+) frames in ([0-9.]+) s", text)
    if m:
        r["frames"] = int(m.group(1))
        r["wall_s"] = float(m.group(2))
    return r


def run_one(args, case, over):
    tag = tag_of(case, over)
    d = os.path.join(args.out, tag)
    sj = os.path.join(d, "study.json")
    if os.path.exists(sj) and not args.force:
        log("%s: done before" % tag)
        return json.load(open(sj))
    os.makedirs(d, exist_ok=True)
    base = case[:-5] if case.endswith("-nomp") else case
    scen = os.path.join(ROOT, "config/scenarios", base + ".toml")
    if case.endswith("-nomp"):
        twin = os.path.join(d, "twin.toml")
        subprocess.run([sys.executable, os.path.join(ROOT, "tools/scenario_tool.py"), "twin", scen,
                        case, twin], check=True, timeout=60)
        scen = twin
    hu = over.get("calibration.hidden_units")
    if hu is not None:
        # the simulator sends the scenario's [flight] hidden_units to the flight module by
        # telecommand at the start of the run (it overrides the parameter file): change it there
        text = open(scen).read()
        text, n = re.subn(r"(?m)^hidden_units\s*=.*$", "hidden_units = %d" % hu, text)
        if n == 0:
            text += "\n[flight]\nhidden_units = %d\n" % hu
        scen = os.path.join(d, "scenario-in.toml")
        with open(scen, "w") as f:
            f.write(text)
    params = os.path.join(d, "params.toml")
    write_params(scen, over, params)
    b = os.path.join(args.build, "bin")
    dump = os.path.join(d, "dump")
    os.makedirs(dump, exist_ok=True)
    log("%s: running" % tag)
    t0 = time.time()
    with open(os.path.join(d, "sim.log"), "w") as slog, open(os.path.join(d, "fsw.log"), "w") as flog:
        sim = subprocess.Popen([b + "/gpsatt-sim", "--scenario", scen, "--out", d, "--link", "fd:1"],
                               stdout=subprocess.PIPE, stderr=slog)
        fsw = subprocess.Popen([b + "/gpsatt-fsw", "--link", "fd:0", "--tm", d + "/tm.bin", "--params",
                                params, "--dump-calibration", dump], stdin=sim.stdout,
                               stderr=flog)
        sim.stdout.close()
        ru = None
        deadline = t0 + args.timeout
        while True:
            pid, status, ru = os.wait4(fsw.pid, os.WNOHANG)
            if pid:
                fsw.returncode = os.waitstatus_to_exitcode(status)
                break
            if time.time() > deadline:
                fsw.kill()
                sim.kill()
                log("%s: TIMEOUT" % tag)
                break
            time.sleep(0.2)
        sim.wait(timeout=60)
    res = {"tag": tag, "case": case, "overrides": over, "fsw_rc": fsw.returncode,
           "sim_rc": sim.returncode, "chain_wall_s": time.time() - t0}
    if ru is not None:
        res["fsw_cpu_s"] = ru.ru_utime + ru.ru_stime
    res["fsw"] = parse_fsw_log(os.path.join(d, "fsw.log"))
    if fsw.returncode == 0:
        subprocess.run([b + "/gpsatt-tm", d + "/tm.bin", "--out", d], stdout=subprocess.DEVNULL,
                       stderr=open(os.path.join(d, "tm.log"), "w"), timeout=args.timeout)
        subprocess.run([b + "/gpsatt-eval", "--run", d], stdout=subprocess.DEVNULL,
                       stderr=open(os.path.join(d, "eval.log"), "w"), timeout=args.timeout)
    rj = os.path.join(d, "report.json")
    if os.path.exists(rj):
        res["report"] = json.load(open(rj))
        try:
            res["study"] = analyse(d)
        except Exception as e:  # a study figure must not lose the run
            res["study_error"] = repr(e)
            log("%s: analysis failed: %r" % (tag, e))
    with open(sj, "w") as f:
        json.dump(res, f, indent=1)
    log("%s: %.0f s" % (tag, time.time() - t0))
    return res


# ----------------------------------------------------------------- the table
def g(x, *path):
    for p in path:
        if x is None:
            return None
        x = x[p] if isinstance(x, list) else x.get(p)
    return x


def f1(x, fmt="%.2f"):
    return "-" if x is None else fmt % x


def part(d, d0):
    if d is None or d0 is None:
        return None
    return math.sqrt(max(d * d - d0 * d0, 0.0))


def table(results, twins):
    """Markdown: one row per run. D, M: totals (arc-minutes) before -> after over the compared epochs;
    D0 the twin's raw distortion; mp removed = 1 - sqrt(Da^2 - D0^2) / sqrt(Db^2 - D0^2); attitude
    error RMS after, and about its mean rotation (the constant part, printed as |mean|), the twin's
    raw attitude RMS and the ratio; train / val: RMS angle of the final network on the training
    and held-out samples; cal-phase D: the final network's distortion over the calibration phase
    (the training data) against truth; CPU: the flight process (user + system)."""
    head = ("| run | D before -> after | D0 | mp part removed | M before -> after | att RMS after "
            "(about mean; \\|mean\\|) | twin att RMS | ratio (about mean) | att p50 raw -> cal | LM it "
            "| outer | frames | train / val RMS | cal-phase D after | loss / val loss | fsw CPU s |")
    lines = [head, "|" + " --- |" * (head.count("|") - 1 - 2)]
    for r in results:
        rep = r.get("report")
        st = r.get("study", {})
        fs = r.get("fsw", {})
        base = r["case"][:-5] if r["case"].endswith("-nomp") else r["case"]
        tw = twins.get(base)
        d_b = g(rep, "distortion_arcmin", "before", 3)
        d_a = g(rep, "distortion_arcmin", "after", 3)
        d0 = g(tw, "report", "distortion_arcmin", "before", 3) if tw else None
        pb, pa = part(d_b, d0), part(d_a, d0)
        rem = None if pb in (None, 0.0) or pa is None else 100.0 * (1.0 - pa / pb)
        att = st.get("attitude_cal")
        twatt = g(tw, "study", "attitude_raw", "rms") if tw else None
        ratio = "-" if not att or not twatt else "%.2f (%.2f)" % (att["rms"] / twatt,
                                                                  att["rms_about_mean"] / twatt)
        lines.append("| %s | %s -> %s | %s | %s | %s -> %s | %s | %s | %s | %s -> %s | %s | %s | %s | %s | %s | %s | %s |" % (
            r["tag"], f1(d_b), f1(d_a), f1(d0), f1(rem, "%.0f %%"),
            f1(g(rep, "misalignment_arcmin", "before", 3)), f1(g(rep, "misalignment_arcmin", "after", 3)),
            "-" if not att else "%.2f (%.2f; %.2f)" % (att["rms"], att["rms_about_mean"], att["mean_norm"]),
            f1(twatt), ratio, f1(g(rep, "attitude_error_arcmin", "before", "p50")),
            f1(g(rep, "attitude_error_arcmin", "after", "p50")),
            fs.get("lm_iterations", "-"), fs.get("outer", "-"), fs.get("frames_training", "-"),
            "-" if "trainset" not in st else "%s / %s" % (
                f1(g(st, "trainset", "net_rms_arcmin", "train")),
                f1(g(st, "trainset", "net_rms_arcmin", "val"))),
            f1(g(st, "phase_cal", "after_final_net", "distortion", 3)),
            "-" if "loss" not in fs else "%.2e / %.2e" % (fs["loss"], fs["validation_loss"]),
            f1(r.get("fsw_cpu_s"), "%.1f")))
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--build", default=os.path.join(ROOT, "build/h-study"))
    ap.add_argument("--out", default=os.path.join(ROOT, "out/study"))
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--timeout", type=float, default=600.0)
    ap.add_argument("--table", default=None)
    ap.add_argument("--force", action="store_true")
    ap.add_argument("--offline", default=None, metavar="RUN_DIR",
                    help="retrain offline (numpy) on RUN_DIR's dump; PLANS are H:ITERS:SEED[:MAXFAIL]")
    ap.add_argument("plans", nargs="+")
    args = ap.parse_args()
    if args.offline:
        for p in args.plans:
            f = p.split(":")
            o = offline(args.offline, int(f[0]), int(f[1]), int(f[2]),
                        int(f[3]) if len(f) > 3 and f[3] else None)
            log("offline %s: %s" % (p, json.dumps(o)))
            print(json.dumps(o))
        return
    plans = []
    for p in args.plans:
        if p.startswith("@"):
            plans += [ln.strip() for ln in open(p[1:]) if ln.strip() and not ln.startswith("#")]
        else:
            plans.append(p)
    parsed = [parse_plan(p) for p in plans]
    # the twins (default parameters) first: every run's removed share needs them
    bases = sorted({(c[:-5] if c.endswith("-nomp") else c) for c, _ in parsed})
    twin_plans = [(b + "-nomp", {}) for b in bases
                  if not tomllib.load(open(os.path.join(ROOT, "config/scenarios", b + ".toml"),
                                           "rb")).get("multipath", {}).get("enabled", True) is False]
    todo = [p for p in twin_plans if p not in parsed] + parsed
    with ThreadPoolExecutor(max_workers=max(1, args.jobs)) as ex:
        results = list(ex.map(lambda p: run_one(args, *p), todo))
    twins = {r["case"][:-5]: r for r in results if r["case"].endswith("-nomp") and not r["overrides"]}
    txt = table(results, twins)
    print(txt)
    if args.table:
        with open(args.table, "w") as f:
            f.write(txt + "\n")


if __name__ == "__main__":
    main()
