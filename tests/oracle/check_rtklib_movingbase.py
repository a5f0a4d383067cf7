#!/usr/bin/env python3
"""RTKLIB's moving-base solution of the simulator's RINEX against the truth
(issue 15 item 5; docs/ambiguity.md "RTKLIB moving base").

With --fsw, also the format-1 twin of the scenario (the same truth and
noise) flown by gpsatt-fsw: its raw attitude from the telemetry times the
body baseline, against RTKLIB's baseline and against the truth.

The simulator writes RINEX 3 for a format-2 scenario (gpsatt-sim --rinex);
RTKLIB's rnx2rtkp (Debian's rtklib) solves each slave antenna as the rover
against the master as a moving base, L1 only; every epoch's baseline (ENU at
the base) is compared with the truth: the scenario's antenna-frame baseline
turned into the body (misalignment), by the true attitude into the inertial
frame and by the Earth's rotation into ECEF, then ENU at antenna 0.

Also RTKLIB's own test data with gpsatt-rinex: its RINEX 2.10 files and its
u-blox log (converted to RINEX 3.04 by RTKLIB's convbin) read: the reader
takes real receivers' files.

Test only: RTKLIB is never part of a flight target. Exit 0 when every check
holds, 1 otherwise; the figures on standard output (and --report JSON).
"""
import argparse
import csv
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tomllib

OMEGA_E = 7.2921151467e-5  # rad/s, IS-GPS-200 (the simulator's frame convention)
WGS84_A = 6378137.0
WGS84_F = 1.0 / 298.257223563

# RTKLIB processing options (rnx2rtkp -k). The simulator has no atmosphere,
# no satellite or receiver clock error and no antenna phase-centre offsets.
CONF = """pos1-posmode       =movingbase
pos1-frequency     =l1
pos1-soltype       =forward
pos1-elmask        =10
pos1-ionoopt       =off
pos1-tropopt       =off
pos1-sateph        =brdc
pos1-navsys        =1
pos1-dynamics      =off
pos2-armode        =continuous
pos2-arthres       =3
pos2-rejionno      =1000
stats-eratio1      =100000
out-solformat      =enu
out-outhead        =on
"""
# stats-eratio1: the code is weighted 1e5 times below the phase. RTKLIB's
# point positioning (which gives the moving base) applies a broadcast
# ionosphere the simulator does not have; metres of it in the code would
# otherwise fail its chi-square test. The baseline comes from the phase.


# The two worlds and their limits (least share of epochs fixed, RMS, p95 and
# |mean| per ENU axis of the fixed baselines' error, m; most wrong fixes,
# None: not held). docs/ambiguity.md
# "RTKLIB moving base" derives them: each epoch is solved alone (no
# dynamics), so its error is the double differences' error times the
# geometry's dilution (PDOP 2..5 with the 5..9 satellites above 10 deg).
# Noise only: a double difference has 2 x 0.5 mm = 1 mm, so a few mm RMS.
# Thesis multipath: single differences carry 4.5..5.7 mm RMS, their
# double differences about 7 mm, so about 2 cm RMS.
WORLDS = [
    ("no-multipath", "[multipath]\nenabled = false\n", (0.95, 0.005, 0.010, 0.002, 0)),
    ("thesis-multipath", "", (0.75, 0.030, 0.050, 0.010, None)),
]


def mat_vec(m, v):
    return [sum(m[i][k] * v[k] for k in range(3)) for i in range(3)]


def transpose(m):
    return [[m[j][i] for j in range(3)] for i in range(3)]


def quat_matrix(w, x, y, z):
    """Eigen's Quaterniond(w, x, y, z).toRotationMatrix(): reference -> body."""
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]]


def rotvec_matrix(r):
    """Rotation by the rotation vector r (rad), Rodrigues."""
    th = math.sqrt(sum(c * c for c in r))
    if th == 0.0:
        return [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
    k = [c / th for c in r]
    c, s, v = math.cos(th), math.sin(th), 1 - math.cos(th)
    return [[c + k[0] * k[0] * v, k[0] * k[1] * v - k[2] * s, k[0] * k[2] * v + k[1] * s],
            [k[1] * k[0] * v + k[2] * s, c + k[1] * k[1] * v, k[1] * k[2] * v - k[0] * s],
            [k[2] * k[0] * v - k[1] * s, k[2] * k[1] * v + k[0] * s, c + k[2] * k[2] * v]]


def inertial_to_ecef(t, v):
    c, s = math.cos(OMEGA_E * t), math.sin(OMEGA_E * t)
    return [c * v[0] + s * v[1], -s * v[0] + c * v[1], v[2]]


def ecef_to_enu(r_ecef, v):
    """v in ECEF -> east, north, up at the geodetic latitude/longitude of r_ecef."""
    x, y, z = r_ecef
    lon = math.atan2(y, x)
    p = math.hypot(x, y)
    e2 = WGS84_F * (2 - WGS84_F)
    lat = math.atan2(z, p * (1 - e2))
    for _ in range(10):
        n = WGS84_A / math.sqrt(1 - e2 * math.sin(lat) ** 2)
        h = p / math.cos(lat) - n
        lat = math.atan2(z, p * (1 - e2 * n / (n + h)))
    sl, cl, sp, cp = math.sin(lon), math.cos(lon), math.sin(lat), math.cos(lat)
    return [-sl * v[0] + cl * v[1],
            -sp * cl * v[0] - sp * sl * v[1] + cp * v[2],
            cp * cl * v[0] + cp * sl * v[1] + sp * v[2]]


def truth_epochs(run_dir):
    """t -> (A_true, antenna 0's inertial position) from truth.csv."""
    out = {}
    with open(os.path.join(run_dir, "truth.csv"), newline="") as f:
        for row in csv.DictReader(f):
            t = float(row["t_s"])
            if t not in out:
                q = [float(row[k]) for k in ("qw", "qx", "qy", "qz")]
                out[t] = (quat_matrix(*q), [float(row[k]) for k in ("user_x", "user_y", "user_z")],
                          [])
            out[t][2].append(row)
    return out


def truth_baselines(run_dir):
    with open(os.path.join(run_dir, "scenario.toml"), "rb") as f:
        sc = tomllib.load(f)
    arr = sc["array"]
    m = rotvec_matrix([math.radians(d) for d in sc["attitude"]["misalignment_deg"]])
    # Antenna frame -> body: b_body = M b_antenna (u_antenna = M^T u_body).
    return [mat_vec(m, [a + d for a, d in zip(arr["baselines_m"][k], arr["baseline_error_m"][k])])
            for k in range(3)], sc


def read_pos(path, epoch_week, epoch_tow):
    """rnx2rtkp's ENU solution: [(t since the scenario epoch, e, n, u, Q, ns, ratio)]."""
    out = []
    with open(path) as f:
        for line in f:
            if line.startswith("%") or not line.strip():
                continue
            p = line.split()
            y, mo, d = (int(x) for x in p[0].split("/"))
            hh, mm, ss = p[1].split(":")
            days = (datetime_days(y, mo, d) - datetime_days(1980, 1, 6))
            t_gps = days * 86400.0 + int(hh) * 3600 + int(mm) * 60 + float(ss)
            t = t_gps - (epoch_week * 604800.0 + epoch_tow)
            out.append((round(t, 3), float(p[2]), float(p[3]), float(p[4]), int(p[5]), int(p[6]),
                        float(p[-1])))
    return out


def datetime_days(y, m, d):
    import datetime
    return datetime.date(y, m, d).toordinal()


def rms_of(xs):
    return math.sqrt(sum(x * x for x in xs) / len(xs)) if xs else None


def flight_twin(args, scenario, run_f2, week, tow):
    """The same scenario in format 1 (the same truth and noise streams,
    sim/README.md), flown by gpsatt-fsw: t -> its raw attitude A (reference
    -> body), from the telemetry (gpsatt-tm's attitude.csv)."""
    with open(scenario) as f:
        text = f.read().replace("format = 2", "format = 1")
    twin = os.path.join(args.work, "format1.toml")
    with open(twin, "w") as f:
        f.write(text)
    run = os.path.join(args.work, "format1")
    subprocess.run([args.sim, "--scenario", twin, "--out", run], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    params = os.path.join(run, "params.toml")
    subprocess.run([sys.executable, args.scenario_tool, "params", twin, params], check=True)
    tm = os.path.join(run, "telemetry.bin")
    subprocess.run([args.fsw, "--link", "file:" + os.path.join(run, "receiver.bin"), "--tm", tm,
                    "--params", params], check=True, stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL)
    subprocess.run([args.tm, tm, "--out", os.path.join(run, "tm"), "--epoch-week", str(week),
                    "--epoch-tow", str(tow)], check=True, stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL)
    out = {}
    with open(os.path.join(run, "tm", "attitude.csv"), newline="") as f:
        for row in csv.DictReader(f):
            if row["raw_valid"] == "1":
                out[round(float(row["t_s"]), 3)] = quat_matrix(
                    *(float(row[k]) for k in ("raw_qw", "raw_qx", "raw_qy", "raw_qz")))
    return out


def percentile(xs, p):
    s = sorted(xs)
    if not s:
        return float("nan")
    k = max(0, min(len(s) - 1, int(math.ceil(p / 100.0 * len(s))) - 1))
    return s[k]


def moving_base(args, report, extra, limits):
    """limits: WORLDS' tuple."""
    work = args.work
    os.makedirs(work, exist_ok=True)
    scenario = os.path.join(work, "movingbase.toml")
    with open(scenario, "w") as f:
        f.write(f"""# tests/oracle/check_rtklib_movingbase.py: RTKLIB's moving base on the simulator's RINEX
[scenario]
name = "rtklib-movingbase"
calibration_hours = {args.hours}
evaluation_hours = 0.5
step_s = {args.step}

[attitude]
profile = "nadir"

[array]
line_bias_cycles = [0.13, -0.27, 0.41]
{extra}
[receiver]
format = 2
""")
    run = os.path.join(work, "run")
    subprocess.run([args.sim, "--scenario", scenario, "--out", run, "--rinex"], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    conf = os.path.join(work, "movingbase.conf")
    with open(conf, "w") as f:
        f.write(CONF)
    baselines, sc = truth_baselines(run)
    truth = truth_epochs(run)
    lam = 2.99792458e8 / 1575.42e6
    # The truth baseline is the one in the measurements: b . ref / lambda is
    # the geometric part of every single difference (sd - mp - line bias - noise).
    worst_geo = 0.0
    samples = 0
    for t, (a, _, rows) in truth.items():
        for row in rows:
            ref = [float(row[k]) for k in ("ref_x", "ref_y", "ref_z")]
            for k in range(3):
                b_in = mat_vec(transpose(a), baselines[k])
                geo = sum(b_in[i] * ref[i] for i in range(3)) / lam
                resid = (float(row[f"sd{k + 1}_cyc"]) - float(row[f"mp{k + 1}_cyc"]) -
                         sc["array"]["line_bias_cycles"][k] - geo)
                worst_geo = max(worst_geo, abs(resid))
                samples += 1
    report["truth_check_worst_cycles"] = worst_geo
    report["truth_check_samples"] = samples
    ok = worst_geo < 0.03  # white noise 0.5 mm per antenna: 0.0037 cycles in a single difference
    week, tow = sc["scenario"]["start_gps_week"], sc["scenario"]["start_gps_seconds"]
    r = os.path.join(run, "rinex")
    flight = flight_twin(args, scenario, run, week, tow) if args.fsw else {}
    report["flight_raw_epochs"] = len(flight)
    report["slaves"] = {}
    for k in (1, 2, 3):
        pos = os.path.join(work, f"antenna{k}.pos")
        subprocess.run([args.rnx2rtkp, "-k", conf, "-o", pos, os.path.join(r, f"antenna{k}.rnx"),
                        os.path.join(r, "antenna0.rnx"), os.path.join(r, "nav.rnx")], check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        sols = read_pos(pos, week, tow)
        errs = {1: [], 2: []}
        comp = {1: [[], [], []], 2: [[], [], []]}
        vs_flight, flight_vs_truth = [], []
        for t, e, n, u, q, ns, ratio in sols:
            if t not in truth or q not in errs:
                continue
            a, r_in, _ = truth[t]
            b_ecef = inertial_to_ecef(t, mat_vec(transpose(a), baselines[k - 1]))
            here = inertial_to_ecef(t, r_in)
            enu = ecef_to_enu(here, b_ecef)
            d = [e - enu[0], n - enu[1], u - enu[2]]
            if q == 1 and t in flight:
                # The flight module's raw attitude times its body baseline.
                fb = ecef_to_enu(here, inertial_to_ecef(
                    t, mat_vec(transpose(flight[t]), sc["array"]["baselines_m"][k - 1])))
                vs_flight.append(math.dist((e, n, u), fb))
                flight_vs_truth.append(math.dist(fb, enu))
            errs[q].append(math.sqrt(sum(c * c for c in d)))
            for i in range(3):
                comp[q][i].append(d[i])
        fixed = errs[1]
        s = {
            "epochs": len(truth),
            "solutions": len(sols),
            "fixed": len(fixed),
            "float": len(errs[2]),
            "fixed_rms_m": math.sqrt(sum(x * x for x in fixed) / len(fixed)) if fixed else None,
            "fixed_p95_m": percentile(fixed, 95) if fixed else None,
            "fixed_max_m": max(fixed) if fixed else None,
            # A fix off by more than half a wavelength has a wrong integer.
            "fixed_wrong": sum(1 for x in fixed if x > 0.5 * 0.19029367279836487),
            "fixed_mean_enu_m": [sum(c) / len(c) for c in comp[1]] if fixed else None,
            "fixed_rms_enu_m": [math.sqrt(sum(x * x for x in c) / len(c)) for c in comp[1]]
            if fixed else None,
            "float_rms_m": math.sqrt(sum(x * x for x in errs[2]) / len(errs[2])) if errs[2] else None,
            "vs_flight_epochs": len(vs_flight),
            "vs_flight_rms_m": rms_of(vs_flight),
            "flight_vs_truth_rms_m": rms_of(flight_vs_truth),
        }
        report["slaves"][f"antenna{k}"] = s
        share, rms, p95, mean, wrong = limits
        ok = ok and bool(fixed) and s["fixed"] >= share * s["epochs"] and \
            s["fixed_rms_m"] <= rms and s["fixed_p95_m"] <= p95 and \
            all(abs(c) <= mean for c in s["fixed_mean_enu_m"]) and \
            (wrong is None or s["fixed_wrong"] <= wrong)
        # RTKLIB against the flight module's raw attitude times the body
        # baseline (the format-1 twin, at its 300 s frames): the difference of
        # two independent errors, RTKLIB's the larger; 1.5 x its RMS limit
        # for the scatter of the 30..35 frames' RMS.
        if args.fsw:
            ok = ok and s["vs_flight_epochs"] >= 0.5 * len(flight) and \
                s["vs_flight_rms_m"] <= 1.5 * rms
    return ok


def rtklib_data(args, report):
    """RTKLIB's own test data read by gpsatt-rinex: its RINEX 2.10 station
    files (observation and navigation) as they are, and its u-blox log
    converted by RTKLIB's convbin to RINEX 3.04. One antenna's file is given
    for all four (single-antenna receivers)."""
    src = os.path.join(args.rtklib_src, "test", "data")
    out = os.path.join(args.work, "rtklib-data")
    shutil.rmtree(out, ignore_errors=True)
    os.makedirs(out)
    subprocess.run([args.convbin, "-r", "ubx", "-v", "3.04", "-d", out, "-o", "ubx.obs", "-n",
                    "ubx.nav", "-tr", "2008/05/26", "00:00:00",
                    os.path.join(src, "rcvraw", "ubx_20080526.ubx")], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    ok = True
    report["rtklib_data"] = {}
    for name, obs, nav in (
            ("0759 (RINEX 2.10)", os.path.join(src, "rinex", "07590920.05o"),
             os.path.join(src, "rinex", "07590920.05n")),
            ("3040 (RINEX 2.10)", os.path.join(src, "rinex", "30400920.05o"),
             os.path.join(src, "rinex", "30400920.05n")),
            ("ubx (convbin RINEX 3.04)", os.path.join(out, "ubx.obs"), os.path.join(out, "ubx.nav"))):
        with open(obs) as f:
            text = f.read().split("END OF HEADER", 1)[1].splitlines()[1:]
        # Epoch records: RINEX 3's '>' lines; RINEX 2's lines with a date in columns 2-26.
        epochs = sum(1 for line in text if line.startswith(">") or (
            len(line) > 32 and line[0] == " " and line[3] == " " and line[28] in "01"
            and line[26:28] == "  " and line[1:3].strip().isdigit()))
        p = subprocess.run([args.reader, "--obs", obs, obs, obs, obs, "--nav", nav, "--out",
                            os.path.join(out, name.split()[0] + ".bin")], capture_output=True,
                           text=True)
        report["rtklib_data"][name] = {"epochs_in_file": epochs, "reader": p.stderr.strip()}
        m = re.search(r": (\d+) epochs \((\d+) with a navigation fix\)", p.stderr)
        # Every epoch read, a fix at nine in ten at least (four satellites with C1).
        ok = ok and p.returncode == 0 and m is not None and int(m.group(1)) == epochs and \
            int(m.group(2)) >= 0.9 * epochs
    return ok


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sim", required=True)
    ap.add_argument("--reader", required=True)
    ap.add_argument("--rnx2rtkp", default="/usr/bin/rnx2rtkp")
    ap.add_argument("--convbin", default="/usr/bin/convbin")
    ap.add_argument("--rtklib-src", required=True, help="apt-get source rtklib's directory")
    ap.add_argument("--work", required=True)
    ap.add_argument("--hours", type=float, default=2.5, help="calibration hours (+0.5 h eval)")
    ap.add_argument("--step", type=float, default=60.0)
    ap.add_argument("--fsw", help="gpsatt-fsw: also the format-1 twin's flight attitude")
    ap.add_argument("--tm", help="gpsatt-tm (with --fsw)")
    ap.add_argument("--scenario-tool", help="tools/scenario_tool.py (with --fsw)")
    ap.add_argument("--report")
    args = ap.parse_args()
    report = {"worlds": {}}
    ok_mb = True
    base = args.work
    for name, extra, limits in WORLDS:
        args.work = os.path.join(base, name)
        report["worlds"][name] = {}
        ok = moving_base(args, report["worlds"][name], extra, limits)
        report["worlds"][name]["ok"] = ok
        ok_mb = ok_mb and ok
    args.work = base
    ok_data = rtklib_data(args, report)
    print(json.dumps(report, indent=1))
    if args.report:
        with open(args.report, "w") as f:
            json.dump(report, f, indent=1)
    print("moving base:", "ok" if ok_mb else "FAILED", "| RTKLIB's RINEX data:",
          "ok" if ok_data else "FAILED")
    return 0 if ok_mb and ok_data else 1


if __name__ == "__main__":
    sys.exit(main())
