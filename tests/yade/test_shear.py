"""The simple shear test of `shearperm shear` against YADE 2023.02a on the same compacted assembly:
tests/shear/small.toml (2,197 grains: summary.json's "grains" and RUN/packing.csv) with
run.tangential = "mindlin" (YADE's tangential law) and shear.strain = 0.06, then
yade_scripts/crosscheck.py (which runs yade_scripts/simple_shear.py on RUN/packing.csv with
RUN/scene.json: the same platens, servo, dt, rate, damping C = beta sqrt(m* k_n) on both
components). Bounds, ~3x the measured YADE - shearperm (2026-12-20, this test's run): peak stress
ratio within 1.5% (relative; measured +0.55%), residual within 1.5% (-0.46%), initial shear
stiffness within 3% (+0.92%), porosity within 1.5e-3 at each 1% strain (measured 4.7e-4 at 6%,
<= 3.7e-5 up to 5%). crosscheck.py's own looser bounds (5%, 0.005) are printed, not used. The compaction is run with faster settings than small.toml's (as
tests/yade/compaction.toml: gas 400/s, I = 4e-3, kinetic/elastic 1e-4) to keep the test within
5 minutes: only its packing matters here, and both codes shear the same one.
Run by ctest with the shearperm binary as argument (label crosscheck); exits 77 (skipped) when
yade is not on PATH."""
import json
import os
import shutil
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from yade_test_setup import setup  # noqa: E402

binary, here, root, work = setup("shear")
run = os.path.join(work, "run")
# the step_fraction servo: the YADE script emulates that law (the impedance law's Voigt modulus would
# cost YADE's Python a sweep of every interaction every 20 steps)
sets = ['run.tangential="mindlin"', 'shear.servo="step_fraction"', "shear.strain=0.06",
        "compaction.gas_rate=400", "compaction.inertial_number=4e-3", "compaction.max_kinetic_to_elastic=1e-4"]

t0 = time.time()
cmd = [binary, "shear", os.path.join(root, "tests", "shear", "small.toml"), "-o", run] + [a for s in sets for a in ("--set", s)]
res = subprocess.run(cmd, capture_output=True, text=True, timeout=900, env=dict(os.environ, OMP_NUM_THREADS="1"))
if res.returncode != 0:
    raise SystemExit("shearperm shear failed: " + res.stderr[-2000:])
print(f"shearperm shear (compaction + shear to 6%): {time.time() - t0:.1f} s")

t0 = time.time()
report_path = os.path.join(work, "crosscheck.json")
# in a session of its own: on a timeout the whole group goes, not only crosscheck.py (its yade child
# ran on, orphaned, for 16 minutes after a timeout on a loaded machine)
proc = subprocess.Popen([sys.executable, os.path.join(root, "yade_scripts", "crosscheck.py"), run, "-o", report_path], stdout=subprocess.PIPE,
                        stderr=subprocess.STDOUT, text=True, start_new_session=True)
try:
    output, _ = proc.communicate(timeout=900)
except subprocess.TimeoutExpired:
    os.killpg(proc.pid, signal.SIGKILL)
    proc.communicate()
    raise SystemExit(f"crosscheck.py (YADE's shear) ran past 900 s and was killed with its children; work directory {work}")
if proc.returncode != 0 or not os.path.exists(report_path):
    raise SystemExit("crosscheck.py failed: " + output[-3000:])
print(f"crosscheck.py (YADE shear to 6%): {time.time() - t0:.1f} s")
with open(report_path) as f:
    rep = json.load(f)
ours, theirs, agree = rep["shearperm"], rep["yade"], rep["agreement"]
for k in ("initial_shear_stiffness_Pa", "peak_stress_ratio", "peak_strain", "residual_stress_ratio", "max_volumetric_strain",
          "final_volumetric_strain", "coordination", "sliding_fraction", "shear_loop_s", "particle_steps_per_s"):
    print(f"{k}: shearperm {ours[k]}, YADE {theirs[k]}")
print("porosity YADE - shearperm at each 1%: " + ", ".join(f"{k}: {v:+.5f}" for k, v in sorted(agree["porosity_diff_every_1pct"].items())))
# ~3x the measured differences (see the docstring); crosscheck.py's 5% / 0.005 were 9x and 10x them
BOUNDS = {"peak_stress_ratio_rel": 0.015, "residual_stress_ratio_rel": 0.015, "initial_shear_stiffness_rel": 0.03, "porosity_max_abs_diff": 1.5e-3}
failures = []
if len(agree["porosity_diff_every_1pct"]) < 7:
    failures.append(f"porosity compared at {sorted(agree['porosity_diff_every_1pct'])} only, not every 1% to 6%")
for key, bound in BOUNDS.items():
    value = agree[key]
    print(f"{key}: {value:+.3e} (bound {bound:g})" if value is not None else f"{key}: missing")
    if value is None or not abs(value) <= bound:
        failures.append(f"{key} = {value} beyond {bound}")
print(f"crosscheck.py's bounds: {rep['bounds']}")
if failures:
    print("\n".join(failures))
    sys.exit(1)
shutil.rmtree(work, ignore_errors=True)
print("shearperm's simple shear (Mindlin) agrees with YADE's within the bounds")
