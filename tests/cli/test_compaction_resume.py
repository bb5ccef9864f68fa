"""`shearperm shear --resume` after a SIGKILL during the compaction: the run continues from
RUN/compaction.bin and writes the same packing.csv (byte for byte), compaction.json (wall time
aside) and shear history.csv (wall column aside) as an uninterrupted run, and removes the
compaction checkpoint. On the 565-grain box of test_shear_resume.py, with a checkpoint every 500
compaction steps. Run by ctest with the shearperm binary as argument."""
import json
import os
import shutil
import subprocess
import sys
import tempfile

from cli_checks import history_without_wall, kill_once_written

binary = sys.argv[1]
here = os.path.dirname(os.path.abspath(__file__))
small = os.path.join(here, "..", "shear", "small.toml")
work = tempfile.mkdtemp(prefix="shearperm-compaction-resume-")
failures = []
env = dict(os.environ, OMP_NUM_THREADS="1")
box = ("--set", "packing.size=[6e-3,10e-3,6e-3]",
       "--set", "compaction.max_unbalanced=1e-2", "--set", "compaction.max_kinetic_to_elastic=1e-4",
       "--set", "compaction.hold_steps=200", "--set", "run.compaction_checkpoint_every=500",
       "--set", "shear.strain=0.02")


def run(*args):
    return subprocess.run([binary, *args], capture_output=True, text=True, timeout=600, env=env)


history = history_without_wall


def compaction(path):
    with open(path) as f:
        j = json.load(f)
    j.pop("wall_s", None)
    return j


def read(path):
    with open(path, "rb") as f:
        return f.read()


ref = os.path.join(work, "ref")
res = run("shear", small, "-o", ref, *box)
if res.returncode != 0:
    failures.append(f"reference run rc {res.returncode}: {res.stderr.strip()[-300:]}")
killed = os.path.join(work, "killed")
checkpoint = os.path.join(killed, "compaction.bin")
kill_once_written([binary, "shear", small, "-o", killed, *box], env, checkpoint, poll=0.002)
if not os.path.exists(checkpoint) or os.path.exists(os.path.join(killed, "packing.csv")):
    failures.append(f"not killed during the compaction (checkpoint {os.path.exists(checkpoint)}, "
                    f"packing.csv {os.path.exists(os.path.join(killed, 'packing.csv'))})")
elif not failures:
    res = run("shear", small, "-o", killed, *box, "--resume")
    if res.returncode != 0:
        failures.append(f"--resume failed: {res.stderr.strip()[-300:]}")
    else:
        if read(os.path.join(ref, "packing.csv")) != read(os.path.join(killed, "packing.csv")):
            failures.append("resumed packing.csv differs")
        if compaction(os.path.join(ref, "compaction.json")) != compaction(os.path.join(killed, "compaction.json")):
            failures.append("resumed compaction.json differs (wall time aside)")
        a, b = history(os.path.join(ref, "history.csv")), history(os.path.join(killed, "history.csv"))
        if a != b or not a:
            failures.append(f"the shear after the resumed compaction has another history ({len(a)} vs {len(b)} rows)")
        if os.path.exists(checkpoint):
            failures.append("compaction.bin left after the compaction completed")

# a checkpoint of another scene is refused with one line naming what to do
if not failures:
    other = os.path.join(work, "other")
    os.makedirs(other)
    shutil.copy(os.path.join(work, "ref", "packing.csv"), other)  # no compaction.json: the compaction runs again
    with open(os.path.join(other, "compaction.bin"), "wb") as f:
        f.write(b"SPCOMPK1" + b"\0" * 8)
    res = run("shear", small, "-o", other, *box, "--resume")
    lines = res.stderr.strip().splitlines()
    if res.returncode != 2 or len(lines) != 1 or "compaction.bin" not in lines[0]:
        failures.append(f"a foreign compaction.bin: rc {res.returncode}, stderr {res.stderr.strip()[-300:]!r}")

shutil.rmtree(work, ignore_errors=True)
if failures:
    print("\n".join(failures))
    sys.exit(1)
print("shear --resume during the compaction: all checks passed")
