#!/usr/bin/env python3
"""Builds CppUTest for the Cortex-M7 from Debian's source package.

usage: build_cpputest.py --work DIR --prefix DIR --toolchain FILE

1. Fetches the source of Debian's `cpputest` (the version installed on the
   host, if any) with `apt-get source` into DIR/src. apt runs with a private
   configuration under DIR/apt: its own source list, derived at run time from
   the system's (every `deb` entry of /etc/apt/sources.list and
   /etc/apt/sources.list.d/*.list, *.sources becomes a `deb-src` entry with
   the same URIs, suites, components and keys), its own package lists and
   cache. The system's apt state is never touched; no mirror is named here.
2. Configures and builds it with the Cortex-M7 toolchain file (STD_CPP=OFF,
   LONGLONG=ON, no tests or examples) and installs it into the prefix.
   newlib's <fenv.h> for Arm lacks the FE_* macros, so CppUTestExt is built
   without IEEE754ExceptionsPlugin.cpp (its one user, the test runner, is
   built with CPPUTEST_NO_FENV on this target).
Does nothing if the prefix already holds both libraries. Exit 0 on success.
"""
import argparse
import glob
import os
import shutil
import subprocess
import sys


def say(msg):
    print(f"build_cpputest: {msg}", file=sys.stderr, flush=True)


def deb822_stanzas(text):
    """Stanzas of a deb822 file as lists of lines (comments dropped)."""
    stanzas, cur = [], []
    for line in text.splitlines():
        if line.startswith("#"):
            continue
        if not line.strip():
            if cur:
                stanzas.append(cur)
            cur = []
            continue
        cur.append(line)
    if cur:
        stanzas.append(cur)
    return stanzas


def source_entries():
    """(deb822 text, one-line text) of deb-src entries mirroring the system's deb entries."""
    deb822_out, oneline_out, seen = [], [], set()
    for path in sorted(glob.glob("/etc/apt/sources.list.d/*.sources")):
        with open(path) as f:
            for stanza in deb822_stanzas(f.read()):
                fields = {}
                for line in stanza:
                    if not line[:1].isspace() and ":" in line:
                        key, value = line.split(":", 1)
                        fields[key.strip().lower()] = value.strip()
                if fields.get("enabled", "yes").lower() == "no":
                    continue
                if "deb" not in fields.get("types", "").split():
                    continue
                key = ("822", fields.get("uris"), fields.get("suites"), fields.get("components"))
                if key in seen:
                    continue
                seen.add(key)
                out = []
                for line in stanza:
                    if line.lower().startswith("types:"):
                        out.append("Types: deb-src")
                    elif line.lower().startswith("enabled:"):
                        continue
                    else:
                        out.append(line)
                deb822_out.append("\n".join(out))
    lists = ["/etc/apt/sources.list"] + sorted(glob.glob("/etc/apt/sources.list.d/*.list"))
    for path in lists:
        if not os.path.isfile(path):
            continue
        with open(path) as f:
            for line in f:
                line = line.split("#", 1)[0].strip()
                words = line.split()
                if not words or words[0] not in ("deb", "deb-src"):
                    continue
                entry = "deb-src " + line.split(None, 1)[1]
                if entry not in seen:
                    seen.add(entry)
                    oneline_out.append(entry)
    return "\n\n".join(deb822_out) + "\n", "\n".join(oneline_out) + "\n"


def fetch_source(work):
    src_root = os.path.join(work, "src")
    found = glob.glob(os.path.join(src_root, "cpputest-*", "CMakeLists.txt"))
    if found:
        return os.path.dirname(found[0])
    if shutil.which("dpkg-source") is None:
        say("dpkg-source is missing: install dpkg-dev (tools/gpsatt setup --targets)")
        sys.exit(1)
    apt = os.path.join(work, "apt")
    parts = os.path.join(apt, "sources.list.d")
    for d in (parts, os.path.join(apt, "lists", "partial"),
              os.path.join(apt, "cache", "archives", "partial"), src_root):
        os.makedirs(d, exist_ok=True)
    deb822, oneline = source_entries()
    if not deb822.strip() and not oneline.strip():
        say("no deb entry in the system's apt sources: cannot derive a deb-src entry")
        sys.exit(1)
    with open(os.path.join(parts, "gpsatt-src.sources"), "w") as f:
        f.write(deb822)
    with open(os.path.join(apt, "sources.list"), "w") as f:
        f.write(oneline)
    opts = [
        "-o", f"Dir::Etc::SourceList={apt}/sources.list",
        "-o", f"Dir::Etc::SourceParts={parts}",
        "-o", f"Dir::State::Lists={apt}/lists",
        "-o", f"Dir::Cache={apt}/cache",
        "-o", "Dir::Cache::pkgcache=",
        "-o", "Dir::Cache::srcpkgcache=",
        "-o", "Debug::NoLocking=true",
    ]
    if os.geteuid() == 0:
        opts += ["-o", "APT::Sandbox::User=root"]
    say("apt-get update (private lists, deb-src entries derived from the system's sources)")
    subprocess.run(["apt-get", *opts, "-qq", "update"], check=True)
    # The host's CppUTest version (one line per installed architecture).
    version = subprocess.run(["dpkg-query", "-W", "-f=${Version}\\n", "cpputest", "libcpputest-dev"],
                             capture_output=True, text=True).stdout.split()
    version = version[0] if version else ""
    wanted = [f"cpputest={version}", "cpputest"] if version else ["cpputest"]
    for spec in wanted:
        say(f"apt-get source {spec}")
        r = subprocess.run(["apt-get", *opts, "-qq", "source", spec], cwd=src_root)
        if r.returncode == 0:
            break
        say(f"apt-get source {spec} failed")
    found = glob.glob(os.path.join(src_root, "cpputest-*", "CMakeLists.txt"))
    if not found:
        say("the source package was not fetched")
        sys.exit(1)
    return os.path.dirname(found[0])


def build(src, work, prefix, toolchain):
    ext_list = os.path.join(src, "src", "CppUTestExt", "CMakeLists.txt")
    with open(ext_list) as f:
        text = f.read()
    lines = [l for l in text.splitlines(keepends=True) if "IEEE754ExceptionsPlugin.cpp" not in l]
    with open(ext_list, "w") as f:
        f.write("".join(lines))
    bdir = os.path.join(work, "cpputest-build")
    cache = [
        f"-DCMAKE_TOOLCHAIN_FILE={toolchain}",
        f"-DCMAKE_INSTALL_PREFIX={prefix}",
        "-DCMAKE_INSTALL_LIBDIR=lib",
        "-DCMAKE_BUILD_TYPE=Release",
        "-DSTD_CPP=OFF", "-DLONGLONG=ON", "-DTESTS=OFF", "-DEXAMPLES=OFF",
        "-DVERBOSE_CONFIG=OFF",
        # The checks would pass without linking (the toolchain's compiler
        # checks build libraries): state what newlib + semihosting provide.
        "-DHAVE_FORK=OFF", "-DHAVE_PTHREAD_MUTEX_LOCK=OFF",
        "-DHAVE_GETTIMEOFDAY=ON", "-DHAVE_STRDUP=ON",
    ]
    jobs = os.environ.get("GPSATT_JOBS", str(os.cpu_count() or 2))
    say(f"building {os.path.basename(src)} for the Cortex-M7 into {prefix}")
    subprocess.run(["cmake", "-S", src, "-B", bdir, "-G", "Unix Makefiles", *cache],
                   check=True, stdout=subprocess.DEVNULL)
    subprocess.run(["cmake", "--build", bdir, "-j", jobs], check=True, stdout=subprocess.DEVNULL)
    subprocess.run(["cmake", "--install", bdir], check=True, stdout=subprocess.DEVNULL)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--work", required=True)
    ap.add_argument("--prefix", required=True)
    ap.add_argument("--toolchain", required=True)
    a = ap.parse_args()
    libs = [os.path.join(a.prefix, "lib", n) for n in ("libCppUTest.a", "libCppUTestExt.a")]
    if all(os.path.isfile(l) for l in libs):
        return 0
    os.makedirs(a.work, exist_ok=True)
    try:
        src = fetch_source(os.path.abspath(a.work))
        build(src, os.path.abspath(a.work), os.path.abspath(a.prefix), os.path.abspath(a.toolchain))
    except subprocess.CalledProcessError as e:
        say(f"failed: {' '.join(e.cmd)} (exit {e.returncode})")
        return 1
    if not all(os.path.isfile(l) for l in libs):
        say("the build did not install libCppUTest.a and libCppUTestExt.a")
        return 1
    say("done")
    return 0


if __name__ == "__main__":
    sys.exit(main())
