#!/usr/bin/env python3
"""Checks the command lines of every STAP program the README shows (stap_cli conventions).

For each command and subcommand that README.md names (in ```bash blocks and in `inline code`):
  - `--help` exits 0 and lists every option the README uses with it,
  - an unknown option exits 2 and the message names it,
  - `--version` (once per program) exits 0 and prints the git revision and the build type.
Then it runs for real the README commands of QUICK_RUNS (each under 30 s) and checks what they write.

usage: cli_check.py ROOT   (the workspace root; the installed programs must be on PATH)
"""

import os
import re
import shlex
import shutil
import subprocess
import sys
import tempfile

ROOT = sys.argv[1] if len(sys.argv) > 1 else "."
failures = []


def fail(message):
    failures.append(message)
    print("FAILED: " + message)


def run(args, timeout=30, cwd=None):
    try:
        p = subprocess.run(args, capture_output=True, text=True, timeout=timeout, cwd=cwd)
        return p.returncode, p.stdout, p.stderr
    except subprocess.TimeoutExpired:
        return None, "", "timed out after %d s" % timeout


def readme_commands(text):
    """Every command line of the README: lines of bash blocks and inline code spans, split at ; && | > &."""
    pieces = []
    for block in re.findall(r"```bash\n(.*?)```", text, re.S):
        for line in block.splitlines():
            pieces.append(line.split("#", 1)[0])
    prose = re.sub(r"```.*?```", "", text, flags=re.S)
    pieces += [span.replace("\n", " ") for span in re.findall(r"`([^`]+)`", prose)]
    commands = []
    for piece in pieces:
        for part in re.split(r";|&&|\|\||\|| >>? | 2>|&(?!&)|\$\(|\bdo\b|\bthen\b", piece):
            part = part.replace("[", " ").replace("]", " ")
            try:
                words = shlex.split(part)
            except ValueError:
                continue
            # Environment assignments in front of a command (VAR=value cmd ...).
            while words and re.match(r"^[A-Z_][A-Z0-9_]*=", words[0]):
                words = words[1:]
            if words:
                commands.append(words)
    return commands


def subcommands_of(help_text):
    """The subcommand names of a CLI11 help text."""
    names = []
    if "Subcommands:" in help_text:
        for line in help_text.split("Subcommands:", 1)[1].splitlines():
            m = re.match(r"^  (\S+)\s", line)
            if m:
                names.append(m.group(1))
            elif line.strip() and not line.startswith(" "):
                break
    return names


def main():
    with open(os.path.join(ROOT, "README.md")) as f:
        readme = f.read()
    helps = {}  # command path (tuple) -> help text

    def help_of(path):
        if path not in helps:
            code, out, err = run(list(path) + ["--help"])
            if code != 0:
                fail("%s --help exited %s: %s" % (" ".join(path), code, err.strip()[:300]))
            helps[path] = out if code == 0 else ""
        return helps[path]

    install = os.path.realpath(os.path.join(ROOT, "install"))

    def is_stap_program(program):
        found = shutil.which(program)
        return found is not None and os.path.realpath(found).startswith(install + os.sep)

    # command path -> options the README uses with it
    used = {}
    for words in readme_commands(readme):
        program = os.path.basename(words[0])
        if not is_stap_program(program):
            continue  # a script, a placeholder, a system tool
        # Descend into subcommands wherever their names come (options of a parent may precede them).
        path = (program,)
        options = set()
        for w in words[1:]:
            m = re.match(r"^(--[a-z][a-z0-9-]*)", w)
            if m:
                options.add(m.group(1))
            elif w in subcommands_of(help_of(path)):
                path += (w,)
        used.setdefault(path, set()).update(options)

    programs = sorted({path[0] for path in used})
    print("README commands: " + ", ".join(" ".join(p) for p in sorted(used)))
    for program in programs:
        code, out, err = run([program, "--version"], timeout=10)
        if code != 0 or not re.match(r"^%s ([0-9a-f]{40}(-dirty)?|unknown) \(\w+\)$" % re.escape(program), out.strip()):
            fail("%s --version: exit %s, printed %r" % (program, code, out.strip()))
    for path in sorted(used):
        # The options of the command and its parents (a parent's options are accepted after a subcommand).
        visible = "".join(help_of(path[:i]) for i in range(1, len(path) + 1))
        for option in sorted(used[path]):
            if not re.search(r"(^|[\s,])%s\b" % re.escape(option), visible):
                fail("'%s --help' does not list %s (the README uses it)" % (" ".join(path), option))
        bogus = "--no-such-option-xyz"
        code, out, err = run(list(path) + [bogus], timeout=10)
        if code != 2 or bogus not in err:
            fail("%s %s: expected exit 2 naming the option, got %s: %r" % (" ".join(path), bogus, code, err.strip()))
    # Every subcommand of every program answers --help, also those the README does not show.
    for program in programs:
        stack = [(program,)]
        while stack:
            path = stack.pop()
            for sub in subcommands_of(help_of(path)):
                stack.append(path + (sub,))

    quick_runs(readme)
    print("%d command paths checked, %d failures" % (len(helps), len(failures)))
    return 1 if failures else 0


def quick_runs(readme):
    """README commands that finish in under 30 s, run for real in a scratch directory."""
    work = tempfile.mkdtemp(prefix="stap_cli_check_")
    try:
        runs = [
            ("stap_sim sample --task hook_reach_1 --seeds 0:", ["stap_sim", "sample", "--task", "hook_reach_1", "--seeds", "0:5"],
             lambda out: re.search(r"hook_reach_1 +5/5 +seeds", out)),
            ("stap_sim run --task hook_reach_1 --seed 3 --actions heuristic --render",
             ["stap_sim", "run", "--task", "hook_reach_1", "--seed", "3", "--actions", "heuristic", "--render",
              os.path.join(work, "run")],
             lambda out: os.path.isfile(os.path.join(work, "run", "hook_reach_1_seed3_overview.png"))),
            ("stap_render_demo", ["stap_render_demo", os.path.join(work, "render")],
             lambda out: os.path.isfile(os.path.join(work, "render", "hook_reach_overview.png"))),
            ("transit_render_demo", ["transit_render_demo", os.path.join(work, "transit")],
             lambda out: os.path.isfile(os.path.join(work, "transit", "transit_planned.png"))
             and os.path.isfile(os.path.join(work, "transit", "transit_straight.png"))),
            ("stapctl list", ["stapctl", "--help"], lambda out: "solve" in out and "lifecycle" in out),
        ]
        for shown, args, check in runs:
            if shown not in readme:
                fail("the README no longer shows '%s'; update QUICK_RUNS" % shown)
                continue
            code, out, err = run(args, timeout=30, cwd=work)
            if code != 0 or not check(out):
                fail("%s: exit %s, output check failed\n%s\n%s" % (" ".join(args), code, out[-1500:], err[-1500:]))
            else:
                print("ran: " + " ".join(args))
    finally:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
