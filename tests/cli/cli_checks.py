"""Shared check of the command-line error contract (docs/cli.md): a failed run exits non-zero and
prints exactly one line on stderr, which names what it must."""


def one_line_failure(label, res, must_mention):
    """The problems with `res` (a subprocess.CompletedProcess) as a list of strings."""
    problems = []
    lines = [l for l in res.stderr.splitlines() if l.strip()]
    if res.returncode == 0:
        problems.append(f"{label}: exit code 0")
    if len(lines) != 1:
        problems.append(f"{label}: {len(lines)} stderr lines: {res.stderr!r}")
    elif must_mention not in lines[0]:
        problems.append(f"{label}: stderr {lines[0]!r} does not mention {must_mention!r}")
    return problems
