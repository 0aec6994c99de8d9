#!/usr/bin/env python3
"""Where the build's time goes.

  launch_scripts/build_profile.py packages [LOG_DIR]
      Wall time of each package's configure, build and install steps, from a colcon build's events log
      (default log/latest_build), longest first.
  launch_scripts/build_profile.py compile [--every N] [--compiler CXX] [--jobs J] [-- EXTRA_FLAGS...]
      Compiles every Nth translation unit of build/compile_commands.json again (object files thrown away, no
      ccache) and prints its time, the total per kind of source (library, test, fuzz, app, generated, bench)
      and the slowest. EXTRA_FLAGS are appended (e.g. -- -fsyntax-only: the front end alone).
  launch_scripts/build_profile.py headers [--every N] [--top K] [--jobs J]
      The same translation units through clang with -ftime-trace: front-end and back-end seconds, the headers
      that cost the most (inclusive of what they include, summed over the units) and the costliest template
      instantiations.

Run from the workspace after a build (compile_commands.json comes from the build). A profile compiles on all
the machine's cores, so run it on a quiet machine.
"""

import argparse
import collections
import json
import os
import re
import shlex
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor


def package_times(log_dir):
    """Seconds per (package, step) from colcon's events.log: the time from a step's command to the next event."""
    pattern = re.compile(r"^\[([\d.]+)\] \((\S+)\) (\w+)")
    steps = {}
    totals = collections.defaultdict(float)
    with open(os.path.join(log_dir, "events.log")) as events:
        for line in events:
            match = pattern.match(line)
            if not match or match.group(3) not in ("Command", "JobEnded"):
                continue
            stamp, package = float(match.group(1)), match.group(2)
            step = "end"
            if match.group(3) == "Command":
                step = "build" if "'--build'" in line else "install" if "'--install'" in line else "configure"
            if package in steps:
                previous, since = steps[package]
                totals[(package, previous)] += stamp - since
            steps[package] = (step, stamp)
    return totals


def selected_units(build_base, every):
    with open(os.path.join(build_base, "compile_commands.json")) as f:
        units = json.load(f)
    units = [u for u in units if shlex.split(u["command"])[0].endswith("++") and "cmake_pch" not in u["file"]]
    return sorted(units, key=lambda u: u["file"])[::every]


def kind_of(path):
    if "/test/" in path:
        return "test"
    if "/stap_fuzz/" in path:
        return "fuzz"
    if "/build/" in path:
        return "generated"
    if "bench" in path:
        return "bench"
    if "/stap_apps/" in path or "/tools/" in path:
        return "app"
    return "library"


def unit_command(unit, output, compiler=None, extra=()):
    """The unit's compile command writing `output`, without dependency-file flags."""
    args = shlex.split(unit["command"])
    if compiler:
        args[0] = compiler
    args[args.index("-o") + 1] = output
    for flag in ("-MF", "-MT", "-MQ"):
        while flag in args:
            del args[args.index(flag):args.index(flag) + 2]
    return [a for a in args if a not in ("-MD", "-MMD")] + list(extra)


def run_units(units, jobs, make_command):
    """Runs make_command(unit, scratch) for every unit, J at a time; yields (unit, seconds, returncode, scratch)."""
    scratch = tempfile.mkdtemp(prefix="stap_build_profile_")

    def one(indexed):
        index, unit = indexed
        out = os.path.join(scratch, "unit_%d.o" % index)
        started = time.monotonic()
        result = subprocess.run(make_command(unit, out), cwd=unit["directory"], capture_output=True)
        return unit, time.monotonic() - started, result.returncode, out

    with ThreadPoolExecutor(jobs) as pool:
        yield from pool.map(one, enumerate(units))


def command_packages(args):
    totals = package_times(args.log_dir)
    steps = collections.defaultdict(float)
    for (package, step), seconds in totals.items():
        steps[step] += seconds
    print("steps (summed over packages, s): " + ", ".join("%s %.0f" % kv for kv in sorted(steps.items()) if kv[0] != "end"))
    for (package, step), seconds in sorted(totals.items(), key=lambda kv: -kv[1]):
        if step != "end":
            print("%8.1f  %-24s %s" % (seconds, package, step))


def command_compile(args):
    units = selected_units(args.build_base, args.every)
    per_kind = collections.defaultdict(lambda: [0.0, 0])
    timings = []
    for unit, seconds, returncode, out in run_units(
            units, args.jobs, lambda u, o: unit_command(u, o, args.compiler, args.extra)):
        if os.path.exists(out):
            os.remove(out)
        if returncode:
            print("failed: " + unit["file"], file=sys.stderr)
        per_kind[kind_of(unit["file"])][0] += seconds
        per_kind[kind_of(unit["file"])][1] += 1
        timings.append((seconds, unit["file"]))
    total = sum(s for s, _ in timings)
    print("%d of every %d units: %.0f s in all (x%d: about %.0f s for the whole build's compiles)" %
          (len(timings), args.every, total, args.every, total * args.every))
    for kind, (seconds, count) in sorted(per_kind.items(), key=lambda kv: -kv[1][0]):
        print("  %-10s %4d units %7.1f s  %.2f s each" % (kind, count, seconds, seconds / count))
    print("slowest:")
    for seconds, path in sorted(timings, reverse=True)[:args.top]:
        print("  %6.2f  %s" % (seconds, path))


def command_headers(args):
    units = selected_units(args.build_base, args.every)
    flags = ["-ftime-trace", "-ftime-trace-granularity=500", "-Wno-everything"]
    headers = collections.defaultdict(float)
    templates = collections.defaultdict(float)
    phases = collections.defaultdict(float)
    for unit, _, returncode, out in run_units(
            units, args.jobs, lambda u, o: unit_command(u, o, "clang++", flags)):
        trace = os.path.splitext(out)[0] + ".json"
        if returncode or not os.path.exists(trace):
            print("failed: " + unit["file"], file=sys.stderr)
            continue
        with open(trace) as f:
            events = json.load(f)["traceEvents"]
        for event in events:
            name, seconds = event.get("name"), event.get("dur", 0) / 1e6
            if name == "Source":
                headers[event["args"]["detail"]] += seconds
            elif name in ("InstantiateClass", "InstantiateFunction"):
                templates[event["args"]["detail"][:110]] += seconds
            elif name in ("Total Frontend", "Total Backend", "Total ExecuteCompiler"):
                phases[name] += seconds
        for path in (out, trace):
            if os.path.exists(path):
                os.remove(path)
    print("%d units through clang: %.0f s in all, front end %.0f s, back end %.0f s" %
          (len(units), phases["Total ExecuteCompiler"], phases["Total Frontend"], phases["Total Backend"]))
    print("headers (inclusive s, summed over the units):")
    for path, seconds in sorted(headers.items(), key=lambda kv: -kv[1])[:args.top]:
        print("  %7.1f  %s" % (seconds, path))
    print("template instantiations (s):")
    for name, seconds in sorted(templates.items(), key=lambda kv: -kv[1])[:args.top // 2]:
        print("  %7.1f  %s" % (seconds, name))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    packages = sub.add_parser("packages", help="per-package step times of a colcon build")
    packages.add_argument("log_dir", nargs="?", default="log/latest_build")
    for name in ("compile", "headers"):
        p = sub.add_parser(name, help="time translation units again" if name == "compile" else "clang -ftime-trace")
        p.add_argument("--every", type=int, default=4, help="profile every Nth unit (default 4)")
        p.add_argument("--top", type=int, default=25, help="lines of the slowest (default 25)")
        p.add_argument("--jobs", type=int, default=os.cpu_count(), help="compiles at once (default: cores)")
        p.add_argument("--build-base", default="build", help="where compile_commands.json is (default build)")
        if name == "compile":
            p.add_argument("--compiler", help="another compiler than the build's (e.g. clang++)")
            p.add_argument("extra", nargs="*", help="flags appended to every command (after --)")
    args = parser.parse_args()
    if getattr(args, "every", 1) < 1:
        parser.error("--every must be at least 1")
    {"packages": command_packages, "compile": command_compile, "headers": command_headers}[args.command](args)


if __name__ == "__main__":
    main()
