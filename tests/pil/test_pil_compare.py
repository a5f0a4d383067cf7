#!/usr/bin/python3
"""Self-test of tests/pil/pil_compare.py: the PIL check must be able to fail.

usage: test_pil_compare.py PIL_COMPARE.py
Builds two synthetic run directories (telemetry.bin and the four CSVs of
gpsatt-tm) and checks that pil_compare.py --check
  - passes identical runs and reports them bit-identical;
  - passes a raw quaternion moved by 1e-9 arcsec (within the 1e-6 tolerance)
    and reports them not bit-identical;
  - fails a raw quaternion moved by 1e-3 arcsec, a LOS moved by 1e-9 rad,
    a validity flag changed, a missing epoch and a changed event id.
Exit 0 when every case behaves, 1 otherwise.
"""
import math
import os
import subprocess
import sys
import tempfile

ARCSEC = math.pi / (180.0 * 3600.0)
ATT_HEAD = "t_s,mode,n_sv,raw_valid,raw_qw,raw_qx,raw_qy,raw_qz,cal_valid,cal_qw,cal_qx,cal_qy,cal_qz"
LOS_HEAD = "t_s,prn,raw_x,raw_y,raw_z,cal_valid,cal_x,cal_y,cal_z"
CAL_HEAD = "t_s,mode,state,window_epochs,outer_iteration,lm_iteration,loss,mu"
EV_HEAD = "t_s,severity,id,text"


def g(x):
    return "%.17g" % x


def write_run(d, raw_angle=0.0, los_angle=0.0, flag=None, drop_epoch=False, event_id=1):
    os.makedirs(d, exist_ok=True)
    att = [ATT_HEAD]
    los = [LOS_HEAD]
    for k in range(4):
        t = "%d.000000000" % (300 * k)
        if drop_epoch and k == 3:
            continue
        h = 0.5 * (0.1 * k + (raw_angle if k == 2 else 0.0))  # rotation about z by 0.1 k rad
        valid = "0" if (flag and k == 1) else "1"
        att.append(",".join([t, "unknown", "5", valid, g(math.cos(h)), "0", "0", g(math.sin(h)),
                             "0", "0", "0", "0", "0"]))
        a = 0.3 + (los_angle if k == 2 else 0.0)
        los.append(",".join([t, "7", g(math.cos(a)), g(math.sin(a)), "0", "0", "0", "0", "0"]))
    with open(os.path.join(d, "attitude.csv"), "w") as f:
        f.write("\n".join(att) + "\n")
    with open(os.path.join(d, "los.csv"), "w") as f:
        f.write("\n".join(los) + "\n")
    with open(os.path.join(d, "calibration.csv"), "w") as f:
        f.write(CAL_HEAD + "\n0.000000000,unknown,collect,1,0,0,0,0\n")
    with open(os.path.join(d, "events.csv"), "w") as f:
        f.write(EV_HEAD + "\n0.000000000,info,%d,boot\n" % event_id)
    with open(os.path.join(d, "telemetry.bin"), "wb") as f:
        f.write(("%r %r %r %r %r" % (raw_angle, los_angle, flag, drop_epoch, event_id)).encode())


def run(tool, host, target):
    p = subprocess.run([sys.executable, tool, "--check", "--host", host, "--target", target],
                       capture_output=True, text=True)
    return p.returncode, p.stdout + p.stderr


def main():
    if len(sys.argv) != 2:
        print(__doc__.split("\n")[2].strip(), file=sys.stderr)
        return 2
    tool = sys.argv[1]
    failures = 0
    with tempfile.TemporaryDirectory() as tmp:
        host = os.path.join(tmp, "host")
        write_run(host)
        cases = [
            ("identical runs pass and are bit-identical", {}, 0, "**Bit-identical**"),
            ("a 1e-9 arcsec attitude difference passes", {"raw_angle": 1e-9 * ARCSEC}, 0, "Not bit-identical"),
            ("a 1e-3 arcsec attitude difference fails", {"raw_angle": 1e-3 * ARCSEC}, 1, "OUT OF TOLERANCE"),
            ("a 1e-9 rad LOS difference fails", {"los_angle": 1e-9}, 1, "raw LOS"),
            ("a changed validity flag fails", {"flag": True}, 1, "raw_valid"),
            ("a missing epoch fails", {"drop_epoch": True}, 1, "rows on the target"),
            ("a changed event id fails", {"event_id": 2}, 1, "events.csv"),
        ]
        for i, (name, kw, want, text) in enumerate(cases):
            target = os.path.join(tmp, "t%d" % i)
            write_run(target, **kw)
            rc, out = run(tool, host, target)
            ok = rc == want and text in out
            print("%s: %s (exit %d, expected %d)" % ("ok" if ok else "FAILED", name, rc, want))
            if not ok:
                print(out)
                failures += 1
    print("%d of %d cases behaved" % (len(cases) - failures, len(cases)))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
