"""Shared check of the command-line error contract (docs/cli.md): bad input exits with code 2 (the
contract's one code for it, argument errors included) and prints exactly one line on stderr, which
names what it must."""


def our_lines(res):
    """The lines of stderr that are shearperm's own (under mpirun, the launcher adds its notices)."""
    return [l for l in res.stderr.splitlines() if l.startswith("shearperm:")]


def one_line_failure(label, res, must_mention, code=2):
    """The problems with `res` (a subprocess.CompletedProcess) as a list of strings; `code` is the
    exit code it must have (2 for bad input, 1 for a failure of the environment)."""
    problems = []
    lines = [l for l in res.stderr.splitlines() if l.strip()]
    if res.returncode != code:
        problems.append(f"{label}: exit code {res.returncode}, not {code}")
    if len(lines) != 1:
        problems.append(f"{label}: {len(lines)} stderr lines: {res.stderr!r}")
    elif must_mention not in lines[0]:
        problems.append(f"{label}: stderr {lines[0]!r} does not mention {must_mention!r}")
    return problems


def history_without_wall(path):
    """history.csv's rows without the wall-time column (the one a resumed run may differ in)."""
    import csv
    with open(path) as f:
        return [{k: v for k, v in r.items() if k != "wall_s"}
                for r in csv.DictReader(l for l in f if not l.startswith("#"))]


def kill_once_written(args, env, path, timeout=300, poll=0.002):
    """Starts `args` and SIGKILLs it as soon as `path` exists (or it ends, or `timeout` s pass)."""
    import os
    import signal
    import subprocess
    import time
    proc = subprocess.Popen(args, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + timeout
    while time.time() < deadline and not os.path.exists(path) and proc.poll() is None:
        time.sleep(poll)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
