#!/usr/bin/python3
"""Compare the telemetry of a processor-in-the-loop run with the host run's.

usage: pil_compare.py --target DIR --host DIR [--report FILE] [--title TEXT]
                      [--note TEXT ...] [--check] [--att-tol-arcsec X] [--los-tol-rad Y]

DIR (each side) holds telemetry.bin and the CSVs gpsatt-tm decoded from it
(attitude.csv, los.csv, calibration.csv, events.csv). The comparison:
  1. telemetry.bin byte for byte (bit-identical, or the first differing byte);
  2. attitude.csv row by row (same epochs, same mode, n_sv and validity
     flags), the largest angle between the two sides' raw and calibrated
     quaternions, arc-seconds;
  3. los.csv row by row (same epochs and PRNs), the largest angle between
     the raw and the calibrated body-frame LOS, radians;
  4. calibration.csv (same rows and states; largest relative loss
     difference) and events.csv (same events).
The report (Markdown) goes to FILE and to standard output. With --check the
exit status is 1 when the structure differs (a row, a flag, a mode, an
event id) or an angle exceeds its tolerance; otherwise 0. Exit 2 on a
missing or malformed input.
"""
import argparse
import csv
import math
import os
import sys

ARCSEC = math.pi / (180.0 * 3600.0)


class Bad(Exception):
    pass


def read_csv(path):
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        raise Bad("cannot read %s: %s" % (path, e.strerror or e))
    return rows


def quat(row, prefix):
    return tuple(float(row[prefix + k]) for k in ("qw", "qx", "qy", "qz"))


def quat_angle(a, b):
    """Rotation angle between two unit quaternions (scalar first), rad."""
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    # conj(a) * b
    w = aw * bw + ax * bx + ay * by + az * bz
    x = aw * bx - ax * bw - ay * bz + az * by
    y = aw * by + ax * bz - ay * bw - az * bx
    z = aw * bz - ax * by + ay * bx - az * bw
    return 2.0 * math.atan2(math.sqrt(x * x + y * y + z * z), abs(w))


def vec_angle(a, b):
    cx = a[1] * b[2] - a[2] * b[1]
    cy = a[2] * b[0] - a[0] * b[2]
    cz = a[0] * b[1] - a[1] * b[0]
    return math.atan2(math.sqrt(cx * cx + cy * cy + cz * cz), a[0] * b[0] + a[1] * b[1] + a[2] * b[2])


def first_difference(pa, pb):
    with open(pa, "rb") as f:
        a = f.read()
    with open(pb, "rb") as f:
        b = f.read()
    if a == b:
        return None, len(a), len(b)
    n = min(len(a), len(b))
    i = next((k for k in range(n) if a[k] != b[k]), n)
    return i, len(a), len(b)


class Result:
    def __init__(self):
        self.structural = []   # differences that are not rounding: always a failure
        self.lines = []

    def struct(self, msg):
        self.structural.append(msg)


def compare_attitude(t, h, res):
    worst = {"raw": (0.0, None), "cal": (0.0, None)}
    if len(t) != len(h):
        res.struct("attitude.csv: %d rows on the target, %d on the host" % (len(t), len(h)))
    compared = {"raw": 0, "cal": 0}
    for rt, rh in zip(t, h):
        if rt["t_s"] != rh["t_s"]:
            res.struct("attitude.csv: epoch %s on the target where the host has %s" % (rt["t_s"], rh["t_s"]))
            break
        for k in ("mode", "n_sv", "raw_valid", "cal_valid"):
            if rt[k] != rh[k]:
                res.struct("attitude.csv t=%s: %s %s on the target, %s on the host" % (rt["t_s"], k, rt[k], rh[k]))
        for side in ("raw", "cal"):
            if rt[side + "_valid"] == "1" and rh[side + "_valid"] == "1":
                compared[side] += 1
                a = quat_angle(quat(rt, side + "_"), quat(rh, side + "_"))
                if a > worst[side][0]:
                    worst[side] = (a, rt["t_s"])
    return worst, compared


def los_vec(row, prefix):
    return tuple(float(row[prefix + k]) for k in ("x", "y", "z"))


def compare_los(t, h, res):
    worst = {"raw": (0.0, None), "cal": (0.0, None)}
    if len(t) != len(h):
        res.struct("los.csv: %d rows on the target, %d on the host" % (len(t), len(h)))
    compared = {"raw": 0, "cal": 0}
    for rt, rh in zip(t, h):
        if (rt["t_s"], rt["prn"]) != (rh["t_s"], rh["prn"]):
            res.struct("los.csv: epoch/PRN %s/%s on the target where the host has %s/%s"
                       % (rt["t_s"], rt["prn"], rh["t_s"], rh["prn"]))
            break
        compared["raw"] += 1
        a = vec_angle(los_vec(rt, "raw_"), los_vec(rh, "raw_"))
        if a > worst["raw"][0]:
            worst["raw"] = (a, rt["t_s"])
        if rt["cal_valid"] != rh["cal_valid"]:
            res.struct("los.csv t=%s PRN %s: cal_valid %s on the target, %s on the host"
                       % (rt["t_s"], rt["prn"], rt["cal_valid"], rh["cal_valid"]))
        elif rt["cal_valid"] == "1":
            compared["cal"] += 1
            a = vec_angle(los_vec(rt, "cal_"), los_vec(rh, "cal_"))
            if a > worst["cal"][0]:
                worst["cal"] = (a, rt["t_s"])
    return worst, compared


def compare_calibration(t, h, res):
    if len(t) != len(h):
        res.struct("calibration.csv: %d rows on the target, %d on the host" % (len(t), len(h)))
    worst = 0.0
    for rt, rh in zip(t, h):
        for k in ("t_s", "mode", "state", "window_epochs", "outer_iteration", "lm_iteration"):
            if rt[k] != rh[k]:
                res.struct("calibration.csv t=%s: %s %s on the target, %s on the host" % (rt["t_s"], k, rt[k], rh[k]))
                return worst
        for k in ("loss",):
            a, b = float(rt[k]), float(rh[k])
            if a != b:
                worst = max(worst, abs(a - b) / max(abs(a), abs(b)))
    return worst


def compare_events(t, h, res):
    if len(t) != len(h):
        res.struct("events.csv: %d events on the target, %d on the host" % (len(t), len(h)))
    differ = 0
    for rt, rh in zip(t, h):
        if (rt["t_s"], rt["severity"], rt["id"]) != (rh["t_s"], rh["severity"], rh["id"]):
            res.struct("events.csv: event %s/%s at %s on the target, %s/%s at %s on the host"
                       % (rt["id"], rt["severity"], rt["t_s"], rh["id"], rh["severity"], rh["t_s"]))
            return differ
        if rt["text"] != rh["text"]:
            differ += 1  # the same event with an argument differing in its last digits
    return differ


def fmt_worst(w, unit_scale, unit):
    a, t = w
    if t is None:
        return "0 (identical)"
    return "%.3g %s (at t = %s s)" % (a / unit_scale, unit, t)


def main():
    ap = argparse.ArgumentParser(usage=__doc__.split("\n")[2].strip())
    ap.add_argument("--target", required=True)
    ap.add_argument("--host", required=True)
    ap.add_argument("--report")
    ap.add_argument("--title", default="PIL comparison")
    ap.add_argument("--note", action="append", default=[])
    ap.add_argument("--check", action="store_true")
    ap.add_argument("--att-tol-arcsec", type=float, default=1.0e-6)
    ap.add_argument("--los-tol-rad", type=float, default=1.0e-12)
    args = ap.parse_args()

    res = Result()
    try:
        tb, hb = (os.path.join(d, "telemetry.bin") for d in (args.target, args.host))
        for p in (tb, hb):
            if not os.path.isfile(p):
                raise Bad("no telemetry file %s" % p)
        diff_at, n_t, n_h = first_difference(tb, hb)
        load = {}
        for name in ("attitude", "los", "calibration", "events"):
            load[name] = (read_csv(os.path.join(args.target, name + ".csv")),
                          read_csv(os.path.join(args.host, name + ".csv")))
        att, att_n = compare_attitude(*load["attitude"], res)
        los, los_n = compare_los(*load["los"], res)
        loss_rel = compare_calibration(*load["calibration"], res)
        ev_text = compare_events(*load["events"], res)
    except (Bad, KeyError, ValueError) as e:
        print("pil_compare: error: %s" % e, file=sys.stderr)
        return 2

    identical = diff_at is None
    over = []
    for side in ("raw", "cal"):
        if att[side][0] > args.att_tol_arcsec * ARCSEC:
            over.append("%s attitude %.3g arcsec > %.3g" % (side, att[side][0] / ARCSEC, args.att_tol_arcsec))
        if los[side][0] > args.los_tol_rad:
            over.append("%s LOS %.3g rad > %.3g" % (side, los[side][0], args.los_tol_rad))
    passed = not res.structural and not over

    out = ["# %s" % args.title, ""]
    out += ["- target telemetry: `%s` (%d bytes)" % (tb, n_t), "- host telemetry: `%s` (%d bytes)" % (hb, n_h)]
    for n in args.note:
        out.append("- %s" % n)
    out.append("")
    if identical:
        out.append("**Bit-identical**: the two telemetry files are the same %d bytes." % n_t)
    else:
        out.append("**Not bit-identical**: the telemetry files first differ at byte %d." % diff_at)
    out += ["", "| quantity | compared | largest target - host difference |", "| --- | --- | --- |"]
    out.append("| raw attitude | %d epochs | %s |" % (att_n["raw"], fmt_worst(att["raw"], ARCSEC, "arcsec")))
    out.append("| calibrated attitude | %d epochs | %s |" % (att_n["cal"], fmt_worst(att["cal"], ARCSEC, "arcsec")))
    out.append("| raw LOS | %d rows | %s |" % (los_n["raw"], fmt_worst(los["raw"], 1.0, "rad")))
    out.append("| calibrated LOS | %d rows | %s |" % (los_n["cal"], fmt_worst(los["cal"], 1.0, "rad")))
    out.append("| training loss | %d rows | %s |" % (
        len(load["calibration"][0]), "identical" if loss_rel == 0.0 else "%.3g relative" % loss_rel))
    out.append("| events | %d | %s |" % (
        len(load["events"][0]), "identical" if ev_text == 0 else "%d with arguments differing in the last digits" % ev_text))
    out.append("")
    if res.structural:
        out.append("Structural differences (epochs, flags, modes, events; not rounding):")
        out += ["- %s" % m for m in res.structural[:20]]
        if len(res.structural) > 20:
            out.append("- ... %d more" % (len(res.structural) - 20))
        out.append("")
    out.append("Tolerance (the CI check): identical structure (epochs, PRNs, modes, validity flags, "
               "calibration states, event ids) and every attitude within %.3g arcsec, every LOS within "
               "%.3g rad of the host's. Result: **%s**%s." % (
                   args.att_tol_arcsec, args.los_tol_rad, "within tolerance" if passed else "OUT OF TOLERANCE",
                   "" if not over else " (" + "; ".join(over) + ")"))
    text = "\n".join(out) + "\n"
    if args.report:
        with open(args.report, "w") as f:
            f.write(text)
    sys.stdout.write(text)
    if args.check and not passed:
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
