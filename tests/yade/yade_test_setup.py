"""What every YADE cross-check test starts with: the shearperm binary from the command line, a
skip (exit 77, ctest SKIP_RETURN_CODE) when yade is not on PATH, the repository root and a fresh
work directory."""
import os
import shutil
import sys
import tempfile


def setup(name):
    """Returns (binary, here, root, work) for test `name`; exits 77 without yade."""
    binary = sys.argv[1]
    if shutil.which("yade") is None:
        print("yade is not on PATH (scripts/install-deps.sh installs it): skipped")
        sys.exit(77)
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.normpath(os.path.join(here, "..", ".."))
    return binary, here, root, tempfile.mkdtemp(prefix=f"shearperm-yade-{name}-")
