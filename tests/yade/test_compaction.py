"""The frictionless isotropic compaction of `shearperm shear --compaction-only` against YADE 2023.02a
(yade_scripts/compaction.py: the same sparse grains RUN/sparse.csv and settings RUN/scene.json,
PeriTriaxController with stressMask 7) on tests/yade/compaction.toml (1,545 grains, RUN/sparse.csv; faster rates
than the paper's so that YADE finishes in a few minutes, the same in both codes). Bounds, from the
run of 2026-12-20 (YADE - shearperm): porosity within 0.003 (measured +0.00135; kept, 2.2x),
mechanical coordination (rattlers with < 4 contacts removed repeatedly) within 0.03 (was 0.1;
measured +0.010), each normal stress against the target mean stress: shearperm's within its
stress_tolerance 1% (measured -0.39%..+0.53%; 3x that would be looser than the stop test),
YADE's within 4e-4 (measured <= 1.3e-4 of it).
Prints both states, the unbalanced force, kinetic/elastic energy and the wall times.
Run by ctest with the shearperm binary as argument (label crosscheck); exits 77 (skipped) when
yade is not on PATH."""
import json
import os
import shutil
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from yade_test_setup import setup  # noqa: E402

binary, here, root, work = setup("compaction")
run = os.path.join(work, "run")

t0 = time.time()
res = subprocess.run([binary, "shear", os.path.join(here, "compaction.toml"), "-o", run, "--compaction-only"], capture_output=True, text=True,
                     timeout=600, env=dict(os.environ, OMP_NUM_THREADS="1"))
if res.returncode != 0:
    raise SystemExit("shearperm shear --compaction-only failed: " + res.stderr[-2000:])
ours_wall = time.time() - t0
with open(os.path.join(run, "compaction.json")) as f:
    ours = json.load(f)

t0 = time.time()
out = os.path.join(work, "yade_compaction.json")
res = subprocess.run(["yade", "-n", "-x", "-j1", os.path.join(root, "yade_scripts", "compaction.py"), run, "-o", out], capture_output=True,
                     text=True, timeout=900, cwd=work)
if res.returncode != 0 or not os.path.exists(out):
    raise SystemExit("compaction.py failed: " + (res.stdout + res.stderr)[-2000:])
yade_wall = time.time() - t0
with open(out) as f:
    theirs = json.load(f)

keys = ("porosity", "coordination", "mechanical_coordination", "rattler_fraction", "unbalanced_force", "kinetic_to_elastic", "steps", "wall_s")
for k in keys:
    print(f"{k}: shearperm {ours[k]}, YADE {theirs[k]}")
print(f"stress_diagonal: shearperm {ours['stress_diagonal']}, YADE {theirs['stress_diagonal']}")
print(f"wall time of the commands: shearperm {ours_wall:.1f} s, YADE {yade_wall:.1f} s")
failures = []
if not theirs.get("reached"):
    failures.append(f"YADE reached no equilibrium in {theirs['steps']} steps")
dp = theirs["porosity"] - ours["porosity"]
dz = theirs["mechanical_coordination"] - ours["mechanical_coordination"]
print(f"porosity YADE - shearperm = {dp:+.5f} (bound 0.003); mechanical coordination {dz:+.4f} (bound 0.03)")
if not abs(dp) <= 0.003:
    failures.append(f"porosity differs by {dp:+.5f}")
if not abs(dz) <= 0.03:
    failures.append(f"mechanical coordination differs by {dz:+.4f}")
with open(os.path.join(here, "compaction.toml"), "rb") as f:
    import tomllib
    target = tomllib.load(f)["compaction"]["mean_stress"]
for code, state, bound in (("shearperm", ours, 0.01), ("YADE", theirs, 4e-4)):
    rel = [s / target - 1 for s in state["stress_diagonal"]]
    print(f"{code}: normal stresses / target - 1 = " + ", ".join(f"{r:+.2e}" for r in rel) + f" (bound {bound:g})")
    if len(rel) != 3 or not all(abs(r) <= bound for r in rel):
        failures.append(f"{code}'s normal stresses are {rel} off the target {target:g} Pa, beyond {bound:g}")
if failures:
    print("\n".join(failures))
    sys.exit(1)
shutil.rmtree(work, ignore_errors=True)
print("shearperm's compaction agrees with YADE's PeriTriaxController compaction")
