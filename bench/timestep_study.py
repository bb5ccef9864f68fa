"""Time step against accuracy for the DEM: one shear scene run at several `run.safety` values (the
step is safety x the Rayleigh step of the smallest grain), compaction included, and tabulated
against the smallest step's run.

For each safety: the step, steps and wall time of the compaction and of the shear, the compacted
porosity and coordination, the energy-balance error (largest |balance| over the history rows,
relative to the work the platen put in by the end), peak and residual stress ratio
(residual: mean over the last quarter of the strain), dilation at the end. A run that the World
stops (non-finite energy or a broken energy balance) is a blow-up; a balance error above 1% is
drift. "within 1%" compares peak ratio, residual ratio and dilation with the smallest step's run;
the largest safety that stays within is the one the table recommends.

Usage: /usr/bin/python3 bench/timestep_study.py BUILD SCENE [--safety 0.15,0.3,0.45,0.6,0.8]
       [--threads 1] [--jobs 2] [--out bench-out/timestep] [--csv FILE]
--same-packing: the compaction runs once, at the smallest safety, and every safety shears that
packing (OUT/<scene>_same_packing/): the step's effect on the shear without the scatter between
compacted states. Runs are cached in OUT/<scene>/safety_<s>/ (a run with summary.json or a recorded failure is not
run again); prints a Markdown table and writes OUT/<scene>/timestep.csv."""
import argparse
import concurrent.futures
import csv
import json
import os
import shutil
import subprocess
import sys

ap = argparse.ArgumentParser()
ap.add_argument("build")
ap.add_argument("scene")
ap.add_argument("--safety", default="0.15,0.3,0.45,0.6,0.8")
ap.add_argument("--threads", default="1")
ap.add_argument("--jobs", type=int, default=2)
ap.add_argument("--out", default="bench-out/timestep")
ap.add_argument("--same-packing", action="store_true",
                help="compact once at the smallest safety and shear that packing at every safety (the step's effect on the shear alone)")
args = ap.parse_args()
binary = os.path.join(args.build, "bin", "shearperm")
scene_name = os.path.splitext(os.path.basename(args.scene))[0]
root = os.path.join(args.out, scene_name + ("_same_packing" if args.same_packing else ""))
os.makedirs(root, exist_ok=True)
safeties = [float(s) for s in args.safety.split(",") if s]


def run(safety):
    out = os.path.join(root, f"safety_{safety:g}")
    failure = os.path.join(out, "failure.txt")
    if os.path.exists(os.path.join(out, "summary.json")) or os.path.exists(failure):
        return out
    cmd = [binary, "--quiet", "shear", args.scene, "-o", out, "--set", f"run.safety={safety:g}"]
    if args.same_packing:  # the shared compaction, continued by --resume (cmd_shear: a finished compaction is reused)
        os.makedirs(out, exist_ok=True)
        for name in ("compaction.json", "packing.csv", "sparse.csv", "scene.json"):
            shutil.copy(os.path.join(shared, name), out)
        cmd.append("--resume")
    print("running", " ".join(cmd), file=sys.stderr, flush=True)
    res = subprocess.run(cmd, capture_output=True, text=True, env=dict(os.environ, OMP_NUM_THREADS=args.threads))
    if res.returncode != 0:
        os.makedirs(out, exist_ok=True)
        with open(failure, "w") as f:
            f.write(res.stderr.strip().splitlines()[-1] if res.stderr.strip() else f"exit {res.returncode}")
    return out


def history(path):
    with open(path) as f:
        rows = [r for r in csv.DictReader(line for line in f if not line.startswith("#"))]
    return [{k: float(v) for k, v in r.items()} for r in rows]


def measure(safety, out):
    row = {"safety": safety}
    failure = os.path.join(out, "failure.txt")
    if os.path.exists(failure):
        row["outcome"] = "blow-up: " + open(failure).read().strip()
        return row
    summary = json.load(open(os.path.join(out, "summary.json")))
    comp = json.load(open(os.path.join(out, "compaction.json")))
    h = history(os.path.join(out, "history.csv"))
    quarter = [r for r in h if r["strain"] >= 0.75 * h[-1]["strain"]]
    # the balance's largest excursion, relative to the work the platen put in by the end
    balance = max(abs(r["energy_balance"]) for r in h) / max(max(abs(r["external_work"]) for r in h), 1e-300)
    strength = summary["strength"]
    row.update(
        dt=summary["dt"],
        compaction_steps=comp["steps"],
        compaction_s=comp["wall_s"],
        shear_steps=summary["shear_steps"],
        shear_s=summary["shear_loop_s"],
        wall_s=summary["wall_s"],
        porosity=comp["porosity"],
        coordination=comp["coordination"],
        balance_error=balance,
        peak_ratio=strength["peak_stress_ratio"],
        peak_strain=strength["peak_strain"],
        residual_ratio=sum(r["stress_ratio"] for r in quarter) / len(quarter),
        dilation=strength["final_volumetric_strain"],
        outcome="drift" if balance > 0.01 else "stable",
    )
    return row


shared = os.path.join(root, "packing")
if args.same_packing and not os.path.exists(os.path.join(shared, "compaction.json")):
    cmd = [binary, "--quiet", "shear", args.scene, "-o", shared, "--compaction-only", "--set", f"run.safety={min(safeties):g}"]
    print("running", " ".join(cmd), file=sys.stderr, flush=True)
    res = subprocess.run(cmd, capture_output=True, text=True, env=dict(os.environ, OMP_NUM_THREADS=args.threads))
    if res.returncode != 0:
        sys.exit(f"compaction: {res.stderr.strip()}")
with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
    outs = list(pool.map(run, safeties))
rows = [measure(s, o) for s, o in zip(safeties, outs)]
ref = next((r for r in rows if r["outcome"] != "drift" and "peak_ratio" in r), None)
compared = ("peak_ratio", "residual_ratio", "dilation")
for r in rows:
    if ref and "peak_ratio" in r:
        r.update({f"{k}_change": r[k] / ref[k] - 1 for k in compared})
        r["within_1pct"] = all(abs(r[f"{k}_change"]) <= 0.01 for k in compared)
fields = ["safety", "dt", "outcome", "within_1pct", "compaction_steps", "shear_steps", "compaction_s", "shear_s", "wall_s", "porosity",
          "coordination", "balance_error", "peak_ratio", "peak_strain", "residual_ratio", "dilation", "peak_ratio_change",
          "residual_ratio_change", "dilation_change"]
with open(os.path.join(root, "timestep.csv"), "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=fields, extrasaction="ignore")
    w.writeheader()
    w.writerows(rows)

print(f"Scene {args.scene}, {args.threads} thread(s); changes against safety {ref['safety']:g}." if ref else f"Scene {args.scene}: no stable run")
print("| safety | dt (s) | outcome | compaction steps / s | shear steps / s | porosity | coordination | energy-balance error | peak ratio (strain) | residual ratio | dilation | change: peak / residual / dilation |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|")
for r in rows:
    if "peak_ratio" not in r:
        print(f"| {r['safety']:g} | | {r['outcome']} | | | | | | | | | |")
        continue
    change = " / ".join(f"{100 * r[f'{k}_change']:+.2f}%" for k in compared) if ref else ""
    print(f"| {r['safety']:g} | {r['dt']:.3g} | {r['outcome']} | {r['compaction_steps']:,} / {r['compaction_s']:.0f} | {r['shear_steps']:,} / {r['shear_s']:.0f} | "
          f"{r['porosity']:.4f} | {r['coordination']:.3f} | {r['balance_error']:.2e} | {r['peak_ratio']:.4f} ({100 * r['peak_strain']:.1f}%) | "
          f"{r['residual_ratio']:.4f} | {100 * r['dilation']:.2f}% | {change} |")
within = [r["safety"] for r in rows if r.get("within_1pct")]
if within:
    print(f"Largest safety within 1% of the smallest step's peak, residual and dilation: {max(within):g}")
