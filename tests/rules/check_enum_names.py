#!/usr/bin/env python3
"""Every enumeration's name table matches the enumeration (hal/enum_names.hpp).

usage: check_enum_names.py [--expect-violations] DIR...

For each table `inline constexpr const char* k<Enum>Names[] = {...};` in the
.hpp and .cpp files under the DIRs, finds `enum class <Enum>` in those files
and requires the names, in order, to be the enumerators in kebab case
(BufferTooSmall -> "buffer-too-small"): the same count, the same order, the
same spelling. The static_assert beside each table catches a table of the
wrong length at build time; this check also catches an enumerator added
after the one the static_assert names, a swap and a misspelling.
Exit 0 when every table matches (and at least one was found), 1 naming each
mismatch, 2 on a usage error. With --expect-violations (the check's own
test) exit 0 only if it found a mismatch.
"""
import os
import re
import sys

from selftest import expect_violations

ENUM = re.compile(r"enum\s+class\s+(?:\[\[nodiscard\]\]\s*)?(\w+)[^{;]*\{(.*?)\};", re.S)
TABLE = re.compile(r"inline\s+constexpr\s+const\s+char\s*\*\s*k(\w+)Names\[\]\s*=\s*\{(.*?)\};",
                   re.S)


def kebab(name):
    return re.sub(r"(?<=[a-z0-9])(?=[A-Z])", "-", name).lower()


def strip_comments(text):
    text = re.sub(r"/\*.*?\*/", " ", text, flags=re.S)
    return re.sub(r"//[^\n]*", "", text)


def sources(dirs):
    for d in dirs:
        for dirpath, dirnames, filenames in os.walk(d):
            dirnames.sort()
            for name in sorted(filenames):
                if name.endswith((".hpp", ".cpp")):
                    yield os.path.join(dirpath, name)


def line_of(text, offset):
    return text.count("\n", 0, offset) + 1


def check(dirs):
    enums, tables = {}, []
    for path in sources(dirs):
        with open(path, encoding="utf-8") as f:
            raw = f.read()
        text = strip_comments(raw)
        for m in ENUM.finditer(text):
            values, dense = [], True
            for i, item in enumerate(v.strip() for v in m.group(2).split(",") if v.strip()):
                name, _, value = (s.strip() for s in item.partition("="))
                values.append(name)
                if value and (not re.fullmatch(r"0x[0-9a-fA-F]+|\d+", value) or int(value, 0) != i):
                    dense = False
            enums[m.group(1)] = (path, values, dense)
        for m in TABLE.finditer(text):
            names = re.findall(r'"([^"]*)"', m.group(2))
            tables.append((path, line_of(text, m.start()), m.group(1), names))
    problems = []
    for path, line, enum, names in tables:
        where = f"{path}:{line}: k{enum}Names"
        if enum not in enums:
            problems.append(f"{where}: no enum class {enum} in the files read")
            continue
        epath, values, dense = enums[enum]
        if not dense:
            problems.append(f"{where}: {enum} ({epath}) is not dense from 0 (an explicit value "
                            "out of step): the table is indexed by the value")
        expected = [kebab(v) for v in values]
        if names != expected:
            problems.append(f"{where}: names {names} but {enum} ({epath}) has {values}, "
                            f"that is {expected}")
    return tables, problems


def main(argv):
    expect = "--expect-violations" in argv
    dirs = [a for a in argv[1:] if a != "--expect-violations"]
    if not dirs or not all(os.path.isdir(d) for d in dirs):
        print("usage: check_enum_names.py [--expect-violations] DIR...", file=sys.stderr)
        return 2
    tables, problems = check(dirs)
    for p in problems:
        print(p)
    if expect:
        # Every table of the bad subject must be flagged, each for its own fault.
        flagged = {p.split(": ", 1)[0] for p in problems}
        missed = [f"{path}:{line}: k{enum}Names" for path, line, enum, _ in tables
                  if f"{path}:{line}" not in flagged]
        return expect_violations(1 if tables and not missed else 0,
                                 f"check_enum_names: all {len(tables)} bad tables flagged, as expected",
                                 "check_enum_names: not flagged: " + (", ".join(missed) or "no table"))
    if not tables:
        print("check_enum_names: no name table found (wrong directories?)")
        return 1
    if problems:
        return 1
    print(f"check_enum_names: {len(tables)} name tables match their enumerations")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
