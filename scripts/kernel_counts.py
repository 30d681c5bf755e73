#!/usr/bin/python3
"""Deterministic cost counts of the nightly kernels under Valgrind (callgrind).

  kernel_counts.py run [--driver PATH] [--out COUNTS.json] [--no-cache-sim] [REGEX]
      Runs build/bench/rappids_counts (bench/micro/count_main.cpp: each kernel
      a fixed number of units after one warm-up unit) under callgrind and
      writes per kernel the instruction count per unit (Ir) and, with the
      cache simulation (default on), the simulated cache misses per unit
      (I1mr, D1mr, D1mw first level; ILmr, DLmr, DLmw last level). The
      simulated caches are fixed (32 KiB 8-way I1 and D1, 8 MiB 16-way LL,
      64 B lines) instead of Valgrind's guess of the host's, so that the
      counts are the same on every x86-64 machine with the same binaries.
      Only the main thread is counted (--separate-threads=yes).
  kernel_counts.py check [--driver PATH] [--baseline COUNTS.json] [--tolerance 0.01] [REGEX]
      run, then compare with the committed counts (default
      results/baselines/counts.json; see nightly_compare.py counts): what CI runs.
      Exit status 0 same, 1 a kernel's Ir changed by more than the tolerance, 2 bad input.

Hardware counters (perf stat -e instructions,cycles,cache-misses) would be
the usual source of such figures; these virtual machines do not expose them
(perf reports <not supported>), hence the simulation. Counts depend on the
compiler, the libraries (Embree, libm, libstdc++) and on what Valgrind's
emulated CPU reports (no AVX-512 under Valgrind 3.19: Embree picks AVX2), not
on the machine's speed or load.
"""

import argparse
import datetime
import glob
import json
import os
import platform
import re
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
SCHEMA = "rappids-bench.kernel-counts.v1"
EXIT_OK, EXIT_REGRESSION, EXIT_BAD_INPUT = 0, 1, 2
CACHES = ["--I1=32768,8,64", "--D1=32768,8,64", "--LL=8388608,16,64"]


class BadInput(Exception):
    pass


def default_driver():
    build = os.environ.get("RAPPIDS_BUILD_DIR", os.path.join(ROOT, "build"))
    return os.path.join(build, "bench", "rappids_counts")


def parse_dump(path):
    """(name, {event: count}) of one callgrind dump written at a client request."""
    name, events, summary = None, None, None
    with open(path, "r", encoding="utf-8", errors="replace") as f:
        for line in f:
            if line.startswith("desc: Trigger: Client Request: "):
                name = line[len("desc: Trigger: Client Request: "):].strip()
            elif line.startswith("events:"):
                events = line.split()[1:]
            elif line.startswith("summary:"):
                summary = [int(v) for v in line.split()[1:]]
    if name is None:
        return None, None  # program-termination dump
    if events is None or summary is None:
        raise BadInput(f"{path}: callgrind dump without events or summary")
    summary += [0] * (len(events) - len(summary))
    return name, dict(zip(events, summary))


def git_commit():
    try:
        out = subprocess.run(["git", "-C", ROOT, "rev-parse", "HEAD"], capture_output=True, text=True, check=True)
        dirty = subprocess.run(["git", "-C", ROOT, "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True).stdout.strip()
        return out.stdout.strip() + ("-dirty" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def run_counts(driver, regex=".*", cache_sim=True):
    """{"schema", "provenance", "kernels": {name: {"units", "Ir", ...per unit}}}."""
    if shutil.which("valgrind") is None:
        raise BadInput("valgrind not found (Debian: apt-get install valgrind; scripts/install-deps does)")
    if not os.access(driver, os.X_OK):
        raise BadInput(f"{driver}: no such executable (build the rappids_counts target)")
    listing = subprocess.run([driver, "--list", regex], capture_output=True, text=True)
    if listing.returncode != 0:
        raise BadInput(f"{driver} --list: {listing.stderr.strip()}")
    units = {}
    for line in listing.stdout.splitlines():
        name, n = line.rsplit(" ", 1)
        units[name] = int(n)
    if not units:
        raise BadInput(f"{driver}: no kernel matches {regex!r}")
    with tempfile.TemporaryDirectory(prefix="rappids-counts-") as tmp:
        out_file = os.path.join(tmp, "cg.out")
        cmd = ["valgrind", "--tool=callgrind", "--instr-atstart=no", "--separate-threads=yes",
               "--dump-instr=no", "--compress-strings=no", "--compress-pos=no",
               f"--callgrind-out-file={out_file}"]
        cmd += (["--cache-sim=yes"] + CACHES) if cache_sim else ["--cache-sim=no"]
        p = subprocess.run(cmd + [driver, regex], capture_output=True, text=True)
        if p.returncode != 0:
            raise BadInput(f"valgrind {driver} failed ({p.returncode}): {p.stderr[-2000:]}")
        counts = {}
        # Thread 1 (the main thread) only: files cg.out.<dump>-01.
        for path in glob.glob(out_file + ".*-01"):
            name, ev = parse_dump(path)
            if name is None:
                continue
            if name not in units:
                raise BadInput(f"{path}: dump of unknown kernel {name!r}")
            n = units[name]
            counts[name] = {"units": n, **{k: v / n for k, v in ev.items() if k not in ("Dr", "Dw")}}
        missing = sorted(set(units) - set(counts))
        if missing:
            raise BadInput(f"valgrind {driver}: no counts for {', '.join(missing)}")
    vg = subprocess.run(["valgrind", "--version"], capture_output=True, text=True).stdout.strip()
    return {"schema": SCHEMA,
            "provenance": {"commit": git_commit(), "date": datetime.datetime.now(datetime.timezone.utc)
                           .replace(microsecond=0).isoformat(), "host": platform.node(),
                           "valgrind": vg, "driver": os.path.relpath(driver, ROOT) if driver.startswith(ROOT)
                           else driver, "cache_sim": cache_sim, "caches": CACHES if cache_sim else []},
            "kernels": dict(sorted(counts.items()))}


def _parser():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="command", required=True)
    for name in ("run", "check"):
        sp = sub.add_parser(name)
        sp.add_argument("regex", nargs="?", default=".*", help="kernels to count (default all)")
        sp.add_argument("--driver", default=default_driver(), help="rappids_counts binary")
        sp.add_argument("--no-cache-sim", action="store_true", help="instruction counts only (faster)")
        sp.add_argument("--out", help="write the counts (JSON) here")
    c = sub.choices["check"]
    c.add_argument("--baseline", default=os.path.join(ROOT, "results", "baselines", "counts.json"))
    c.add_argument("--tolerance", type=float, default=0.01, help="relative Ir change that fails (default 0.01)")
    return p


def main(argv=None):
    args = _parser().parse_args(argv)
    try:
        doc = run_counts(args.driver, args.regex, cache_sim=not args.no_cache_sim)
    except BadInput as e:
        print(f"kernel_counts: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    text = json.dumps(doc, indent=1) + "\n"
    if args.out:
        with open(args.out, "w") as f:
            f.write(text)
    if args.command == "run":
        if not args.out:
            sys.stdout.write(text)
        return EXIT_OK
    sys.path.insert(0, HERE)
    import nightly_compare as nc
    report = nc.Report()
    try:
        nc.compare_counts(nc.load_counts(args.baseline), doc["kernels"], args.tolerance, report,
                          only=set(doc["kernels"]))
    except nc.BadInput as e:
        print(f"kernel_counts: bad input: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    report.print()
    return EXIT_REGRESSION if report.regressions else EXIT_OK


if __name__ == "__main__":
    sys.exit(main())
