#!/usr/bin/env python3
"""The fault campaign of issue 11 (tools/gpsatt faults; docs/faults.md, "The fault campaign").

  faults_campaign.py plan SKY_DIR BASE.toml OUT.toml [--ci] [--only A,B,...] [--name NAME]
      the campaign file: one case a fault class (each fault injected twice,
      once while the module collects and once while it corrects) plus the
      nominal twin, in both calibration modes. SKY_DIR is a stand-alone
      simulator run of BASE (its scenario.toml with every default filled in,
      and truth.csv): a PRN fault is put on a satellite that truth shows in
      view for the whole window.
  faults_campaign.py report CAMPAIGN_DIR OUT_DIR [--strict]
      OUT_DIR/summary.md and summary.json: per class and mode, from the
      simulator's truth (truth.csv, faults.csv) and the flight telemetry
      (events.csv, attitude.csv, report.json, dump/training_origin.csv) only:
      detection of every measurement-changing fault within one frame,
      attitude availability and p95 error against the nominal twin, training
      samples lost or wrongly admitted, the final calibration against the
      nominal one, and the reset checks. Exit 1 when a run failed (crash,
      hang); with --strict also when a check of the issue fails.

Nothing here calls the flight code: attitude errors are computed from the
quaternions themselves (the chord between unit quaternions).
"""
import csv
import json
import math
import os
import sys

try:
    import tomllib
except ImportError:  # Python < 3.11
    tomllib = None

# Where in the run each fault goes (fractions of the phases, rounded to the
# step): one window while the window is collected, one while the module
# corrects (the evaluation phase). Six epochs each.
COLLECT_AT = 0.40   # of the calibration phase
CORRECT_AT = 0.30   # of the evaluation phase, after the calibration phase
WINDOW_EPOCHS = 6
P95_RATIO = 1.2     # issue 11: p95 outside the fault windows within 1.2x of the nominal twin's
RESET_CAL_TOL = 0.10  # issue 11: final calibration after a reset within 10 % of the uninterrupted one's D


# ------------------------------------------------------------------ the classes
# name -> (family, list of entry templates). A template is a dict of
# [[faults]] keys; "@prn" is replaced by a PRN in view for the window, the
# window's start_s / stop_s are added. "once" classes get one entry only
# (at the phase named), the rest one in each window.
CLASSES = [
    ("loss-random", "link", [{"kind": "loss_random", "probability": 0.05, "apid": "measurement"}]),
    ("loss-burst", "link", [{"kind": "loss_burst", "probability": 0.2, "size": 3}]),
    ("corrupt-bytes", "link", [{"kind": "corrupt_bytes", "probability": 0.05, "size": 3}]),
    ("duplicate", "link", [{"kind": "duplicate", "probability": 0.1}]),
    ("reorder", "link", [{"kind": "reorder", "probability": 0.1}]),
    ("time-jump-forward", "receiver", [{"kind": "time_jump", "size": 60.0}]),
    ("time-jump-back", "receiver", [{"kind": "time_jump", "size": -60.0}]),
    ("sat-dropout", "receiver", [{"kind": "sat_dropout", "prn": "@prn"}]),
    ("cycle-slip-counted", "receiver", [{"kind": "cycle_slip", "prn": "@prn", "antenna": 1, "size": 1.0}]),
    ("cycle-slip-uncounted", "receiver",
     [{"kind": "cycle_slip", "prn": "@prn", "antenna": 1, "size": 1.0, "counter": False}]),
    ("half-cycle-slip", "receiver",
     [{"kind": "cycle_slip", "prn": "@prn", "antenna": 3, "size": 0.5, "counter": False}]),
    ("wrong-integer", "receiver", [{"kind": "wrong_integer", "prn": "@prn", "baseline": 2, "size": 1}]),
    ("antenna-failure", "receiver", [{"kind": "antenna_failure", "antenna": 2}]),
    ("line-bias-step", "receiver", [{"kind": "line_bias_step", "baseline": 1, "size": 0.1}]),
    ("nav-outage", "navigation", [{"kind": "nav_outage"}]),
    ("ephemeris-outage", "navigation", [{"kind": "ephemeris_outage"}]),
    ("bad-ephemeris-same-iode", "navigation",
     [{"kind": "bad_ephemeris", "prn": "@prn", "size": 5000.0, "new_iode": False}]),
    ("bad-ephemeris-new-iode", "navigation",
     [{"kind": "bad_ephemeris", "prn": "@prn", "size": 5000.0, "new_iode": True}]),
    ("reset-collect", "reset", [{"kind": "reset", "@once": "collect"}]),
    ("reset-correct", "reset", [{"kind": "reset", "@once": "correct"}]),
]
# The short version CI runs: one class of each family that the flight module
# must detect, and both resets.
CI_CLASSES = ["loss-burst", "corrupt-bytes", "cycle-slip-uncounted", "wrong-integer", "antenna-failure",
              "bad-ephemeris-same-iode", "reset-collect", "reset-correct"]
MODES = ["known", "unknown"]


def die(msg, code=2):
    sys.stderr.write("faults_campaign.py: %s\n" % msg)
    sys.exit(code)


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def load_toml(path):
    if tomllib is None:
        die("needs Python 3.11 (tomllib) for %s" % path)
    with open(path, "rb") as f:
        return tomllib.load(f)


# ------------------------------------------------------------------ plan

def sky(sky_dir):
    """Epoch times and the PRNs in view at each, from a simulator run's truth."""
    view = {}
    for r in read_csv(os.path.join(sky_dir, "truth.csv")):
        view.setdefault(float(r["t_s"]), set()).add(int(r["prn"]))
    return sorted(view), view


def pick_prn(times, view, start, step):
    """(start, prn): the first start at or after `start` where a PRN is in view for
    WINDOW_EPOCHS epochs; the PRN in view longest from there (lowest PRN on a tie)."""
    for shift in range(48):
        s = start + shift * step
        ts = [t for t in times if s - 1e-6 <= t]
        if len(ts) < WINDOW_EPOCHS:
            break
        win = ts[:WINDOW_EPOCHS]
        if abs(win[-1] - win[0] - (WINDOW_EPOCHS - 1) * step) > 1e-6:
            continue  # a gap in the epochs
        common = set.intersection(*[view[t] for t in win])
        if not common:
            continue
        def run_len(p):
            n = 0
            for t in ts:
                if p not in view[t]:
                    break
                n += 1
            return n
        best = sorted(common, key=lambda p: (-run_len(p), p))[0]
        return s, best
    return None, None


def toml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return repr(v)
    return json.dumps(v)


def plan(sky_dir, base, out, ci, name, only=None):
    sc = load_toml(os.path.join(sky_dir, "scenario.toml"))
    s = sc.get("scenario", {})
    step = float(s.get("step_s", 300.0))
    cal_s = float(s.get("calibration_hours", 24.0)) * 3600.0
    eva_s = float(s.get("evaluation_hours", 12.0)) * 3600.0
    times, view = sky(sky_dir)
    windows = {"collect": math.floor(COLLECT_AT * cal_s / step) * step,
               "correct": math.floor((cal_s + CORRECT_AT * eva_s) / step) * step}
    known = [c[0] for c in CLASSES]
    for o in only or []:
        if o not in known:
            die("no fault class '%s' (classes: %s)" % (o, ", ".join(known)))
    classes = [c for c in CLASSES if (not ci or c[0] in CI_CLASSES) and (not only or c[0] in only)]
    lines = ["# Generated by tools/faults_campaign.py plan (tools/gpsatt faults%s): do not edit." % (" --ci" if ci else ""),
             "# One case a fault class over %s, each fault in a collect window (t = %.0f s) and a" % (base, windows["collect"]),
             "# correct window (t = %.0f s) of %d epochs; PRN faults on a satellite in view for the window." % (
                 windows["correct"], WINDOW_EPOCHS),
             "[campaign]", "name = %s" % json.dumps(name), "base = %s" % json.dumps(os.path.abspath(base)),
             "description = %s" % json.dumps("the fault campaign of issue 11 (docs/faults.md)"),
             "twins = false", "keep_all = true", "worst = 2", "",
             "[base.receiver]", "format = 1   # per-antenna status (hal/ICD.md 3.1): flies bit for bit as format 0", "",
             "[[dimensions]]", "name = \"fault\"", "[[dimensions.cases]]", "label = \"nominal\""]
    placed = {}
    for cname, family, templates in classes:
        lines += ["[[dimensions.cases]]", "label = %s" % json.dumps(cname)]
        entries = []
        for t in templates:
            phases = [t["@once"]] if "@once" in t else ["collect", "correct"]
            for ph in phases:
                start = windows[ph]
                e = {k: v for k, v in t.items() if not k.startswith("@")}
                if e.get("prn") == "@prn":
                    start2, prn = pick_prn(times, view, start, step)
                    if prn is None:
                        die("no PRN in view for %d epochs from t = %.0f s in %s" % (WINDOW_EPOCHS, start, sky_dir))
                    start, e["prn"] = start2, prn
                e["start_s"] = float(start)
                if e["kind"] != "reset":
                    e["stop_s"] = float(start + WINDOW_EPOCHS * step)
                entries.append(e)
        placed[cname] = entries
        for e in entries:
            lines.append("[[dimensions.cases.faults]]")
            lines += ["%s = %s" % (k, toml_value(v)) for k, v in e.items()]
    lines += ["", "[[dimensions]]", "key = \"flight.calibration_mode\"",
              "values = [%s]" % ", ".join(json.dumps(m) for m in MODES), ""]
    with open(out + ".tmp", "w") as f:
        f.write("\n".join(lines))
    os.replace(out + ".tmp", out)
    with open(os.path.join(os.path.dirname(os.path.abspath(out)), "classes.json"), "w") as f:
        json.dump({"windows": windows, "step_s": step, "calibration_s": cal_s, "evaluation_s": eva_s,
                   "classes": {c[0]: {"family": c[1], "faults": placed[c[0]]} for c in classes}}, f, indent=1)
    print(out)


# ------------------------------------------------------------------ report

def quat_angle_arcmin(a, b):
    """Angle between two attitudes given as unit quaternions (either sign), arc-minutes."""
    na = math.sqrt(sum(x * x for x in a))
    nb = math.sqrt(sum(x * x for x in b))
    a = [x / na for x in a]
    b = [x / nb for x in b]
    minus = math.sqrt(sum((x - y) ** 2 for x, y in zip(a, b)))
    plus = math.sqrt(sum((x + y) ** 2 for x, y in zip(a, b)))
    chord = min(minus, plus)
    return 4.0 * math.asin(min(1.0, chord / 2.0)) * 180.0 / math.pi * 60.0


def p95(v):
    if not v:
        return None
    v = sorted(v)
    k = 0.95 * (len(v) - 1)
    lo = int(math.floor(k))
    hi = min(lo + 1, len(v) - 1)
    return v[lo] + (v[hi] - v[lo]) * (k - lo)


class Run:
    def __init__(self, d):
        self.dir = d
        j = os.path.join(d, "run.json")
        self.status = json.load(open(j)).get("status") if os.path.isfile(j) else "not run"
        self.ok = self.status == "ok"
        if not self.ok:
            return
        self.truth_q = {}
        for r in read_csv(os.path.join(d, "truth.csv")):
            self.truth_q.setdefault(float(r["t_s"]), [float(r[k]) for k in ("qw", "qx", "qy", "qz")])
        # The attitude the module gives at each epoch: calibrated when valid, else raw.
        self.att = {}
        for r in read_csv(os.path.join(d, "attitude.csv")):
            t = float(r["t_s"])
            if r["cal_valid"] == "1":
                self.att[t] = ("cal", [float(r[k]) for k in ("cal_qw", "cal_qx", "cal_qy", "cal_qz")])
            elif r["raw_valid"] == "1":
                self.att[t] = ("raw", [float(r[k]) for k in ("raw_qw", "raw_qx", "raw_qy", "raw_qz")])
            else:
                self.att.setdefault(t, None)
        self.events = [(float(r["t_s"]), int(r["id"]), r["severity"], r["text"])
                       for r in read_csv(os.path.join(d, "events.csv"))]
        self.faults = read_csv(os.path.join(d, "faults.csv"))
        self.report = json.load(open(os.path.join(d, "report.json")))
        o = os.path.join(d, "dump", "training_origin.csv")
        self.training = read_csv(o) if os.path.isfile(o) else None
        sc = load_toml(os.path.join(d, "scenario.toml"))
        s = sc.get("scenario", {})
        self.epoch0 = int(s.get("start_gps_week", 1134)) * 604800.0 + float(s.get("start_gps_seconds", 0.0))
        self.fault_specs = sc.get("faults", [])
        rl = os.path.join(d, "logs", "resets.log")
        self.resets = open(rl).read().splitlines() if os.path.isfile(rl) else []

    def error(self, t):
        a = self.att.get(t)
        if a is None or t not in self.truth_q:
            return None
        return quat_angle_arcmin(a[1], self.truth_q[t])

    def distortion_after(self):
        da = self.report.get("distortion_arcmin") or {}
        after = da.get("after")
        return after[3] if after and self.report.get("calibrated") else None

    def window_full_t(self):
        for t, i, _, _ in self.events:
            if i == 6:  # WindowFull
                return t
        return None


def event_counts(run):
    c = {}
    for t, i, _, _ in run.events:
        c[(t, i)] = c.get((t, i), 0) + 1
    return c


def judge(run, nom, info):
    """One run against its nominal twin: the figures and the checks."""
    step = info["step_s"]
    out = {"status": run.status, "checks": {}}
    if not run.ok:
        out["checks"]["finished"] = False
        return out
    out["checks"]["finished"] = True
    new_events = {}
    ne = event_counts(nom)
    for k, n in event_counts(run).items():
        if n > ne.get(k, 0):
            new_events[k] = n - ne.get(k, 0)
    # The fault windows, from the run's own scenario (as the simulator read it).
    windows = []
    for idx, f in enumerate(run.fault_specs, start=1):
        start = float(f.get("start_s", 0.0))
        stop = float(f["stop_s"]) if "stop_s" in f else start + step
        windows.append((idx, f.get("kind"), start, stop))
    # Detection: per entry, the onset of what changes a measurement.
    det = []
    for idx, kind, start, stop in windows:
        rows = [r for r in run.faults if int(r["fault"]) == idx]
        wrong = [float(r["t_s"]) for r in rows if r["changes_measurement"] == "1"]
        onset = min(wrong) if wrong else (min(float(r["t_s"]) for r in rows) if rows else None)
        hits = sorted((t, i) for (t, i) in new_events if onset is not None and onset - 1e-6 <= t <= onset + step + 1e-6)
        d = {"fault": idx, "kind": kind, "start_s": start, "actions": len(rows), "wrong_rows": len(wrong),
             "onset_s": onset, "detected": bool(hits),
             "latency_s": (hits[0][0] - onset) if hits else None, "events": sorted({i for _, i in hits})}
        det.append(d)
    out["detection"] = det
    must = [d for d in det if d["wrong_rows"] > 0]
    out["checks"]["detected_within_one_frame"] = all(d["detected"] for d in must) if must else None
    # Attitude availability and p95 error, inside and outside the windows.
    def inside(t):
        return any(start - 1e-6 <= t < stop + step - 1e-6 for _, _, start, stop in windows)  # the frame after too
    ts = sorted(t for t in nom.att if t in nom.truth_q)
    fin, fout, nin, nout = [], [], [], []
    avail_in = [0, 0]
    lost_out = 0
    for t in ts:
        e, en = run.error(t), nom.error(t)
        if inside(t):
            avail_in[1] += 1
            avail_in[0] += 1 if e is not None else 0
            if e is not None:
                fin.append(e)
            if en is not None:
                nin.append(en)
        else:
            if e is not None:
                fout.append(e)
            elif en is not None:
                lost_out += 1
            if en is not None:
                nout.append(en)
    out["availability_in_windows"] = (avail_in[0] / avail_in[1]) if avail_in[1] else None
    out["epochs_without_attitude_outside"] = lost_out
    out["p95_in_arcmin"], out["p95_in_nominal_arcmin"] = p95(fin), p95(nin)
    out["p95_out_arcmin"], out["p95_out_nominal_arcmin"] = p95(fout), p95(nout)
    r = (out["p95_out_arcmin"] / out["p95_out_nominal_arcmin"]) if out["p95_out_arcmin"] and out["p95_out_nominal_arcmin"] else None
    out["p95_out_ratio"] = r
    out["checks"]["p95_outside_within_1.2x"] = (r is not None and r <= P95_RATIO)
    # Training: samples lost, and samples of a wrong (t, PRN) admitted.
    if run.training is not None and nom.training is not None:
        wrong = set()
        wrong_all = set()
        for row in run.faults:
            if row["changes_measurement"] != "1":
                continue
            t = float(row["t_s"])
            if row["prn"]:
                wrong.add((t, int(row["prn"])))
            else:
                wrong_all.add(t)
        admitted = 0
        for s in run.training:
            t = float(s["t_gps_s"]) - run.epoch0
            t = round(t / step) * step if step > 0 else t
            if t in wrong_all or (t, int(s["prn"])) in wrong:
                admitted += 1
        out["training_samples"] = len(run.training)
        out["training_samples_nominal"] = len(nom.training)
        out["training_wrongly_admitted"] = admitted
        out["checks"]["no_wrong_sample_in_training"] = admitted == 0
    else:
        out["training_samples"] = None
        out["checks"]["no_wrong_sample_in_training"] = None
    # Final calibration.
    dr, dn = run.distortion_after(), nom.distortion_after()
    out["distortion_after_arcmin"], out["distortion_after_nominal_arcmin"] = dr, dn
    out["calibration_ratio"] = (dr / dn) if dr is not None and dn else None
    # Resets.
    resets = [w for w in windows if w[1] == "reset"]
    if resets:
        out["resets_carried_out"] = len(run.resets)
        wf, wfn = run.window_full_t(), nom.window_full_t()
        out["window_full_s"], out["window_full_nominal_s"] = wf, wfn
        t_reset = resets[0][2]
        if t_reset < info["calibration_s"]:
            lost = (wf - wfn) / step if wf is not None and wfn is not None else None
            out["epochs_lost"] = lost
            out["checks"]["reset_in_collect_loses_at_most_one_frame"] = lost is not None and lost <= 1
        else:
            after = [t for t in sorted(run.att) if t >= t_reset + step - 1e-6]
            first = run.att.get(after[0]) if after else None
            out["first_frame_after_reset"] = first[0] if first else "none"
            out["checks"]["reset_in_correct_next_frame_calibrated"] = bool(first) and first[0] == "cal"
        out["checks"]["calibration_after_reset_within_10pct"] = (
            out["calibration_ratio"] is not None and abs(out["calibration_ratio"] - 1.0) <= RESET_CAL_TOL)
    return out


def judged(res, classes, modes, key):
    """(class, mode, result) in table order, for the results that have `key`."""
    for c in classes[1:]:
        for m in modes:
            r = res.get((c, m))
            if r is not None and key in r:
                yield c, m, r


def fmt(x, f="%.2f"):
    return "-" if x is None else (f % x)


def report(cdir, out_dir, strict):
    plan_ = json.load(open(os.path.join(cdir, "plan.json")))
    info = json.load(open(os.path.join(os.path.dirname(os.path.abspath(cdir)), "classes.json")))
    runs = {}
    for r in plan_["runs"]:
        runs[(r["levels"]["fault"], r["levels"]["flight.calibration_mode"])] = Run(os.path.join(cdir, "runs", r["id"]))
    classes = ["nominal"] + list(info["classes"])
    modes = [m for m in MODES if ("nominal", m) in runs]
    res = {}
    failed_runs = []
    for m in modes:
        nom = runs[("nominal", m)]
        if not nom.ok:
            failed_runs.append("nominal/%s" % m)
            continue
        for c in classes[1:]:
            run = runs.get((c, m))
            if run is None:
                continue
            res[(c, m)] = judge(run, nom, info)
            if not run.ok:
                failed_runs.append("%s/%s" % (c, m))
    os.makedirs(out_dir, exist_ok=True)
    L = ["# Fault campaign (issue 11)", "",
         "Generated by `tools/gpsatt faults` (docs/faults.md, \"The fault campaign\"). Each class is the base",
         "scenario with its fault injected in a collect window (t = %.0f s) and a correct window (t = %.0f s)," % (
             info["windows"]["collect"], info["windows"]["correct"]),
         "%d epochs each, against the nominal twin (the same scenario without faults) of the same mode." % WINDOW_EPOCHS,
         "Figures from the simulator's truth and the flight telemetry only.", ""]
    L += ["| class | mode | run | detected <= 1 frame | latency s | attitude in windows | p95 in / nominal | "
          "p95 outside / nominal | ratio | training samples (nominal) | wrongly admitted | D after / nominal | checks |",
          "| --- | --- | --- | --- | ---: | ---: | --- | --- | ---: | --- | ---: | --- | --- |"]
    nfail = 0
    for c in classes[1:]:
        for m in modes:
            r = res.get((c, m))
            if r is None:
                continue
            ch = r["checks"]
            bad = [k for k, v in ch.items() if v is False]
            nfail += len(bad)
            if not ch.get("finished"):
                L.append("| %s | %s | %s | | | | | | | | | | finished: no |" % (c, m, r["status"]))
                continue
            must = [d for d in r["detection"] if d["wrong_rows"] > 0]
            detd = "%d/%d" % (sum(d["detected"] for d in must), len(must)) if must else "n/a (nothing wrong)"
            lat = [d["latency_s"] for d in must if d["latency_s"] is not None]
            L.append("| %s | %s | ok | %s | %s | %s | %s / %s | %s / %s | %s | %s (%s) | %s | %s / %s | %s |" % (
                c, m, detd, fmt(max(lat) if lat else None, "%.0f"),
                fmt(r["availability_in_windows"] * 100 if r["availability_in_windows"] is not None else None, "%.0f %%"),
                fmt(r["p95_in_arcmin"]), fmt(r["p95_in_nominal_arcmin"]),
                fmt(r["p95_out_arcmin"]), fmt(r["p95_out_nominal_arcmin"]), fmt(r["p95_out_ratio"], "%.3f"),
                fmt(r.get("training_samples"), "%d"), fmt(r.get("training_samples_nominal"), "%d"),
                fmt(r.get("training_wrongly_admitted"), "%d"),
                fmt(r["distortion_after_arcmin"]), fmt(r["distortion_after_nominal_arcmin"]),
                "all pass" if not bad else "FAIL: " + ", ".join(bad)))
    L += ["", "## Resets", "", "| class | mode | resets | window full at s (nominal) | epochs lost | first frame after | "
          "D after / nominal | checks |", "| --- | --- | ---: | --- | ---: | --- | --- | --- |"]
    for c, m, r in judged(res, classes, modes, "resets_carried_out"):
        ks = [k for k in r["checks"] if k.startswith("reset") or k.startswith("calibration_after")]
        L.append("| %s | %s | %d | %s (%s) | %s | %s | %s | %s |" % (
            c, m, r["resets_carried_out"], fmt(r["window_full_s"], "%.0f"), fmt(r["window_full_nominal_s"], "%.0f"),
            fmt(r.get("epochs_lost"), "%.0f"), r.get("first_frame_after_reset", "-"),
            fmt(r["calibration_ratio"], "%.3f"),
            ", ".join("%s %s" % (k, "pass" if r["checks"][k] else "FAIL") for k in ks)))
    L += ["", "## Detection, fault by fault", "", "| class | mode | fault | kind | onset s | actions | wrong rows | "
          "detected | latency s | new event ids |", "| --- | --- | ---: | --- | ---: | ---: | ---: | --- | ---: | --- |"]
    for c, m, r in judged(res, classes, modes, "detection"):
        for d in r["detection"]:
            L.append("| %s | %s | %d | %s | %s | %d | %d | %s | %s | %s |" % (
                c, m, d["fault"], d["kind"], fmt(d["onset_s"], "%.0f"), d["actions"], d["wrong_rows"],
                "yes" if d["detected"] else "no", fmt(d["latency_s"], "%.0f"),
                " ".join(str(i) for i in d["events"]) or "-"))
    L += ["", "%d runs failed (crash or hang)%s; %d checks failed." % (
        len(failed_runs), (": " + ", ".join(failed_runs)) if failed_runs else "", nfail), ""]
    with open(os.path.join(out_dir, "summary.md"), "w") as f:
        f.write("\n".join(L))
    with open(os.path.join(out_dir, "summary.json"), "w") as f:
        json.dump({"%s/%s" % k: v for k, v in res.items()}, f, indent=1)
    if failed_runs:
        return 1
    return 1 if strict and nfail else 0


def main(argv):
    if len(argv) >= 5 and argv[1] == "plan":
        rest = argv[5:]
        ci = "--ci" in rest
        name = rest[rest.index("--name") + 1] if "--name" in rest else ("faults-ci" if ci else "faults")
        only = rest[rest.index("--only") + 1].split(",") if "--only" in rest else None
        plan(argv[2], argv[3], argv[4], ci, name, only)
        return 0
    if len(argv) >= 4 and argv[1] == "report":
        rc = report(argv[2], argv[3], "--strict" in argv[4:])
        print(open(os.path.join(argv[3], "summary.md")).read())
        return rc
    sys.stderr.write(__doc__)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv))
