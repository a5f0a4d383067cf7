#!/usr/bin/python3
"""The thesis's section 6.5 study: the calibration network's weights and biases
against the deliberate misalignment angle (docs/weights-study.md).

For each axis (x, y, z) and each angle, a known-attitude scenario with the
antenna frame turned by that angle about that body axis, multipath and noise
off (the misalign-<axis>-known cases of config/scenarios/, with the angle
varied), is flown through gpsatt-sim | gpsatt-fsw --dump-calibration into
OUT/<axis>/<angle>/, and the trained network's parameters (weights.csv,
layout of fsw/calib/mlp.hpp) are collected. Written:

  OUT/summary.csv            one row per axis, angle and parameter
  OUT/weights-<axis>.png     hidden layer (W1, b1) and output layer (W2, b2)
                             against the angle, one line per parameter
  OUT/weights-change.png     per layer, the mean |p(angle) - p(smallest angle)|
                             against the angle, the three axes
  OUT/slopes.csv             per axis and layer, the mean |d p / d angle|
and on standard output a short table: per axis, the mean absolute change per
degree of the hidden-layer parameters and of the output-layer parameters
(least-squares slope of each parameter over the angles with an active
network, then the mean of |slope| over the layer). Progress on standard error.

At angle 0 there is nothing to learn: the calibrator refuses the candidate
(its validation error cannot be below the identity's) and the dumped active
network is the identity, every parameter zero. Its output layer (zero) is the
right answer and is plotted; its hidden layer is no trained network's and is
not plotted (a gap), nor used in any slope.

Usage:
  weights_study.py [--bin DIR] [--out DIR] [--angles A,B,...] [--range MIN MAX N]
                   [--axes xyz] [--quick] [--eval-hours H] [--hidden N] [--keep-going]
Angles in arc-minutes, |angle| <= 120, at most 41 per axis. Exit 0 done,
1 a run failed, 2 bad arguments.
"""
import argparse
import csv
import math
import os
import subprocess
import sys
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
AXES = "xyz"
MAX_ANGLES = 41
MAX_ABS_ARCMIN = 120.0


def say(msg):
    print("weights_study: " + msg, file=sys.stderr, flush=True)


def angle_tag(a):
    """Directory name of an angle in arc-minutes: m20, 0, p7.5."""
    if a == 0:
        return "0"
    s = ("%g" % abs(a)).replace(".", "_")
    return ("p" if a > 0 else "m") + s


def scenario_text(axis, arcmin, hidden, eval_hours, seed):
    mis = [0.0, 0.0, 0.0]
    mis[AXES.index(axis)] = arcmin / 60.0
    return (
        "# Written by tools/weights_study.py: misalign-%s-known with %g arc-minutes.\n"
        "[scenario]\n"
        'name = "weights-%s-%s"\n'
        "seed = %d\n"
        "evaluation_hours = %r\n\n"
        "[attitude]\n"
        "misalignment_deg = [%r, %r, %r]\n\n"
        "[multipath]\nenabled = false\n\n"
        "[noise]\nenabled = false\n\n"
        "[flight]\n"
        'calibration_mode = "known"\n'
        "hidden_units = %d\n"
    ) % (axis, arcmin, axis, angle_tag(arcmin), seed, float(eval_hours),
         mis[0], mis[1], mis[2], hidden)


def read_weights(path):
    """The parameter vector of a weights.csv (index,value; '#' comment lines)."""
    idx, val = [], []
    with open(path) as f:
        rows = [ln for ln in f if not ln.startswith("#")]
    for r in csv.DictReader(rows):
        idx.append(int(r["index"]))
        val.append(float(r["value"]))
    if idx != list(range(len(idx))):
        raise ValueError("%s: indices are not 0..n-1" % path)
    return np.array(val)


def split_layers(p, hidden):
    """(W1 (H,2), b1 (H,), W2 (2,H), b2 (2,)) in the layout of fsw/calib/mlp.hpp."""
    h = hidden
    if p.size != 5 * h + 2:
        raise ValueError("%d parameters, expected 5*%d+2" % (p.size, h))
    return (p[0:2 * h].reshape(h, 2), p[2 * h:3 * h],
            p[3 * h:5 * h].reshape(2, h), p[5 * h:5 * h + 2])


def fly(bin_dir, scen, out_dir, params):
    """gpsatt-sim | gpsatt-fsw --dump-calibration out_dir; logs into out_dir."""
    sim_log = open(os.path.join(out_dir, "sim.log"), "w")
    fsw_log = open(os.path.join(out_dir, "fsw.log"), "w")
    with sim_log, fsw_log:
        sim = subprocess.Popen(
            [os.path.join(bin_dir, "gpsatt-sim"), "--scenario", scen, "--out", out_dir,
             "--link", "fd:1"], stdout=subprocess.PIPE, stderr=sim_log)
        fsw = subprocess.Popen(
            [os.path.join(bin_dir, "gpsatt-fsw"), "--link", "fd:0", "--tm",
             os.path.join(out_dir, "tm.bin"), "--params", params,
             "--dump-calibration", out_dir], stdin=sim.stdout, stdout=subprocess.DEVNULL,
            stderr=fsw_log)
        sim.stdout.close()
        fsw_rc = fsw.wait()
        sim_rc = sim.wait()
    return sim_rc, fsw_rc


def calibration_line(out_dir):
    """The flight module's closing 'calibration ...' line (mode, LM iterations, losses)."""
    try:
        with open(os.path.join(out_dir, "fsw.log")) as f:
            lines = [ln.strip() for ln in f if ln.startswith("gpsatt-fsw: calibration ")]
        return lines[-1][len("gpsatt-fsw: "):] if lines else ""
    except OSError:
        return ""


def run_case(args, axis, arcmin, k, n, tag=None):
    """One run; tag "init": a single LM step (lm.max_iterations = 1), whose hidden
    layer is still the initial one (see INIT_NOTE)."""
    d = os.path.join(args.out, axis, tag or angle_tag(arcmin))
    os.makedirs(d, exist_ok=True)
    text = scenario_text(axis, arcmin, args.hidden, args.eval_hours, args.seed)
    if tag == "init":
        text += "# one LM step: [lm] max_iterations = 1 in params.toml\n"
    scen = os.path.join(d, "input.toml")
    stamp = os.path.join(d, "done.toml")
    if args.reuse and os.path.exists(stamp) and os.path.exists(os.path.join(d, "weights.csv")):
        with open(stamp) as f:
            if f.read() == text:
                say("[%d/%d] axis %s, %+g arc-minutes: reusing %s" % (
                    k, n, axis, arcmin, os.path.relpath(d)))
                return read_result(args, d)
    for f in ("weights.csv", "training_set.csv", "tm.bin", "done.toml"):
        if os.path.exists(os.path.join(d, f)):
            os.remove(os.path.join(d, f))
    with open(scen, "w") as f:
        f.write(text)
    params = os.path.join(d, "params.toml")
    r = subprocess.run([sys.executable, os.path.join(ROOT, "tools", "scenario_tool.py"),
                        "params", scen, params])
    if r.returncode != 0:
        raise RuntimeError("scenario_tool.py params failed for %s" % scen)
    if tag == "init":
        with open(params, "a") as f:
            f.write("\n[lm]\nmax_iterations = 1\n")
    t0 = time.monotonic()
    say("[%d/%d] axis %s, %+g arc-minutes -> %s" % (k, n, axis, arcmin,
                                                   os.path.relpath(d)))
    sim_rc, fsw_rc = fly(args.bin, scen, d, params)
    if sim_rc != 0 or fsw_rc != 0:
        raise RuntimeError("run %s failed: gpsatt-sim exit %d, gpsatt-fsw exit %d (logs in %s)"
                           % (d, sim_rc, fsw_rc, d))
    p, active = read_result(args, d)
    with open(stamp, "w") as f:
        f.write(text)
    say("[%d/%d]   %.0f s; %s; %s" % (k, n, time.monotonic() - t0, calibration_line(d),
                                      "network active" if active else
                                      "identity (no network accepted)"))
    return p, active


def read_result(args, d):
    """The dumped active network of a run and whether it is a trained one."""
    p = read_weights(os.path.join(d, "weights.csv"))
    w1, b1, w2, b2 = split_layers(p, args.hidden)
    # The identity: every output weight and bias zero (fsw/calib/mlp.hpp).
    active = bool(np.any(w2 != 0.0) or np.any(b2 != 0.0))
    return p, active


def slope_per_degree(angles_arcmin, values):
    """Least-squares slope of each column of values (n_angles, n_params) per degree."""
    a = np.asarray(angles_arcmin, float) / 60.0
    a = a - a.mean()
    v = values - values.mean(axis=0)
    return (a @ v) / (a @ a)


def parse_args(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bin", default=os.path.join(ROOT, "build", "host-release", "bin"),
                    help="directory of gpsatt-sim and gpsatt-fsw")
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "weights-study"))
    ap.add_argument("--angles", help="comma-separated angles, arc-minutes")
    ap.add_argument("--range", nargs=3, metavar=("MIN", "MAX", "N"),
                    help="N evenly spaced angles MIN..MAX arc-minutes (default -20 20 9)")
    ap.add_argument("--axes", default=AXES)
    ap.add_argument("--quick", action="store_true", help="3 angles a axis: -20, 0, 20")
    ap.add_argument("--eval-hours", type=float, default=1.0,
                    help="hours flown after the 24 h window (training takes a few frames)")
    ap.add_argument("--hidden", type=int, default=40)
    ap.add_argument("--seed", type=int, default=1, help="the scenario's seed")
    ap.add_argument("--no-init", action="store_true",
                    help="skip the one-step run a axis that gives the initial hidden layer")
    ap.add_argument("--reuse", action="store_true",
                    help="keep a finished run whose scenario is unchanged (same binaries assumed)")
    ap.add_argument("--keep-going", action="store_true", help="skip a failed run")
    ap.add_argument("--check", action="store_true",
                    help="afterwards check the outputs (the CTest test): every PNG, summary.csv "
                         "complete, finite figures for every axis; exit 1 if not")
    a = ap.parse_args(argv)
    if a.angles and (a.range or a.quick):
        ap.error("--angles, --range and --quick are exclusive")
    if a.quick and a.range:
        ap.error("--range and --quick are exclusive")
    try:
        if a.angles:
            angles = [float(s) for s in a.angles.split(",") if s.strip()]
        elif a.quick:
            angles = [-20.0, 0.0, 20.0]
        else:
            lo, hi, n = (float(a.range[0]), float(a.range[1]), int(a.range[2])) if a.range \
                else (-20.0, 20.0, 9)
            if not 2 <= n <= MAX_ANGLES or not lo < hi:
                ap.error("--range needs MIN < MAX and 2 <= N <= %d" % MAX_ANGLES)
            angles = [round(float(x), 6) for x in np.linspace(lo, hi, n)]
    except ValueError as e:
        ap.error("bad angle: %s" % e)
    angles = sorted(set(0.0 if x == 0 else x for x in angles))
    if not 2 <= len(angles) <= MAX_ANGLES:
        ap.error("between 2 and %d distinct angles" % MAX_ANGLES)
    if any(not math.isfinite(x) or abs(x) > MAX_ABS_ARCMIN for x in angles):
        ap.error("angles must be finite and within +-%g arc-minutes" % MAX_ABS_ARCMIN)
    if not a.axes or any(c not in AXES for c in a.axes) or len(set(a.axes)) != len(a.axes):
        ap.error("--axes: letters out of xyz, each once")
    if not 1 <= a.hidden <= 40:
        ap.error("--hidden must be 1..40")
    if not 0.1 <= a.eval_hours <= 12.0:
        ap.error("--eval-hours must be 0.1..12")
    for prog in ("gpsatt-sim", "gpsatt-fsw"):
        if not os.access(os.path.join(a.bin, prog), os.X_OK):
            ap.error("no executable %s in %s (--bin)" % (prog, a.bin))
    a.angle_list = angles
    a.out = os.path.abspath(a.out)
    return a


LAYERS = (("W1", "hidden weight"), ("b1", "hidden bias"),
          ("W2", "output weight"), ("b2", "output bias"))


def param_name(hidden, i):
    h = hidden
    if i < 2 * h:
        return "W1[%d,%d]" % (i // 2, i % 2)
    if i < 3 * h:
        return "b1[%d]" % (i - 2 * h)
    if i < 5 * h:
        return "W2[%d,%d]" % ((i - 3 * h) // h, (i - 3 * h) % h)
    return "b2[%d]" % (i - 5 * h)


def plot_axis(path, axis, angles, params, active, hidden, init=None):
    """Figure 6.29-6.31 style: the four blocks against the angle. Where no network
    was accepted (angle 0) the output layer is the identity's zero and the hidden
    layer the initial one (init, hollow markers) or, without it, not plotted."""
    fig, axs = plt.subplots(2, 2, figsize=(12, 8.5), sharex=True)
    ang = np.asarray(angles)
    layers = [split_layers(p, hidden) for p in params]
    hidden_mask = np.array(active)
    cmap = plt.get_cmap("viridis")
    for ax, (key, label), blk in zip(axs.flat, LAYERS, range(4)):
        vals = np.array([np.ravel(layers[i][blk]) for i in range(len(angles))])
        sel = np.ones(len(angles), bool)
        if blk < 2 and init is not None:
            vals[~hidden_mask] = np.ravel(split_layers(init, hidden)[blk])
        elif blk < 2:
            sel = hidden_mask
        m = vals.shape[1]
        for c in range(m):
            col = cmap(c / max(m - 1, 1))
            ax.plot(ang[sel], vals[sel, c], "-", marker=".", ms=3, lw=0.8, color=col)
            if blk < 2 and init is not None and not hidden_mask.all():
                ax.plot(ang[~hidden_mask], vals[~hidden_mask, c], "o", ms=4, mfc="none",
                        mec=col, mew=0.7)
        ax.set_title("%s layer: %s (%s, %d lines)" % (
            "hidden" if blk < 2 else "output",
            "weights" if key[0] == "W" else "biases", key, m), fontsize=10)
        ax.set_ylabel("%s value (dimensionless)" % key)
        ax.grid(True, alpha=0.3)
        ax.axvline(0.0, color="grey", lw=0.6, ls=":")
        if blk >= 2:
            ax.set_xlabel("misalignment about body %s (arc-minutes)" % axis)
    # One legend explaining the colouring and the gaps.
    from matplotlib.lines import Line2D
    handles = [Line2D([], [], color=cmap(0.0), label="first parameter of the block"),
               Line2D([], [], color=cmap(1.0), label="last parameter of the block")]
    if not all(active):
        handles.append(Line2D([], [], color="grey", ls="none", marker="o", mfc="none",
                              label="0: no network accepted; hidden = initial layer"
                              if init is not None else "0: identity; hidden not plotted"))
    fig.legend(handles=handles, fontsize=8, loc="lower center", ncol=len(handles),
               title="one line per parameter, coloured by its index in the block",
               title_fontsize=8)
    fig.suptitle("2-%d-2 network after known-attitude calibration, misalignment about body %s "
                 "(multipath and noise off)" % (hidden, axis), fontsize=11)
    fig.tight_layout(rect=(0, 0.06, 1, 0.96))
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_change(path, results, refs, hidden):
    """Per layer, the mean |p(angle) - p_init| against the angle, the three axes."""
    fig, axs = plt.subplots(1, 2, figsize=(12, 4.8))
    colors = {"x": "tab:red", "y": "tab:green", "z": "tab:blue"}
    h = 3 * hidden
    hollow = False
    for axis, (angles, params, active) in results.items():
        ang = np.asarray(angles)
        P = np.array(params)
        act = np.array(active)
        ref = refs.get(axis)
        if ref is not None:
            axs[0].plot(ang[act], np.mean(np.abs(P[act, :h] - ref[:h]), axis=1), "o-",
                        color=colors[axis], label="about %s" % axis)
            # Where no network was accepted the hidden layer is the initial one.
            axs[0].plot(ang[~act], np.zeros(int((~act).sum())), "o", mfc="none",
                        color=colors[axis],
                        label=None if hollow else "no network accepted: the initial layer")
            hollow = hollow or not act.all()
        # The output layer starts at zero: |p| is its change from the start.
        axs[1].plot(ang, np.mean(np.abs(P[:, h:]), axis=1), "o-", color=colors[axis],
                    label="about %s" % axis)
    axs[0].set_title("hidden layer (W1, b1): mean |p - p_init| (p_init: %s)"
                     % ("the Nguyen-Widrow start" if refs else "unknown, --no-init"),
                     fontsize=10)
    axs[1].set_title("output layer (W2, b2): mean |p - p_init| = mean |p| (p_init = 0)",
                     fontsize=10)
    for ax in axs:
        ax.set_xlabel("misalignment angle (arc-minutes)")
        ax.set_ylabel("mean absolute change (dimensionless)")
        ax.grid(True, alpha=0.3)
        ax.axvline(0.0, color="grey", lw=0.6, ls=":")
        ax.set_ylim(0.0, ax.get_ylim()[1] * 1.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=8, loc="upper center", ncol=2)
    fig.suptitle("Change of the network's parameters from their initial values against the "
                 "misalignment angle", fontsize=11)
    fig.tight_layout(rect=(0, 0, 1, 0.93))
    fig.savefig(path, dpi=110)
    plt.close(fig)


def layer_figures(angles, params, active, ref, hidden):
    """Per layer (hidden, output): mean |slope| per degree, mean |p - p_init| / |angle|
    per degree, and mean |p|, over the angles with a trained network."""
    act = np.array(active, bool)
    A = np.array(angles)[act]
    P = np.array(params)[act]
    out = {}
    for name, sl in (("hidden", slice(0, 3 * hidden)), ("output", slice(3 * hidden, None))):
        slope = np.mean(np.abs(slope_per_degree(A, P[:, sl])))
        init = np.zeros(P[:, sl].shape[1]) if name == "output" else \
            (ref[sl] if ref is not None else None)
        if init is None:
            from_init = math.nan
        else:
            from_init = float(np.mean(np.abs(P[:, sl] - init) / (np.abs(A)[:, None] / 60.0)))
        out[name] = (slope, from_init, float(np.mean(np.abs(P[:, sl]))))
    return int(act.sum()), out


def main(argv):
    args = parse_args(argv)
    os.makedirs(args.out, exist_ok=True)
    init_angle = max(args.angle_list, key=abs)
    per_axis = len(args.angle_list) + (0 if args.no_init else 1)
    n = len(args.axes) * per_axis
    say("%d runs: axes %s, angles %s arc-minutes%s, %d hidden units, into %s" % (
        n, args.axes, ",".join("%g" % a for a in args.angle_list),
        "" if args.no_init else " (+1 one-step run for the initial hidden layer)",
        args.hidden, args.out))
    results = {}
    refs = {}
    failed = 0
    k = 0
    for axis in args.axes:
        angs, ps, acts = [], [], []
        todo = [(a, None) for a in args.angle_list]
        if not args.no_init:
            todo.insert(0, (init_angle, "init"))
        for a, tag in todo:
            k += 1
            try:
                p, act = run_case(args, axis, a, k, n, tag)
            except (RuntimeError, OSError, ValueError, KeyError) as e:
                say("error: %s" % e)
                failed += 1
                if not args.keep_going:
                    return 1
                continue
            if tag == "init":
                if act:
                    refs[axis] = p
                else:
                    say("axis %s: the one-step run was not accepted; no initial hidden "
                        "layer" % axis)
                continue
            angs.append(a)
            ps.append(p)
            acts.append(act)
        results[axis] = (angs, ps, acts)

    h = args.hidden
    if len(refs) > 1:
        first = next(iter(refs.values()))[:3 * h]
        same = all(np.array_equal(r[:3 * h], first) for r in refs.values())
        say("initial hidden layer identical on the %d axes (same seed): %s" % (
            len(refs), "yes" if same else "NO"))
    with open(os.path.join(args.out, "summary.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["axis", "angle_arcmin", "run", "active", "index", "name", "layer", "value"])
        for axis, (angs, ps, acts) in results.items():
            rows = list(zip(angs, ["study"] * len(angs), ps, acts))
            if axis in refs:
                rows.insert(0, (init_angle, "one_step", refs[axis], True))
            for a, kind, p, act in rows:
                for i, v in enumerate(p):
                    w.writerow([axis, "%g" % a, kind, int(act), i, param_name(h, i),
                                "hidden" if i < 3 * h else "output", "%.17g" % v])

    table = []
    for axis, (angs, ps, acts) in results.items():
        if sum(acts) < 2:
            say("axis %s: fewer than 2 angles with a trained network; no figures" % axis)
            continue
        used, fig = layer_figures(angs, ps, acts, refs.get(axis), h)
        table.append((axis, used, fig))
    with open(os.path.join(args.out, "slopes.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["axis", "angles_used", "layer", "mean_abs_slope_per_deg",
                    "mean_abs_change_from_init_per_deg", "mean_abs_value"])
        for axis, used, fig in table:
            for layer in ("hidden", "output"):
                w.writerow([axis, used, layer] + ["%.6g" % x for x in fig[layer]])

    for axis, (angs, ps, acts) in results.items():
        if ps:
            plot_axis(os.path.join(args.out, "weights-%s.png" % axis), axis, angs, ps, acts, h,
                      refs.get(axis))
    if results:
        plot_change(os.path.join(args.out, "weights-change.png"), results, refs, h)

    print("Per axis and layer, over the angles with a trained network (dimensionless "
          "parameters, per degree of misalignment):")
    print("  change = mean |p(angle) - p_init| / |angle|   (p_init: output 0, hidden %s)"
          % ("the initial layer (one-step runs)" if refs else "unknown: --no-init"))
    print("  slope  = mean |least-squares slope of p against the angle|")
    print("  drift  = hidden slope x 10 arc-minutes / hidden mean|p| (%), and the ratio of the "
          "two layers' slopes")
    print("  (the hidden change from p_init does not scale with the angle: docs/weights-study.md)")
    print("axis angles | hidden: change    slope     mean|p| | output: change    slope"
          "     mean|p| | drift %/10'  slope hid/out")
    for axis, used, fig in table:
        hs, hc, hm = fig["hidden"]
        os_, oc, om = fig["output"]
        drift = 100.0 * hs / 6.0 / hm if hm > 0 else math.nan
        ratio = hs / os_ if os_ > 0 else math.nan
        print("%-4s %6d | %14.4g %9.4g %9.4g | %14.4g %9.4g %9.4g | %11.3g  %13.3g" % (
            axis, used, hc, hs, hm, oc, os_, om, drift, ratio))
    if any(not all(v[2]) for v in results.values()):
        print("angle 0: no network accepted (nothing to learn), the identity; excluded")
    say("wrote %s (summary.csv, slopes.csv, weights-*.png)" % args.out)
    if args.check:
        problems = check_outputs(args, results, refs, table)
        for m in problems:
            say("check failed: " + m)
        if problems:
            return 1
        say("check: every output present and complete")
    return 1 if failed else 0


def check_outputs(args, results, refs, table):
    """What the CTest test asserts: the files exist and hold what was run."""
    bad = []
    h = args.hidden
    pngs = ["weights-%s.png" % a for a in args.axes] + ["weights-change.png"]
    for f in pngs:
        path = os.path.join(args.out, f)
        with open(path, "rb") if os.path.exists(path) else open(os.devnull, "rb") as fh:
            if fh.read(8) != b"\x89PNG\r\n\x1a\n":
                bad.append("%s missing or not a PNG" % f)
    try:
        with open(os.path.join(args.out, "summary.csv")) as f:
            rows = list(csv.DictReader(f))
    except OSError:
        rows = []
    per_axis = (len(args.angle_list) + (0 if args.no_init else 1)) * (5 * h + 2)
    for a in args.axes:
        n = sum(1 for r in rows if r["axis"] == a)
        if n != per_axis:
            bad.append("summary.csv: %d rows for axis %s, expected %d" % (n, a, per_axis))
        if not any(t[0] == a and all(math.isfinite(x) for k in ("hidden", "output")
                                     for x in t[2][k]) for t in table):
            bad.append("no finite figures for axis %s" % a)
        angs, _, acts = results.get(a, ([], [], []))
        for ang, act in zip(angs, acts):
            if act != (ang != 0):
                bad.append("axis %s, %g arc-minutes: network %s" % (
                    a, ang, "active at 0" if act else "not accepted"))
    if not args.no_init and len(refs) != len(args.axes):
        bad.append("one-step run missing for some axis")
    if len(refs) > 1 and not all(np.array_equal(r[:3 * h], next(iter(refs.values()))[:3 * h])
                                 for r in refs.values()):
        bad.append("the initial hidden layers differ between axes (not deterministic)")
    return bad


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
