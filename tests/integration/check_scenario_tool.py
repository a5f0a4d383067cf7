#!/usr/bin/python3
"""tools/scenario_tool.py, the run driver's scenario helper: parameters and twins.

Checks:
- params: the baselines and line biases of a scenario with non-default values
  reach the parameter table, the calibration mode and hidden units come from
  [flight], the baseline errors do not appear anywhere, and gpsatt-fsw
  accepts the table; absent keys give the interface's defaults;
- twin: for every file of config/scenarios/, the twin is one valid TOML
  document equal to the original except [scenario] name and [multipath]
  enabled = false (almanac paths made absolute), and the simulator accepts it;
- a bad file gives one line FILE:LINE: ... and exit 2.

Usage: check_scenario_tool.py --tool PY --fsw EXE --sim EXE --scenarios DIR --work DIR
"""
import argparse
import os
import shutil
import subprocess
import sys
import tomllib

failures = []


def check(cond, what):
    if not cond:
        failures.append(what)


def tool(a, *args):
    return subprocess.run(["/usr/bin/python3", a.tool] + list(args), capture_output=True, text=True,
                          timeout=60)


def fsw_accepts(a, params):
    empty = os.path.join(a.work, "empty.bin")
    open(empty, "wb").close()
    p = subprocess.run([a.fsw, "--link", "file:" + empty, "--tm", os.path.join(a.work, "x.tm"),
                        "--params", params], capture_output=True, text=True, timeout=60)
    return p.returncode == 0, p.stderr.strip()


def main():
    ap = argparse.ArgumentParser()
    for k in ("--tool", "--fsw", "--sim", "--scenarios", "--work"):
        ap.add_argument(k, required=True)
    a = ap.parse_args()
    shutil.rmtree(a.work, ignore_errors=True)
    os.makedirs(a.work)

    # params from a scenario with every relevant key set to a non-default value
    sc = os.path.join(a.work, "odd.toml")
    with open(sc, "w") as f:
        f.write('[scenario]\nname = "odd"\n[array]\n'
                'baselines_m = [[0.5, 0.0, 0.0], [0.0, 0.75, 0.0], [0.5, 0.75, 0.0]]\n'
                'baseline_error_m = [[0.001, 0.0, 0.0], [0.0, -0.002, 0.0], [0.0, 0.0, 0.003]]\n'
                'line_bias_cycles = [0.1, -0.2, 0.3]\n'
                '[flight]\ncalibration_mode = "known"\nhidden_units = 12\n')
    out = os.path.join(a.work, "odd.params.toml")
    p = tool(a, "params", sc, out)
    check(p.returncode == 0, "params: exit %d: %s" % (p.returncode, p.stderr))
    if p.returncode == 0:
        d = tomllib.load(open(out, "rb"))
        check(d["array"]["baselines_m"] == [[0.5, 0.0, 0.0], [0.0, 0.75, 0.0], [0.5, 0.75, 0.0]],
              "params: baselines %r" % d["array"].get("baselines_m"))
        check(d["array"]["line_bias_cycles"] == [0.1, -0.2, 0.3], "params: line biases")
        check(d["calibration"] == {"mode": "known", "hidden_units": 12}, "params: calibration %r" % d["calibration"])
        check("baseline_error" not in open(out).read().replace("baseline errors", ""),
              "params: the baseline errors leaked into the flight table")
        ok, err = fsw_accepts(a, out)
        check(ok, "params: gpsatt-fsw refused the generated table: %s" % err)
    empty = os.path.join(a.work, "empty.toml")
    open(empty, "w").close()
    out2 = os.path.join(a.work, "empty.params.toml")
    p = tool(a, "params", empty, out2)
    check(p.returncode == 0, "params of an empty scenario: exit %d" % p.returncode)
    if p.returncode == 0:
        d = tomllib.load(open(out2, "rb"))
        check(d["array"]["baselines_m"] == [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 1.0, 0.0]]
              and d["calibration"] == {"mode": "unknown", "hidden_units": 40},
              "params of an empty scenario: %r" % d)
    p = tool(a, "name", empty)
    check(p.stdout.strip() == "empty", "name of a scenario without one: %r" % p.stdout)

    # twins of every shipped scenario
    n = 0
    for fn in sorted(os.listdir(a.scenarios)):
        if not fn.endswith(".toml"):
            continue
        n += 1
        src = os.path.join(a.scenarios, fn)
        name = fn[:-5] + "-nomp"
        tw = os.path.join(a.work, "twin-" + fn)
        p = tool(a, "twin", src, name, tw)
        check(p.returncode == 0, "twin %s: exit %d: %s" % (fn, p.returncode, p.stderr))
        if p.returncode != 0:
            continue
        orig = tomllib.load(open(src, "rb"))
        twin = tomllib.load(open(tw, "rb"))
        check(twin["scenario"]["name"] == name, "twin %s: name %r" % (fn, twin["scenario"].get("name")))
        check(twin["multipath"]["enabled"] is False, "twin %s: multipath still on" % fn)
        for t in (orig, twin):
            t.get("scenario", {}).pop("name", None)
            t.get("multipath", {}).pop("enabled", None)
            y = t.get("constellation", {}).get("yuma_file")
            if y:
                t["constellation"]["yuma_file"] = os.path.normpath(os.path.join(os.path.abspath(a.scenarios), y))
            for k in [k for k, v in t.items() if v == {}]:
                del t[k]
        check(orig == twin, "twin %s: other keys differ: %r vs %r" % (fn, orig, twin))
        sd = os.path.join(a.work, "sim-" + name)
        p = subprocess.run([a.sim, "--scenario", tw, "--out", sd, "--link", "file:" + os.devnull],
                           capture_output=True, text=True, timeout=300)
        check(p.returncode == 0, "twin %s: the simulator refused it: %s" % (fn, p.stderr.strip()[-300:]))
    check(n >= 8, "only %d scenario files in %s" % (n, a.scenarios))

    bad = os.path.join(a.work, "bad.toml")
    with open(bad, "w") as f:
        f.write("[scenario]\nname = \"x\"\n[array\n")
    p = tool(a, "params", bad, os.path.join(a.work, "bad.params.toml"))
    check(p.returncode == 2 and len(p.stderr.splitlines()) == 1 and p.stderr.startswith(bad + ":3:"),
          "bad file: exit %d, stderr %r" % (p.returncode, p.stderr))

    for f in failures:
        print("FAIL: " + f)
    print("%d scenario files, %d failures" % (n, len(failures)))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
