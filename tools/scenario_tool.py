#!/usr/bin/python3
"""Small scenario-file helpers for tools/gpsatt run and suite (standard library only).

Usage:
  scenario_tool.py name FILE              print the run's name ([scenario] name, else the file's stem)
  scenario_tool.py params FILE OUT        write the flight parameter table OUT (TOML, gpsatt-fsw --params)
  scenario_tool.py twin FILE NAME OUT     write OUT: FILE with [scenario] name = NAME and multipath off
  scenario_tool.py epoch FILE             print the scenario epoch "WEEK SECONDS" (start_gps_week/seconds)

params: [array] baselines_m and line_bias_cycles, [calibration] mode and
hidden_units from the scenario's [flight] calibration_mode and hidden_units,
and [calibrator] model, rbf_spacing, rbf_ridge, rbf_cg_iterations from its
[flight] calibrator, rbf_spacing, rbf_ridge, rbf_cg_iterations where given;
every other key keeps the flight default (config/params/default.toml). The
scenario's [array] baseline_error_m is NOT passed: the flight module does not
know the baseline errors. Absent scenario keys take the scenario defaults of
docs/interfaces.md (1 m square array, no line bias, "unknown", 40).

twin: the same file line for line, with the [scenario] name replaced (or
added) and [multipath] enabled = false (replaced, or added to an existing
[multipath] table, or a new table appended); relative almanac paths are made
absolute so the twin can live in another directory. Same seeds, so the same
satellites and noise: the noise-only floor.

Only the keys read here are checked (the simulator checks the whole file when
it runs). A problem gives one line "FILE:LINE: ..." on standard error, exit 2.
"""
import os
import re
import sys
import tomllib

DEFAULT_BASELINES = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 1.0, 0.0]]


class Bad(Exception):
    pass


def line_of(text, key):
    """1-based line of the first 'key =' in text (0 when not found)."""
    for i, ln in enumerate(text.splitlines(), 1):
        if re.match(r"\s*%s\s*=" % re.escape(key), ln):
            return i
    return 0


def load(path):
    try:
        with open(path, "rb") as f:
            raw = f.read()
    except OSError as e:
        raise Bad("%s:0: cannot read the scenario file: %s" % (path, e.strerror or e))
    text = raw.decode("utf-8", errors="replace")
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        m = re.search(r"line (\d+)", str(e))
        raise Bad("%s:%s: key '(syntax)': %s" % (path, m.group(1) if m else 0, str(e)))
    return doc, text


def table(doc, path, name):
    t = doc.get(name, {})
    if not isinstance(t, dict):
        raise Bad("%s:0: key '%s': must be a table" % (path, name))
    return t


def number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def run_name(path, doc):
    n = table(doc, path, "scenario").get("name")
    if n is None:
        return os.path.splitext(os.path.basename(path))[0]
    if not isinstance(n, str) or not re.fullmatch(r"[A-Za-z0-9._-]+", n):
        raise Bad("%s:0: key 'scenario.name': must be a string of letters, digits, '.', '_', '-'" % path)
    return n


def fmt(x):
    return repr(float(x))


def params(path, out):
    doc, text = load(path)
    arr = table(doc, path, "array")
    fl = table(doc, path, "flight")
    b = arr.get("baselines_m", DEFAULT_BASELINES)
    if not (isinstance(b, list) and len(b) == 3 and
            all(isinstance(r, list) and len(r) == 3 and all(number(x) for x in r) for r in b)):
        raise Bad("%s:%d: key 'array.baselines_m': must be an array of 3 baselines [x, y, z] in metres"
                  % (path, line_of(text, "baselines_m")))
    lb = arr.get("line_bias_cycles", [0.0, 0.0, 0.0])
    if not (isinstance(lb, list) and len(lb) == 3 and all(number(x) for x in lb)):
        raise Bad("%s:%d: key 'array.line_bias_cycles': must be an array of 3 numbers"
                  % (path, line_of(text, "line_bias_cycles")))
    mode = fl.get("calibration_mode", "unknown")
    if mode not in ("known", "unknown"):
        raise Bad("%s:%d: key 'flight.calibration_mode': must be \"known\" or \"unknown\""
                  % (path, line_of(text, "calibration_mode")))
    hidden = fl.get("hidden_units", 40)
    if not isinstance(hidden, int) or isinstance(hidden, bool):
        raise Bad("%s:%d: key 'flight.hidden_units': must be an integer" % (path, line_of(text, "hidden_units")))
    lines = [
        "# Flight parameter table for %s, written by tools/gpsatt run from" % run_name(path, doc),
        "# %s ([array] and [flight]; the baseline errors are not passed)." % os.path.abspath(path),
        "# Every key not written keeps its default: config/params/default.toml.",
        "[array]",
        "baselines_m = [%s]" % ", ".join("[%s]" % ", ".join(fmt(x) for x in r) for r in b),
        "line_bias_cycles = [%s]" % ", ".join(fmt(x) for x in lb),
        "",
        "[calibration]",
        'mode = "%s"' % mode,
        "hidden_units = %d" % hidden,
        "",
    ]
    # The calibrator ([flight] calibrator, rbf_*; docs/calibrators.md): only the
    # keys the scenario gives, as the flight's [calibrator] section (its reader
    # checks the ranges).
    cal = []
    model = fl.get("calibrator")
    if model is not None:
        if model not in ("mlp", "rbf"):
            raise Bad('%s:%d: key \'flight.calibrator\': must be "mlp" or "rbf"'
                      % (path, line_of(text, "calibrator")))
        cal.append('model = "%s"' % model)
    for key in ("rbf_spacing", "rbf_ridge", "rbf_cg_iterations"):
        if key in fl:
            v = fl[key]
            ok = isinstance(v, int) if key == "rbf_cg_iterations" else number(v)
            if not ok or isinstance(v, bool):
                raise Bad("%s:%d: key 'flight.%s': must be %s" % (
                    path, line_of(text, key), key,
                    "an integer" if key == "rbf_cg_iterations" else "a number"))
            cal.append("%s = %s" % (key, v if isinstance(v, int) else fmt(v)))
    if cal:
        lines += ["[calibrator]"] + cal + [""]
    with open(out, "w") as f:
        f.write("\n".join(lines))


def twin(path, name, out):
    doc, text = load(path)
    base = os.path.dirname(os.path.abspath(path))
    out_lines = []
    section = None
    seen_name = False
    seen_mp = False
    mp_enabled_set = False
    for ln in text.splitlines():
        m = re.match(r"\s*\[([^\[\]]+)\]\s*(#.*)?$", ln)
        if m:
            if section == "multipath" and not mp_enabled_set:
                out_lines.append("enabled = false   # twin: multipath removed")
                mp_enabled_set = True
            section = m.group(1).strip()
            out_lines.append(ln)
            if section == "scenario" and not seen_name and "name" not in table(doc, path, "scenario"):
                out_lines.append('name = "%s"' % name)
                seen_name = True
            if section == "multipath":
                seen_mp = True
            continue
        if section == "scenario" and re.match(r"\s*name\s*=", ln):
            out_lines.append('name = "%s"   # twin of %s, multipath removed' % (name, run_name(path, doc)))
            seen_name = True
            continue
        if section == "multipath" and re.match(r"\s*enabled\s*=", ln):
            out_lines.append("enabled = false   # twin: multipath removed")
            mp_enabled_set = True
            continue
        if section == "constellation" and re.match(r"\s*yuma_file\s*=", ln):
            y = table(doc, path, "constellation").get("yuma_file", "")
            if isinstance(y, str) and y and not os.path.isabs(y):
                out_lines.append('yuma_file = "%s"' % os.path.normpath(os.path.join(base, y)))
                continue
        out_lines.append(ln)
    if section == "multipath" and not mp_enabled_set:
        out_lines.append("enabled = false   # twin: multipath removed")
        mp_enabled_set = True
    if not seen_name:
        if "scenario" in doc:
            raise Bad("%s:0: cannot place the twin's name (a dotted or inline [scenario] table)" % path)
        out_lines = ["[scenario]", 'name = "%s"' % name, ""] + out_lines
    if not seen_mp:
        if "multipath" in doc:
            raise Bad("%s:0: cannot switch multipath off (a dotted or inline [multipath] table)" % path)
        out_lines += ["", "[multipath]   # twin: multipath removed, every other key and seed unchanged",
                      "enabled = false"]
    result = "\n".join(out_lines) + "\n"
    chk = tomllib.loads(result)  # the twin must still be one valid TOML document
    assert chk["scenario"]["name"] == name and chk["multipath"]["enabled"] is False
    with open(out, "w") as f:
        f.write(result)


def main(argv):
    try:
        if len(argv) == 3 and argv[1] == "name":
            doc, _ = load(argv[2])
            print(run_name(argv[2], doc))
        elif len(argv) == 4 and argv[1] == "params":
            params(argv[2], argv[3])
        elif len(argv) == 3 and argv[1] == "epoch":
            # The scenario epoch (GPS week, seconds of week): files count time from it.
            doc, _ = load(argv[2])
            sc = doc.get("scenario", {})
            print("%d %s" % (int(sc.get("start_gps_week", 1134)), fmt(float(sc.get("start_gps_seconds", 0.0)))))
        elif len(argv) == 5 and argv[1] == "twin":
            twin(argv[2], argv[3], argv[4])
        else:
            sys.stderr.write(__doc__.split("\n\n")[1] + "\n")
            return 2
    except Bad as e:
        sys.stderr.write("%s\n" % e)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
