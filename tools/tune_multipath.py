#!/usr/bin/python3
"""The scripted search behind the simulator's default multipath (docs/multipath.md).

Usage: tools/tune_multipath.py [--bin DIR] [--seeds A-B] [--ratio R] [--out DIR]
                               [--check SEED SCALE] [--chain]

Targets (thesis raw figures, docs/method.md section 9, baselines of 1 m):
mean distortion total 27.2 arc-minutes (within 15 %) and mean misalignment
total 5.1 arc-minutes (within 40 %), for thesis-known AND thesis-unknown
(they share the multipath field and the seeds, so their raw LOS are the same).

The field: per antenna a degree-15 spherical-harmonic surface (sim/README.md),
rms_m = SCALE * [R, 1, R, 1] with R = --ratio (antennas 0 and 2 make the y
baseline, which is then the strongest), coefficients drawn from
[multipath] seed. Search:
  1. for every seed of --seeds, one 36 h run at SCALE = 0.005 m (the
     simulator, then a raw LOS + attitude stand-in, then gpsatt-eval);
     plus the multipath-free run (noise floor D0, the same for every seed);
  2. the scale that puts the distortion on 27.2 (the multipath part scales
     linearly, the floor adds in quadrature), and the misalignment predicted
     at that scale (linear); candidates ranked by |M / 5.1 - 1|;
  3. the best candidates re-run at their (rounded) scale for both cases.
The stand-in (tests/tools/stand_in_flight.py, numpy least squares of
method.md eq. 3.9 and an SVD Wahba solution) gives the raw figures only; the
raw figures of the flight module itself are measured by --chain: sim | fsw |
gpsatt-tm | gpsatt-eval, exactly as tools/gpsatt run does it (slower: it
trains the network too).

--check SEED SCALE: only step 3 for that seed and scale. Prints a table;
writes DIR/tune.json. Needs the release programs (tools/gpsatt run builds them).
"""
import argparse
import json
import math
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PY = "/usr/bin/python3"
D_TARGET, D_TOL = 27.2, 0.15
M_TARGET, M_TOL = 5.1, 0.40
REF_SCALE = 0.005


def scenario_text(case, seed, rms, enabled=True):
    base = open(os.path.join(ROOT, "config", "scenarios", case + ".toml")).read()
    if "[multipath]" in base:
        raise SystemExit("tune_multipath: %s.toml already has a [multipath] table" % case)
    mp = "\n[multipath]\nenabled = %s\nseed = %d\nrms_m = [%s]\n" % (
        "true" if enabled else "false", seed, ", ".join(repr(x) for x in rms))
    return base + mp


def run_case(binp, out, tag, case, seed, rms, enabled=True, chain=False):
    d = os.path.join(out, tag)
    os.makedirs(d, exist_ok=True)
    sc = os.path.join(d, "in.toml")
    with open(sc, "w") as f:
        f.write(scenario_text(case, seed, rms, enabled))
    log = open(os.path.join(d, "log.txt"), "w")
    if chain:
        subprocess.run([PY, os.path.join(ROOT, "tools", "scenario_tool.py"), "params", sc,
                        os.path.join(d, "params.toml")], check=True, stderr=log)
        sim = subprocess.Popen([os.path.join(binp, "gpsatt-sim"), "--scenario", sc, "--out", d,
                                "--link", "fd:1"], stdout=subprocess.PIPE, stderr=log)
        fsw = subprocess.run([os.path.join(binp, "gpsatt-fsw"), "--link", "fd:0", "--tm",
                              os.path.join(d, "telemetry.bin"), "--params",
                              os.path.join(d, "params.toml")], stdin=sim.stdout, stderr=log,
                             stdout=subprocess.DEVNULL)
        sim.stdout.close()
        if sim.wait() != 0 or fsw.returncode != 0:
            raise SystemExit("tune_multipath: %s: sim/fsw failed, see %s/log.txt" % (tag, d))
        subprocess.run([os.path.join(binp, "gpsatt-tm"), os.path.join(d, "telemetry.bin"),
                        "--out", d], check=True, stdout=log, stderr=log)
    else:
        subprocess.run([os.path.join(binp, "gpsatt-sim"), "--scenario", sc, "--out", d],
                       check=True, stdout=log, stderr=log)
        subprocess.run([PY, os.path.join(ROOT, "tests", "tools", "stand_in_flight.py"), d],
                       check=True, stdout=log, stderr=log)
    subprocess.run([os.path.join(binp, "gpsatt-eval"), "--run", d], check=True, stdout=log,
                   stderr=log)
    rep = json.load(open(os.path.join(d, "report.json")))
    # Raw figures: "before" (over the calibrated epochs when there are any) and
    # over every evaluation epoch.
    return {"D": rep["distortion_arcmin"]["before"][3], "M": rep["misalignment_arcmin"]["before"][3],
            "D_all": rep["raw_all_epochs"]["distortion_arcmin"][3] if "distortion_arcmin" in rep["raw_all_epochs"] else None,
            "M_all": rep["raw_all_epochs"]["misalignment_arcmin"][3] if "misalignment_arcmin" in rep["raw_all_epochs"] else None,
            "D_axes": rep["distortion_arcmin"]["before"][:3], "M_axes": rep["misalignment_arcmin"]["before"][:3],
            "calibrated_epochs": rep.get("calibrated_epochs"), "dir": d}


def ok(r):
    return abs(r["D"] / D_TARGET - 1) <= D_TOL and abs(r["M"] / M_TARGET - 1) <= M_TOL


def rms_of(scale, ratio):
    return [round(scale * ratio, 6), round(scale, 6), round(scale * ratio, 6), round(scale, 6)]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--bin", default=os.path.join(ROOT, "build", "host-release", "bin"))
    ap.add_argument("--seeds", default="1-40")
    ap.add_argument("--ratio", type=float, default=1.5)
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "tune"))
    ap.add_argument("--top", type=int, default=3)
    ap.add_argument("--check", nargs=2, metavar=("SEED", "SCALE"))
    ap.add_argument("--chain", action="store_true", help="measure step 3 through the flight module")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    res = {"ratio": a.ratio, "targets": {"D": D_TARGET, "M": M_TARGET}}
    if a.check:
        cands = [(int(a.check[0]), float(a.check[1]))]
    else:
        lo, hi = (int(x) for x in a.seeds.split("-"))
        floor = run_case(a.bin, a.out, "floor", "thesis-known", 1, rms_of(REF_SCALE, a.ratio), enabled=False)
        d0 = floor["D"]
        print("noise floor (multipath off): D0 = %.2f, M0 = %.2f arcmin" % (d0, floor["M"]))
        rows = []
        for s in range(lo, hi + 1):
            r = run_case(a.bin, a.out, "seed%d" % s, "thesis-known", s, rms_of(REF_SCALE, a.ratio))
            part = math.sqrt(max(r["D"] ** 2 - d0 ** 2, 1e-12))
            k = math.sqrt(max(D_TARGET ** 2 - d0 ** 2, 0.0)) / part
            m_pred = k * r["M"]
            rows.append({"seed": s, "D_ref": r["D"], "M_ref": r["M"], "ratio_MD": r["M"] / r["D"],
                         "scale": REF_SCALE * k, "M_pred": m_pred, "score": abs(m_pred / M_TARGET - 1)})
            print("seed %3d: at scale %.4f D %6.2f M %6.2f (M/D %.3f) -> scale %.5f, M %.2f predicted" % (
                s, REF_SCALE, r["D"], r["M"], r["M"] / r["D"], REF_SCALE * k, m_pred), flush=True)
        rows.sort(key=lambda x: x["score"])
        res.update({"floor": floor, "search": rows})
        cands = [(x["seed"], round(x["scale"], 4)) for x in rows[:a.top]]
    checks = []
    for seed, scale in cands:
        rms = rms_of(scale, a.ratio)
        for case in ("thesis-known", "thesis-unknown"):
            r = run_case(a.bin, a.out, "check-%s-seed%d%s" % (case, seed, "-chain" if a.chain else ""),
                         case, seed, rms, chain=a.chain)
            r.update({"case": case, "seed": seed, "rms_m": rms, "ok": ok(r)})
            checks.append(r)
            print("%-15s seed %3d rms_m %s: raw distortion total %.2f (target 27.2 +-15%%), "
                  "misalignment total %.2f (target 5.1 +-40%%): %s" % (
                      case, seed, rms, r["D"], r["M"], "meets both" if r["ok"] else "misses"), flush=True)
    res["checks"] = checks
    res["measured_by"] = "flight chain (sim | fsw)" if a.chain else "stand-in raw LOS (tests/tools/stand_in_flight.py)"
    with open(os.path.join(a.out, "tune.json"), "w") as f:
        json.dump(res, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
