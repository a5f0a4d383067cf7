#!/usr/bin/env python3
"""Stack report of flight code from GCC's -fstack-usage files.

usage: check_stack.py [--expect-violations] BUDGETS.toml DIR [DIR ...]
Reads every *.su file below the directories (the object directories of the
flight libraries), prints the ten largest frames, and fails (exit 1) on any
frame over [stack] max_frame_bytes or any dynamic frame. Exit 2 when no .su
file is found (the check would otherwise pass on nothing). With
--expect-violations (the check's own test) exit 0 only if it found a
violation.
"""
import os
import sys
import tomllib

from selftest import expect_violations


def main(argv):
    if len(argv) > 1 and argv[1] == "--expect-violations":
        return expect_violations(check(argv[:1] + argv[2:]),
                                 "the stack check caught the deliberately bad object, as it must",
                                 "the stack check did NOT catch the deliberately bad object")
    return check(argv)


def check(argv):
    if len(argv) < 3:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    with open(argv[1], "rb") as f:
        budget = int(tomllib.load(f)["stack"]["max_frame_bytes"])
    frames = []
    files = 0
    for root in argv[2:]:
        for dirpath, _, names in os.walk(root):
            for name in names:
                if not name.endswith(".su"):
                    continue
                files += 1
                with open(os.path.join(dirpath, name)) as f:
                    for line in f:
                        parts = line.rstrip("\n").split("\t")
                        if len(parts) != 3:
                            continue
                        where, size, kind = parts
                        frames.append((int(size), kind, where))
    if files == 0:
        print("check_stack: no .su files found: is -fstack-usage on?", file=sys.stderr)
        return 2
    frames.sort(key=lambda f: -f[0])
    print(f"stack report: {len(frames)} functions in {files} objects, budget {budget} bytes a frame")
    print("ten largest frames:")
    for size, kind, where in frames[:10]:
        print(f"  {size:7d} B  {kind:16s} {where}")
    over = [f for f in frames if f[0] > budget]
    dynamic = [f for f in frames if "dynamic" in f[1]]
    for size, kind, where in over:
        print(f"OVER BUDGET: {size} B > {budget} B: {where}")
    for size, kind, where in dynamic:
        print(f"DYNAMIC FRAME ({kind}): {where}")
    if over or dynamic:
        print("stack check FAILED")
        return 1
    print("stack check passed")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
