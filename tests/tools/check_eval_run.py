#!/usr/bin/python3
"""End-to-end test of the evaluation (CTest eval_end_to_end).

Generates synthetic runs (make_synthetic_run.py), runs gpsatt-eval and
tools/plots.py on them and checks report.json against the injected values
and against expected.json (the figures recomputed with numpy by the
generator); checks the bad-input messages and the suite summary.

Usage: check_eval_run.py --eval BIN --plots plots.py --summary suite_summary.py --work DIR
"""
import argparse
import json
import math
import os
import re
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
PY = "/usr/bin/python3"
FAILS = []


def check(cond, what):
    if not cond:
        FAILS.append(what)
        print("FAIL: " + what, file=sys.stderr)


def near(a, b, tol, what):
    ok = a is not None and b is not None and abs(a - b) <= tol
    check(ok, "%s: %r vs %r (tol %g)" % (what, a, b, tol))


def run(cmd):
    try:
        return subprocess.run(cmd, capture_output=True, text=True)
    except OSError as e:  # a program not built: a failed check, not a traceback
        return subprocess.CompletedProcess(cmd, 127, "", "cannot run %s: %s" % (cmd[0], e))


def gen(d, *args):
    shutil.rmtree(d, ignore_errors=True)
    r = run([PY, os.path.join(HERE, "make_synthetic_run.py"), d] + list(args))
    check(r.returncode == 0, "generator %s: %s" % (d, r.stderr))


def evaluate(ev, d):
    r = run([ev, "--run", d])
    check(r.returncode == 0, "gpsatt-eval %s exit %d: %s" % (d, r.returncode, r.stderr))
    if r.returncode != 0:
        print("%d check(s) failed" % len(FAILS), file=sys.stderr)
        sys.exit(1)
    with open(os.path.join(d, "report.json")) as f:
        return json.load(f)


def against_expected(rep, d, tol=1e-6):
    with open(os.path.join(d, "expected.json")) as f:
        exp = json.load(f)
    check(rep["evaluation_epochs"] == exp["evaluation_epochs"], "evaluation_epochs")
    check(rep["calibrated_epochs"] == exp["calibrated_epochs"], "calibrated_epochs")
    check(rep["compared_los"] == exp["compared_los"], "compared_los %d vs %d" % (rep["compared_los"],
                                                                                 exp["compared_los"]))
    check(rep["compared_epochs"] == exp["compared_epochs"], "compared_epochs")
    sides = ["before"] + (["after"] if "misalignment_after" in exp else [])
    for side in sides:
        for i in range(4):
            near(rep["misalignment_arcmin"][side][i], exp["misalignment_" + side][i], tol, "%s mis %s %d" % (d, side, i))
            near(rep["distortion_arcmin"][side][i], exp["distortion_" + side][i], tol, "%s dist %s %d" % (d, side, i))
        for k in ("p50", "p80", "p95", "rms"):
            near(rep["los_error_arcmin"][side][k], exp["los_error_" + side][k], tol, "%s los %s %s" % (d, side, k))
            near(rep["attitude_error_arcmin"][side][k], exp["attitude_error_" + side][k], tol,
                 "%s att %s %s" % (d, side, k))


def plots(pl, d, calibrated):
    r = run([PY, pl, d])
    check(r.returncode == 0, "plots.py %s exit %d: %s" % (d, r.returncode, r.stderr))
    for name in ("los_distortion_map", "deformation_arrows", "sky_plot", "los_error_cdf", "attitude_error_cdf",
                 "attitude_error_by_nsv", "attitude_error_time"):
        p = os.path.join(d, "figures", name + ".png")
        ok = os.path.isfile(p) and os.path.getsize(p) > 10000
        if ok:
            with open(p, "rb") as f:
                ok = f.read(8) == b"\x89PNG\r\n\x1a\n"
        check(ok, "%s is a PNG of some size" % p)


def bad_input(ev, src, work):
    cases = []
    d = os.path.join(work, "bad_column")
    shutil.rmtree(d, ignore_errors=True)
    shutil.copytree(src, d)
    p = os.path.join(d, "los.csv")
    with open(p) as f:
        lines = f.read().split("\n")
    lines[0] = lines[0].replace(",prn,", ",PRN,")
    with open(p, "w") as f:
        f.write("\n".join(lines))
    cases.append((d, re.escape(p) + r":1: missing column 'prn'"))
    d = os.path.join(work, "bad_number")
    shutil.rmtree(d, ignore_errors=True)
    shutil.copytree(src, d)
    p = os.path.join(d, "los.csv")
    with open(p) as f:
        lines = f.read().split("\n")
    fields = lines[7].split(",")
    fields[2] = "0.1x"
    lines[7] = ",".join(fields)
    with open(p, "w") as f:
        f.write("\n".join(lines))
    cases.append((d, re.escape(p) + r":8: column 'raw_x': bad number '0\.1x'"))
    d = os.path.join(work, "missing_file")
    shutil.rmtree(d, ignore_errors=True)
    shutil.copytree(src, d)
    os.remove(os.path.join(d, "attitude.csv"))
    cases.append((d, re.escape(os.path.join(d, "attitude.csv")) + r":0: cannot open"))
    for d, pattern in cases:
        os.remove(os.path.join(d, "report.json"))
        r = run([ev, "--run", d])
        lines = [x for x in r.stderr.split("\n") if x]
        check(r.returncode == 2, "%s: exit 2, got %d" % (d, r.returncode))
        check(len(lines) == 1 and re.match(pattern, lines[0]) is not None,
              "%s: one line matching %s, got %r" % (d, pattern, r.stderr))
        check(not os.path.exists(os.path.join(d, "report.json")), "%s: no report on bad input" % d)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--eval", required=True)
    ap.add_argument("--plots", required=True)
    ap.add_argument("--summary", required=True)
    ap.add_argument("--work", required=True)
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    w = a.work

    # 1. Known answers: a rigid 10' rotation about x (raw), 2' about y (calibrated).
    d = os.path.join(w, "misalign-x-known")
    gen(d, "--field", "rigid", "--name", "misalign-x-known")
    rep = evaluate(a.eval, d)
    tol = 0.5 * (10.0 * math.pi / 10800.0) ** 2 * 10800.0 / math.pi  # second order: theta^2 / 2
    for i, v in enumerate((10.0, 0.0, 0.0)):
        near(rep["misalignment_arcmin"]["before"][i], v, tol, "rigid misalignment before %d" % i)
        near(rep["distortion_arcmin"]["before"][i], 0.0, tol, "rigid distortion before %d" % i)
    for i, v in enumerate((0.0, 2.0, 0.0)):
        near(rep["misalignment_arcmin"]["after"][i], v, tol, "rigid misalignment after %d" % i)
    near(rep["attitude_error_arcmin"]["before"]["p50"], 20.0, 1e-6, "attitude offset 20'")
    near(rep["attitude_error_arcmin"]["after"]["p95"], 5.0, 1e-6, "attitude offset 5'")
    check(rep["join"]["los_unmatched"] == 1, "the LOS row with an unknown PRN is dropped")
    check((rep.get("thesis") or {}).get("case") == "misalign-x-known", "thesis case from the scenario name")
    against_expected(rep, d)
    plots(a.plots, d, True)

    # 2. A smooth distortion field with noise: numpy cross-check and the plots.
    d = os.path.join(w, "thesis-known")
    gen(d, "--field", "smooth", "--name", "thesis-known")
    rep = evaluate(a.eval, d)
    against_expected(rep, d)
    check(rep["distortion_arcmin"]["after"][3] < rep["distortion_arcmin"]["before"][3], "after < before")
    with open(os.path.join(d, "report.md")) as f:
        md = f.read()
    check("| **total** | 27.237 | 10.842 | 0.398 |" in md, "report.md has the thesis's distortion totals and ratio")
    plots(a.plots, d, True)
    twin = os.path.join(w, "thesis-known-nomp")
    gen(twin, "--field", "noise", "--name", "thesis-known-nomp")
    twin_rep = evaluate(a.eval, twin)

    # 3. No calibrated solution: after is null and the report says so.
    d = os.path.join(w, "thesis-unknown")
    gen(d, "--field", "smooth", "--no-cal", "--name", "thesis-unknown")
    rep = evaluate(a.eval, d)
    against_expected(rep, d)
    check(rep["calibrated"] is False and rep["calibrated_epochs"] == 0, "no calibrated epochs")
    for k in ("misalignment_arcmin", "distortion_arcmin", "los_error_arcmin", "attitude_error_arcmin"):
        check(rep[k]["after"] is None, "%s after is null" % k)
    check(all(r["after_mean"] is None for r in rep["attitude_error_by_nsv"]), "by n_sv after is null")
    with open(os.path.join(d, "report.md")) as f:
        check("no calibrated solution" in f.read(), "report.md says no calibrated solution")
    plots(a.plots, d, False)

    # 4. Bad input: one clear line, exit 2.
    bad_input(a.eval, os.path.join(w, "thesis-known"), w)

    # 5. The suite summary with a twin, without one, and a missing case.
    out = os.path.join(w, "suite", "summary.md")
    r = run([PY, a.summary, "--out", out, os.path.join(w, "thesis-known"), os.path.join(w, "thesis-unknown"),
             os.path.join(w, "misalign-x-known"), os.path.join(w, "misalign-y-known")])
    check(r.returncode == 1, "summary exits 1 when a case is missing, got %d: %s" % (r.returncode, r.stderr))
    with open(os.path.join(w, "suite", "summary.json")) as f:
        s = json.load(f)
    check(len(s) == 4, "one summary row per case")
    rk = json.load(open(os.path.join(w, "thesis-known", "report.json")))
    db, da = rk["distortion_arcmin"]["before"][3], rk["distortion_arcmin"]["after"][3]
    d0 = twin_rep["distortion_arcmin"]["before"][3]
    mpb = math.sqrt(max(0.0, db * db - d0 * d0))
    mpa = math.sqrt(max(0.0, da * da - d0 * d0))
    check(mpb > 1.0 and d0 > 0.5, "the synthetic twin is a floor below the case (D %g, D0 %g)" % (db, d0))
    near(s[0]["multipath_part_arcmin"]["before"], mpb, 1e-9, "multipath part before")
    near(s[0]["multipath_part_arcmin"]["share_removed"], 1.0 - mpa / mpb, 1e-9, "share removed")
    near(s[0]["distortion_total_arcmin"]["floor"], d0, 0.0, "floor from the -nomp twin")
    with open(out) as f:
        text = f.read()
    check("no twin" in text and "no calibrated solution" in text and "missing" in text,
          "summary.md says what is absent")

    if FAILS:
        print("%d check(s) failed" % len(FAILS), file=sys.stderr)
        return 1
    print("eval end to end: all checks passed", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
