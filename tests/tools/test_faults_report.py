#!/usr/bin/env python3
"""tools/faults_campaign.py report on a synthetic two-run campaign whose answers
are known: a nominal twin and one fault class (one measurement-changing fault
entry at t = 600 s on PRN 5, a reset in COLLECT). Checks detection (with and
without a new event in the frame), the training sample of a wrong (t, PRN)
caught, the p95 ratio outside the windows, the epochs a reset lost, and that a
failed run makes the report exit 1."""
import json
import math
import os
import shutil
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
import faults_campaign as fc  # noqa: E402

STEP = 300.0
TIMES = [STEP * k for k in range(12)]  # 0 .. 3300 s
FAILS = []


def check(cond, what):
    if not cond:
        FAILS.append(what)
        print("FAIL: " + what)


def quat(angle_arcmin, axis=(1.0, 0.0, 0.0)):
    h = angle_arcmin / 60.0 * math.pi / 180.0 / 2.0
    return [math.cos(h)] + [math.sin(h) * a for a in axis]


def write_run(d, err_arcmin, events, faults, origin, specs, window_full_t, status="ok", resets=0):
    os.makedirs(os.path.join(d, "dump"), exist_ok=True)
    os.makedirs(os.path.join(d, "logs"), exist_ok=True)
    json.dump({"status": status}, open(os.path.join(d, "run.json"), "w"))
    with open(os.path.join(d, "truth.csv"), "w") as f:
        f.write("t_s,prn,qw,qx,qy,qz\n")
        for t in TIMES:
            for prn in (5, 7):
                f.write("%g,%d,1,0,0,0\n" % (t, prn))
    with open(os.path.join(d, "attitude.csv"), "w") as f:
        f.write("t_s,raw_valid,raw_qw,raw_qx,raw_qy,raw_qz,cal_valid,cal_qw,cal_qx,cal_qy,cal_qz\n")
        for t in TIMES:
            q = quat(err_arcmin(t))
            cal = t >= 1800.0
            f.write("%g,1,%s,%d,%s\n" % (t, ",".join(repr(x) for x in q), 1 if cal else 0,
                                         ",".join(repr(x) for x in q)))
    with open(os.path.join(d, "events.csv"), "w") as f:
        f.write("t_s,severity,id,text\n0,info,1,boot\n%g,info,6,window full\n" % window_full_t)
        for t, i in events:
            f.write("%g,warning,%d,x\n" % (t, i))
    with open(os.path.join(d, "faults.csv"), "w") as f:
        f.write("t_s,fault,kind,action,apid,prn,antenna,baseline,value,changes_measurement\n")
        for row in faults:
            f.write(",".join(str(x) for x in row) + "\n")
    with open(os.path.join(d, "dump", "training_origin.csv"), "w") as f:
        f.write("sample,window_epoch,t_gps_s,prn\n")
        for i, (t, prn) in enumerate(origin):
            f.write("%d,%d,%r,%d\n" % (i, i, 1134 * 604800.0 + t, prn))
    json.dump({"calibrated": True, "distortion_arcmin": {"before": [0, 0, 0, 20.0], "after": [0, 0, 0, 5.0]}},
              open(os.path.join(d, "report.json"), "w"))
    with open(os.path.join(d, "scenario.toml"), "w") as f:
        f.write("[scenario]\nstart_gps_week = 1134\nstart_gps_seconds = 0.0\n")
        for s in specs:
            f.write("[[faults]]\n" + "".join("%s = %s\n" % (k, fc.toml_value(v)) for k, v in s.items()))
    with open(os.path.join(d, "logs", "resets.log"), "w") as f:
        f.write("".join("reset %d\n" % k for k in range(resets)))


def campaign(root, fault_events, fault_err, fault_origin, fault_status="ok"):
    cdir = os.path.join(root, "campaign")
    os.makedirs(os.path.join(cdir, "runs"), exist_ok=True)
    runs = [("r0000", "nominal", "unknown"), ("r0001", "slip", "unknown"), ("r0002", "reset", "unknown")]
    json.dump({"runs": [{"id": i, "levels": {"fault": c, "flight.calibration_mode": m}} for i, c, m in runs]},
              open(os.path.join(cdir, "plan.json"), "w"))
    json.dump({"windows": {"collect": 600.0, "correct": 2400.0}, "step_s": STEP, "calibration_s": 1800.0,
               "evaluation_s": 1800.0, "classes": {"slip": {"family": "receiver", "faults": []},
                                                    "reset": {"family": "reset", "faults": []}}},
              open(os.path.join(root, "classes.json"), "w"))
    nominal_origin = [(t, p) for t in TIMES[:6] for p in (5, 7)]
    write_run(os.path.join(cdir, "runs", "r0000"), lambda t: 1.0, [], [], nominal_origin, [], 1500.0)
    slip = {"kind": "cycle_slip", "prn": 5, "start_s": 600.0, "stop_s": 1200.0}
    rows = [(600, 1, "cycle_slip", "slip", "measurement", 5, 1, "", 1, 0),
            (600, 1, "cycle_slip", "sd_offset", "measurement", 5, "", 1, 1, 1),
            (900, 1, "cycle_slip", "sd_offset", "measurement", 5, "", 1, 1, 1)]
    write_run(os.path.join(cdir, "runs", "r0001"), fault_err, fault_events, rows, fault_origin, [slip], 1500.0,
              status=fault_status)
    write_run(os.path.join(cdir, "runs", "r0002"), lambda t: 1.0, [(900, 1)],
              [(900, 1, "reset", "reset", "", "", "", "", "", 0)], nominal_origin, [{"kind": "reset", "start_s": 900.0}],
              1800.0, resets=1)
    return cdir


def main():
    root = tempfile.mkdtemp(prefix="faults_report_")
    try:
        # 1. Detected in its frame, a clean training set, the attitude as nominal.
        clean = [(t, p) for t in TIMES[:6] for p in (5, 7) if not (p == 5 and t in (600.0, 900.0))]
        cdir = campaign(root, [(600, 24)], lambda t: 1.0, clean)
        rc = fc.report(cdir, root, strict=True)
        res = json.load(open(os.path.join(root, "summary.json")))
        s = res["slip/unknown"]
        check(s["detection"][0]["detected"] and s["detection"][0]["latency_s"] == 0.0, "detected in its frame")
        check(s["detection"][0]["onset_s"] == 600.0, "onset at the first wrong row, not the counter row")
        check(s["training_wrongly_admitted"] == 0 and s["training_samples"] == 10, "clean training set")
        check(abs(s["p95_out_ratio"] - 1.0) < 1e-6, "p95 ratio 1 outside the windows")
        r = res["reset/unknown"]
        check(r["epochs_lost"] == 1.0, "the reset lost one epoch (window full 300 s later)")
        check(r["checks"]["reset_in_collect_loses_at_most_one_frame"], "one frame lost passes")
        check(rc == 0, "strict report passes when every check does (rc %d)" % rc)
        shutil.rmtree(root)
        os.makedirs(root)
        # 2. No new event, PRN 5 at 900 s admitted, the attitude 3x worse after the fault.
        dirty = [(t, p) for t in TIMES[:6] for p in (5, 7)]
        cdir = campaign(root, [(0, 24)], lambda t: 3.0 if t >= 1500.0 else 1.0, dirty)
        rc = fc.report(cdir, root, strict=True)
        s = json.load(open(os.path.join(root, "summary.json")))["slip/unknown"]
        check(not s["detection"][0]["detected"], "an event before the onset is no detection")
        check(s["training_wrongly_admitted"] == 2, "both wrong (t, PRN) samples caught (got %s)" % s["training_wrongly_admitted"])
        check(s["p95_out_ratio"] > 1.2 and not s["checks"]["p95_outside_within_1.2x"], "p95 ratio over 1.2 fails")
        check(rc == 1, "strict report fails on a failed check")
        rc = fc.report(cdir, root, strict=False)
        check(rc == 0, "without --strict a failed check does not fail the report")
        shutil.rmtree(root)
        os.makedirs(root)
        # 3. A run that failed.
        cdir = campaign(root, [(600, 24)], lambda t: 1.0, clean, fault_status="failed")
        rc = fc.report(cdir, root, strict=False)
        check(rc == 1, "a failed run fails the report")
        check("1 runs failed" in open(os.path.join(root, "summary.md")).read(), "summary names the failed run")
    finally:
        shutil.rmtree(root, ignore_errors=True)
    print("faults report: %d checks failed" % len(FAILS))
    return 1 if FAILS else 0


if __name__ == "__main__":
    sys.exit(main())
