"""The simple shear test of `shearperm shear` against YADE 2023.02a on the same compacted assembly:
tests/shear/small.toml (~2,200 grains) with run.tangential = "mindlin" (YADE's tangential law) and
shear.strain = 0.06, then yade_scripts/crosscheck.py (which runs yade_scripts/simple_shear.py on
RUN/packing.csv with RUN/scene.json: the same platens, servo, dt, rate, damping C = beta sqrt(m* k_n)
on both components). Bounds: peak and residual stress ratio within 5%, porosity within 0.005 at
each 1% strain. The compaction is run with faster settings than small.toml's (as
tests/yade/compaction.toml: gas 400/s, I = 4e-3, kinetic/elastic 1e-4) to keep the test within
5 minutes: only its packing matters here, and both codes shear the same one.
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

binary, here, root, work = setup("shear")
run = os.path.join(work, "run")
sets = ['run.tangential="mindlin"', "shear.strain=0.06",
        "compaction.gas_rate=400", "compaction.inertial_number=4e-3", "compaction.max_kinetic_to_elastic=1e-4"]

t0 = time.time()
cmd = [binary, "shear", os.path.join(root, "tests", "shear", "small.toml"), "-o", run] + [a for s in sets for a in ("--set", s)]
res = subprocess.run(cmd, capture_output=True, text=True, timeout=900, env=dict(os.environ, OMP_NUM_THREADS="1"))
if res.returncode != 0:
    raise SystemExit("shearperm shear failed: " + res.stderr[-2000:])
print(f"shearperm shear (compaction + shear to 6%): {time.time() - t0:.1f} s")

t0 = time.time()
report_path = os.path.join(work, "crosscheck.json")
res = subprocess.run([sys.executable, os.path.join(root, "yade_scripts", "crosscheck.py"), run, "-o", report_path], capture_output=True,
                     text=True, timeout=900)
if res.returncode != 0 or not os.path.exists(report_path):
    raise SystemExit("crosscheck.py failed: " + (res.stdout + res.stderr)[-3000:])
print(f"crosscheck.py (YADE shear to 6%): {time.time() - t0:.1f} s")
with open(report_path) as f:
    rep = json.load(f)
ours, theirs, agree = rep["shearperm"], rep["yade"], rep["agreement"]
for k in ("initial_shear_stiffness_Pa", "peak_stress_ratio", "peak_strain", "residual_stress_ratio", "max_volumetric_strain",
          "final_volumetric_strain", "coordination", "sliding_fraction", "shear_loop_s", "particle_steps_per_s"):
    print(f"{k}: shearperm {ours[k]}, YADE {theirs[k]}")
print("porosity YADE - shearperm at each 1%: " + ", ".join(f"{k}: {v:+.5f}" for k, v in sorted(agree["porosity_diff_every_1pct"].items())))
print(f"peak ratio {agree['peak_stress_ratio_rel']:+.2%}, residual ratio {agree['residual_stress_ratio_rel']:+.2%} (bounds 5%)")
bounds = rep["bounds"]
if not isinstance(bounds, dict) or not bounds.get("all"):
    print(f"bounds: {bounds}")
    sys.exit(1)
shutil.rmtree(work, ignore_errors=True)
print("shearperm's simple shear (Mindlin) agrees with YADE's within the bounds")
