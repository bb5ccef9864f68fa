"""Shared check of the command-line error contract (docs/cli.md): bad input exits with code 2 (the
contract's one code for it, argument errors included) and prints exactly one line on stderr, which
names what it must."""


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
