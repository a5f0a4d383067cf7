#!/usr/bin/python3
"""The suite's summary: one row per case, from each case's report.json.

Usage: tools/suite_summary.py --out out/suite/summary.md CASE_DIR[:TWIN_DIR] ...

CASE_DIR is a run directory that gpsatt-eval --run has evaluated. TWIN_DIR is
the same scenario with multipath switched off and the same seeds (its raw
distortion is the noise floor D0); without ":TWIN_DIR" a sibling directory
CASE_DIR-nomp is used when it has a report.json. Writes summary.md and
summary.json next to it, prints the markdown on standard output. Exit 0 when
every case has a report, 1 when some are missing (their rows say so), 2 on a
bad command line. Standard library only. The formulas are in
docs/evaluation.md ("Suite summary").
"""
import json
import math
import os
import sys

NONE = "-"


def load(d):
    p = os.path.join(d, "report.json")
    if not os.path.isfile(p):
        return None, "%s: missing (the run or its evaluation failed?)" % p
    try:
        with open(p) as f:
            return json.load(f), None
    except (OSError, json.JSONDecodeError) as e:
        return None, "%s: unreadable: %s" % (p, e)


def total(rep, key, side):
    v = ((rep or {}).get(key) or {}).get(side)
    return v[3] if v else None


def attitude_row(name, rep, twin, cal, share):
    """One row of the attitude table (see the table's caption)."""
    mode = rep.get("calibration_mode") or "?"
    ae = rep.get("attitude_error_arcmin") or {}
    raw = (ae.get("before") or {}).get("rms")
    calr = (ae.get("after") or {}).get("rms") if cal else None
    about = ((rep.get("attitude_error_rms_about_mean_arcmin") or {}).get("after")) if cal else None
    mean_v = ((rep.get("attitude_error_axis_mean_arcmin") or {}).get("after")) if cal else None
    const = (sum(x * x for x in mean_v) ** 0.5) if mean_v else None
    floor = ((twin or {}).get("attitude_error_arcmin") or {}).get("before", {}).get("rms") if twin else None
    judged = about if mode == "unknown" else calr
    ratio = (judged / floor) if (judged is not None and floor) else None
    mp_on = rep.get("multipath_enabled")
    if share is None or mp_on is False:
        goal_share = "-"
    else:
        need = 0.80 if mode == "unknown" else 0.85
        goal_share = "%s (%.0f %% / %.0f %%)" % ("met" if share >= need else "not met", 100 * share, 100 * need)
    goal_att = "-" if ratio is None else ("%s (%.2fx / 1.3x)" % ("met" if ratio <= 1.3 else "not met", ratio))
    tr = rep.get("training") or {}
    train = "%s / %s" % (tr.get("lm_iterations", "-"), tr.get("frames", "-")) if tr else "-"
    g = lambda v: f(v) if v is not None else ("no calibrated solution" if not cal else "-")
    return "| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
        name, mode, f(raw), g(calr), g(about), g(const), f(floor) if floor is not None else "no twin",
        ("%.2f" % ratio) if ratio is not None else "-", goal_share, goal_att, train)


def thesis_total(rep, key, side):
    v = (((rep or {}).get("thesis") or {}).get(key) or {}).get(side)
    return v[3] if v else None


def f(v, nd=2):
    return NONE if v is None else ("%.*f" % (nd, v))


def arrow(b, a):
    return "%s -> %s" % (f(b), f(a))


def mp_part(d, d0):
    """Multipath part sqrt(D^2 - D0^2) of a distortion D over the floor D0 (0 when below the floor)."""
    if d is None or d0 is None:
        return None, False
    x = d * d - d0 * d0
    return (math.sqrt(x), False) if x > 0 else (0.0, True)


def main(argv):
    args = argv[1:]
    out = None
    cases = []
    while args:
        a = args.pop(0)
        if a == "--out" and args:
            out = args.pop(0)
        elif a.startswith("-"):
            print("suite_summary.py: unknown option %s" % a, file=sys.stderr)
            return 2
        else:
            cases.append(a)
    if out is None or not cases:
        print(__doc__.split("\n\n")[1], file=sys.stderr)
        return 2

    rows, att_rows, js, missing = [], [], [], 0
    for spec in cases:
        case_dir, _, twin_dir = spec.partition(":")
        case_dir = case_dir.rstrip("/")
        if not twin_dir and os.path.isfile(os.path.join(case_dir + "-nomp", "report.json")):
            twin_dir = case_dir + "-nomp"
        rep, err = load(case_dir)
        name = (rep or {}).get("scenario") or os.path.basename(case_dir)
        if rep is None:
            missing += 1
            rows.append("| %s | %s |" % (name, err) + " |" * 8)
            js.append({"case": name, "dir": case_dir, "error": err})
            continue
        twin, twin_err = (load(twin_dir) if twin_dir else (None, None))
        cal = bool(rep.get("calibrated"))
        mp_on = rep.get("multipath_enabled")
        db, da = total(rep, "distortion_arcmin", "before"), total(rep, "distortion_arcmin", "after")
        mb, ma = total(rep, "misalignment_arcmin", "before"), total(rep, "misalignment_arcmin", "after")
        d0 = total(twin, "distortion_arcmin", "before") if twin else None
        tdb, tda = thesis_total(rep, "distortion_arcmin", "before"), thesis_total(rep, "distortion_arcmin", "after")
        tmb, tma = thesis_total(rep, "misalignment_arcmin", "before"), thesis_total(rep, "misalignment_arcmin",
                                                                                     "after")
        if twin:
            floor = f(d0)
        elif twin_dir:
            floor = "twin has no report"
        elif mp_on is False:
            floor = "n/a (no multipath)"
        else:
            floor = "no twin"
        mpb, below_b = mp_part(db, d0)
        mpa, below_a = mp_part(da, d0) if cal else (None, False)
        share = (1.0 - mpa / mpb) if (mpb and mpa is not None) else None
        if d0 is None:
            mp_cell, share_cell = (floor if mp_on is not False else "n/a"), "-"
        else:
            mp_cell = "%s%s -> %s%s" % (f(mpb), " (below floor)" if below_b else "",
                                        f(mpa) if cal else "no calibrated solution",
                                        " (below floor)" if below_a else "")
            share_cell = ("%.0f %%" % (100.0 * share)) if share is not None else (
                "-" if cal else "no calibrated solution")
        after_d = f(da) if cal else "no calibrated solution"
        after_m = f(ma) if cal else "no calibrated solution"
        th = (rep.get("thesis") or {}).get("case") or "no thesis case"
        att_rows.append(attitude_row(name, rep, twin, cal, share))
        rows.append("| %s | %s | %s -> %s | %s -> %s | %s | %s | %s | %s -> %s | %s -> %s | %s |" % (
            name, th, f(tdb), f(tda), f(db), after_d, floor, mp_cell, share_cell, f(tmb), f(tma), f(mb), after_m,
            "%d / %d" % (rep.get("calibrated_epochs", 0), rep.get("evaluation_epochs", 0))))
        js.append({"case": name, "dir": case_dir, "twin_dir": twin_dir or None, "thesis_case": th,
                   "calibrated": cal,
                   "distortion_total_arcmin": {"thesis_before": tdb, "thesis_after": tda, "before": db,
                                               "after": da if cal else None, "floor": d0},
                   "multipath_part_arcmin": {"before": mpb, "after": mpa, "share_removed": share},
                   "misalignment_total_arcmin": {"thesis_before": tmb, "thesis_after": tma, "before": mb,
                                                 "after": ma if cal else None},
                   "twin_error": twin_err})

    md = ["# Suite summary", "",
          "Totals in arc-minutes, before -> after calibration, over each case's evaluation phase "
          "(docs/evaluation.md). Floor D0: the raw distortion of the multipath-free twin (same seeds). "
          "Multipath part: sqrt(D^2 - D0^2); share removed: 1 - after/before of it.", "",
          "| case | thesis case | thesis distortion | project distortion | floor D0 | multipath part | "
          "share removed | thesis misalignment | project misalignment | calibrated / evaluation epochs |",
          "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"] + rows + [""] + [
          "## Attitude against the noise-only floor, and the project's goals", "",
          "Attitude error RMS in arc-minutes over the compared evaluation epochs. The twin's raw RMS is "
          "the noise-only floor. In the unknown mode the calibrated error is judged about its mean: the "
          "constant part (|mean error vector|) is the rotation GPS LOS cannot observe, reported apart. "
          "Goals (issue 7): multipath share removed >= 85 % (known) / 80 % (unknown); calibrated RMS "
          "(unknown: about its mean) within 1.3x of the twin's.", "",
          "| case | mode | raw RMS | calibrated RMS | calibrated RMS about mean | constant part | twin RMS (floor) "
          "| calibrated / twin | goal: share | goal: attitude | LM iterations / frames |",
          "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"] + att_rows + [""]
    text = "\n".join(md)
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    with open(out, "w") as fo:
        fo.write(text)
    with open(os.path.splitext(out)[0] + ".json", "w") as fo:
        json.dump(js, fo, indent=1)
    sys.stdout.write(text)
    return 1 if missing else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
