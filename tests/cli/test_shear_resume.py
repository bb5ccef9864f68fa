"""`shearperm shear --resume`: a run killed once a checkpoint exists and continued writes the same
history (wall time aside), the same profile_history.csv and the same snapshot files as an
uninterrupted run, and removes its checkpoint.
On a 565-grain box cut from tests/shear/small.toml with looser compaction stopping tests (the
resume path does not depend on how well the packing is relaxed, and three full compactions of the
small scene would cost minutes). Run by ctest with the shearperm binary as argument."""
import os
import shutil
import subprocess
import sys
import tempfile

from cli_checks import history_without_wall, kill_once_written

binary = sys.argv[1]
here = os.path.dirname(os.path.abspath(__file__))
small = os.path.join(here, "..", "shear", "small.toml")
work = tempfile.mkdtemp(prefix="shearperm-resume-")
failures = []
env = dict(os.environ, OMP_NUM_THREADS="1")
box = ("--set", "packing.size=[6e-3,10e-3,6e-3]",
       "--set", "compaction.max_unbalanced=1e-2", "--set", "compaction.max_kinetic_to_elastic=1e-4",
       "--set", "compaction.hold_steps=200",
       "--set", "shear.strain=0.03", "--set", "run.checkpoint_every=2000", "--set", "run.profile_every=250")


def run(*args):
    return subprocess.run([binary, *args], capture_output=True, text=True, timeout=600, env=env)


history = history_without_wall


ref = os.path.join(work, "ref")
res = run("shear", small, "-o", ref, *box)
killed = os.path.join(work, "killed")
checkpoint = os.path.join(killed, "checkpoint.bin")
kill_once_written([binary, "shear", small, "-o", killed, *box], env, checkpoint, poll=0.005)
if res.returncode != 0 or not os.path.exists(checkpoint):
    failures.append(f"reference run rc {res.returncode} ({res.stderr.strip()[-200:]}), "
                    f"checkpoint present {os.path.exists(checkpoint)}")
else:
    res = run("shear", small, "-o", killed, *box, "--resume")
    if res.returncode != 0:
        failures.append(f"--resume failed: {res.stderr}")
    else:
        a, b = history(os.path.join(ref, "history.csv")), history(os.path.join(killed, "history.csv"))
        if a != b:
            failures.append(f"resumed history differs ({len(a)} vs {len(b)} rows)")
        waves = [open(os.path.join(d, "profile_history.csv"), "rb").read() if os.path.exists(os.path.join(d, "profile_history.csv")) else b""
                 for d in (ref, killed)]
        if not waves[0] or waves[0] != waves[1]:
            failures.append(f"resumed profile_history.csv differs or is empty ({len(waves[0])} and {len(waves[1])} bytes)")
        names = sorted(os.listdir(os.path.join(ref, "snapshots")))
        if names != sorted(os.listdir(os.path.join(killed, "snapshots"))) or not names:
            failures.append(f"resumed run wrote other snapshot files than the uninterrupted one ({len(names)} there)")
        for name in names:  # every snapshot (grains, contacts, .vtp), before and after the kill
            path = os.path.join("snapshots", name)
            if os.path.exists(os.path.join(killed, path)) and \
                    open(os.path.join(ref, path), "rb").read() != open(os.path.join(killed, path), "rb").read():
                failures.append(f"resumed {path} differs")
        if os.path.exists(checkpoint):
            failures.append("checkpoint left after the run completed")

shutil.rmtree(work, ignore_errors=True)
if failures:
    print("\n".join(failures))
    sys.exit(1)
print("shear --resume: all checks passed")
