"""Quasi-static check of the shear rate (issue 5): the small scene sheared at the default I = 1e-3 and at
half of it, I = 5e-4, must give the same stress ratio within the sample's own scatter: peak within 5% and
the mean ratio from 2% strain to the end (12%) within 5%. Labelled slow (two full runs). Prints the figures.
Run by ctest with the shearperm binary as argument."""
import csv
import json
import os
import subprocess
import sys
import tempfile

binary = sys.argv[1]
scene = os.path.join(os.path.dirname(os.path.abspath(__file__)), "small.toml")
work = tempfile.mkdtemp(prefix="shearperm-inertial-")
result = {}
for inertial in (1e-3, 5e-4):
    out = os.path.join(work, f"I{inertial}")
    res = subprocess.run([binary, "--quiet", "shear", scene, "-o", out, "--set", f"shear.inertial_number={inertial}"],
                         capture_output=True, text=True, timeout=3000)
    if res.returncode != 0:
        print(f"I = {inertial}: failed: {res.stderr}")
        sys.exit(1)
    s = json.load(open(os.path.join(out, "summary.json")))["strength"]
    with open(os.path.join(out, "history.csv")) as f:
        rows = [r for r in csv.DictReader(l for l in f if not l.startswith("#"))]
    ratios = [float(r["stress_ratio"]) for r in rows if float(r["strain"]) >= 0.02]
    result[inertial] = (s["peak_stress_ratio"], sum(ratios) / len(ratios), s["final_volumetric_strain"])
    print(f"I = {inertial:g}: peak ratio {s['peak_stress_ratio']:.4f} at {s['peak_strain']:.4f}, mean ratio 2-12% {result[inertial][1]:.4f}, "
          f"volumetric strain {s['final_volumetric_strain']:.4f}")
(p2, m2, _), (p1, m1, _) = result[1e-3], result[5e-4]
ok = abs(p1 / p2 - 1) < 0.05 and abs(m1 / m2 - 1) < 0.05
print(f"halving I: peak ratio changes {100 * (p1 / p2 - 1):+.2f}%, mean ratio {100 * (m1 / m2 - 1):+.2f}%: {'ok' if ok else 'FAILED'}")
sys.exit(0 if ok else 1)
