#!/usr/bin/env python3
"""Symbol audit of flight libraries: fail on any reference to the heap,
exceptions, static-init guards, atexit or RTTI.

usage: check_symbols.py [--expect-violations] NM LIBRARY [LIBRARY ...]
       check_symbols.py --image NM IMAGE
       check_symbols.py --image-expect-violations NM IMAGE   (the image audit's own test)
Exit 0 when clean, 1 when a forbidden symbol is found (each one printed with
the object that references it), 2 on a usage or tool error. With
--expect-violations (the audit's own test) exit 0 only if violations were
found, so that a broken audit cannot pass by finding nothing.
"""
import re
import subprocess
import sys

from selftest import expect_violations

# Undefined references that mean the code can allocate, throw or register
# destructors at run time.
FORBIDDEN_UNDEFINED = [
    (r"^malloc$", "heap"), (r"^calloc$", "heap"), (r"^realloc$", "heap"),
    (r"^free$", "heap"), (r"^aligned_alloc$", "heap"), (r"^posix_memalign$", "heap"),
    (r"^_Znw", "operator new"), (r"^_Zna", "operator new[]"),
    (r"^_Zdl", "operator delete"), (r"^_Zda", "operator delete[]"),
    (r"^__cxa_throw$", "exception"), (r"^__cxa_allocate_exception$", "exception"),
    (r"^__cxa_begin_catch$", "exception"), (r"^__cxa_rethrow$", "exception"),
    (r"^__gxx_personality_v0$", "exception unwinding"), (r"^_Unwind_Resume$", "exception unwinding"),
    (r"^__cxa_atexit$", "static destructor"), (r"^__aeabi_atexit$", "static destructor"),
    (r"^atexit$", "static destructor"),
    (r"^__cxa_guard_acquire$", "thread-safe static"), (r"^__cxa_guard_release$", "thread-safe static"),
    (r"^_ZTI", "typeinfo"), (r"^_ZTS", "typeinfo name"),
    (r"^__dynamic_cast$", "RTTI"),
]
# Defined symbols that show RTTI was emitted.
FORBIDDEN_DEFINED = [(r"^_ZTI", "typeinfo"), (r"^_ZTS", "typeinfo name")]
# In a linked image (--image) every reference is resolved: what must not be
# there at all is the heap and the exception machinery, wherever it came from.
FORBIDDEN_IN_IMAGE = [p for p in FORBIDDEN_UNDEFINED if not p[0].startswith("^_ZT")] + [
    (r"^_malloc_r$", "heap (newlib)"), (r"^_free_r$", "heap (newlib)"), (r"^_realloc_r$", "heap (newlib)"),
    (r"^_sbrk(_r)?$", "heap (sbrk)"), (r"^__cxa_end_catch$", "exception"),
]


def main(argv):
    if len(argv) > 1 and argv[1] == "--image":
        return audit_image(argv[:1] + argv[2:])
    if len(argv) > 1 and argv[1] == "--image-expect-violations":
        return expect_violations(audit_image(argv[:1] + argv[2:]),
                                 "the image audit caught the heap of a test image, as it must",
                                 "the image audit did NOT catch the heap of a test image")
    expect = len(argv) > 1 and argv[1] == "--expect-violations"
    if expect:
        argv = argv[:1] + argv[2:]
        return expect_violations(audit(argv),
                                 "the audit caught the deliberately bad object, as it must",
                                 "the audit did NOT catch the deliberately bad object")
    return audit(argv)


def audit(argv):
    if len(argv) < 3:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    nm, libs = argv[1], argv[2:]
    bad = []
    total_undefined = set()
    for lib in libs:
        try:
            out = subprocess.run([nm, "-A", lib], check=True, capture_output=True, text=True).stdout
        except (OSError, subprocess.CalledProcessError) as e:
            print(f"check_symbols: cannot run {nm} on {lib}: {e}", file=sys.stderr)
            return 2
        for line in out.splitlines():
            # "lib.a:obj.o:                 U symbol" or "...:0000 T symbol"
            m = re.match(r"^(.*?):\s*(?:[0-9a-fA-F]+)?\s+([A-Za-z])\s+(\S+)$", line)
            if not m:
                continue
            where, kind, sym = m.groups()
            rules = FORBIDDEN_UNDEFINED if kind == "U" else FORBIDDEN_DEFINED
            if kind == "U":
                total_undefined.add(sym)
            for pattern, why in rules:
                if re.search(pattern, sym):
                    bad.append((where, kind, sym, why))
    names = ", ".join(libs)
    if bad:
        print(f"symbol audit FAILED for {names}:")
        for where, kind, sym, why in bad:
            state = "references" if kind == "U" else "defines"
            print(f"  {where} {state} {sym} ({why})")
        return 1
    print(f"symbol audit passed: {names}: {len(total_undefined)} undefined symbols, none forbidden")
    return 0


def audit_image(argv):
    """--image NM IMAGE: no heap or exception symbol anywhere in a linked image."""
    if len(argv) != 3:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    nm, image = argv[1], argv[2]
    try:
        out = subprocess.run([nm, image], check=True, capture_output=True, text=True).stdout
    except (OSError, subprocess.CalledProcessError) as e:
        print(f"check_symbols: cannot run {nm} on {image}: {e}", file=sys.stderr)
        return 2
    bad = []
    count = 0
    for line in out.splitlines():
        parts = line.split()
        if not parts:
            continue
        sym = parts[-1]
        count += 1
        for pattern, why in FORBIDDEN_IN_IMAGE + FORBIDDEN_DEFINED:
            if re.search(pattern, sym):
                bad.append((sym, why))
    if bad:
        print(f"image symbol audit FAILED for {image}:")
        for sym, why in bad:
            print(f"  {sym} ({why})")
        return 1
    print(f"image symbol audit passed: {image}: {count} symbols, no heap, exception or RTTI symbol")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
