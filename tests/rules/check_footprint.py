#!/usr/bin/env python3
"""Footprint of the cortex-m7 flight image against its budgets.

usage: check_footprint.py [--expect-violations] [--flash-budget N] [--ram-budget N]
                          --size SIZE BUDGETS.toml IMAGE.elf
Runs SIZE (arm-none-eabi-size, Berkeley format) on the image and prints
  footprint cortex-m7 flight image: text=T data=D bss=B flash=T+D (budget F) ram=D+B (budget R)
Flash is text + data (the load image), RAM is data + bss (static storage; the
stack is budgeted per frame by the stack report). The non-volatile store's
region (.nvstore, NOLOAD, in its own memory: hal/nv_region.hpp) is not RAM:
it is taken out of bss and reported as nv= against [nv] region_bytes. The
budgets come from [footprint] flash_bytes and ram_bytes of BUDGETS.toml
unless given on the command line. Exit 0 within budget, 1 over it, 2 on a usage or tool error.
With --expect-violations (the check's own test, run with a tiny budget) exit
0 only if the check failed, so that a broken check cannot pass.
"""
import argparse
import subprocess
import sys
import tomllib

from selftest import expect_violations


def measure(size_tool, image):
    out = subprocess.run([size_tool, "-B", "-d", image], check=True,
                         capture_output=True, text=True).stdout.splitlines()
    # "   text    data     bss     dec     hex filename" then one line of numbers
    if len(out) < 2:
        raise ValueError(f"unexpected output of {size_tool}: {out!r}")
    fields = out[1].split()
    text, data, bss = int(fields[0]), int(fields[1]), int(fields[2])
    nv = 0
    for line in subprocess.run([size_tool, "-A", "-d", image], check=True,
                               capture_output=True, text=True).stdout.splitlines():
        parts = line.split()
        if len(parts) >= 2 and parts[0] == ".nvstore":
            nv = int(parts[1])
    return text, data, bss - nv, nv


def check(args):
    with open(args.budgets, "rb") as f:
        all_budgets = tomllib.load(f)
    budgets = all_budgets["footprint"]
    nv_budget = int(all_budgets.get("nv", {}).get("region_bytes", 0))
    flash_budget = args.flash_budget if args.flash_budget is not None else int(budgets["flash_bytes"])
    ram_budget = args.ram_budget if args.ram_budget is not None else int(budgets["ram_bytes"])
    try:
        text, data, bss, nv = measure(args.size, args.image)
    except (OSError, subprocess.CalledProcessError, ValueError) as e:
        print(f"check_footprint: cannot measure {args.image}: {e}", file=sys.stderr)
        return 2
    flash, ram = text + data, data + bss
    print(f"footprint cortex-m7 flight image: text={text} data={data} bss={bss} "
          f"flash={flash} (budget {flash_budget}) ram={ram} (budget {ram_budget}) "
          f"nv={nv} (budget {nv_budget})")
    failed = False
    if flash > flash_budget:
        print(f"OVER BUDGET: flash {flash} B > {flash_budget} B")
        failed = True
    if ram > ram_budget:
        print(f"OVER BUDGET: ram {ram} B > {ram_budget} B")
        failed = True
    if nv > nv_budget:
        print(f"OVER BUDGET: nv region {nv} B > {nv_budget} B")
        failed = True
    if failed:
        print("footprint check FAILED")
        return 1
    print("footprint check passed")
    return 0


def main():
    ap = argparse.ArgumentParser(usage=__doc__.split("\n")[2].strip())
    ap.add_argument("--expect-violations", action="store_true")
    ap.add_argument("--flash-budget", type=int)
    ap.add_argument("--ram-budget", type=int)
    ap.add_argument("--size", required=True)
    ap.add_argument("budgets")
    ap.add_argument("image")
    args = ap.parse_args()
    rc = check(args)
    if args.expect_violations:
        return expect_violations(rc,
                                 "the footprint check caught the image over the given budget, as it must",
                                 "the footprint check did NOT fail over the given budget")
    return rc


if __name__ == "__main__":
    sys.exit(main())
