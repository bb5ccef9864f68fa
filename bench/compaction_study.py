"""Compaction study of a shear scene (default scenes/default.toml): the frictionless compaction run
with `shearperm shear --compaction-only` at several approach inertial numbers (the rate study:
porosity and coordination must stop depending on the rate), and with wider grain size
distributions (smaller D10 at the same D50) to show which PSD the paper's porosity 0.337 needs.
Beside each PSD: the random close packing that Desmond & Weeks (2014, PRE 90:022204, their Eq. 5 fit
of frictionless packings) give for its polydispersity and skewness, an independent estimate.

The approach's rate is the servo's, gain x (relative stress error), capped at the quasi-static rate
of the inertial number: the table gives the largest rate it can reach (the cap, or the gain if
lower) and its inertial number at the target stress.

Usage: /usr/bin/python3 bench/compaction_study.py BUILD [SCENE] [--rates 4e-3,1e-3,2.5e-4]
       [--d10 0.754e-3,0.6e-3,0.5e-3] [--seeds 1,2,3] [--threads 1] [--out bench-out/compaction]
Writes OUT/rates.csv, OUT/psd.csv and OUT/seeds.csv and prints Markdown tables (--seeds: the
sample-to-sample scatter of porosity and coordination over seeds of the same scene). Runs are cached in OUT/ (a
run directory with compaction.json is not run again)."""
import argparse
import csv
import json
import math
import os
import subprocess
import sys

ap = argparse.ArgumentParser()
ap.add_argument("build")
ap.add_argument("scene", nargs="?", default="scenes/default.toml")
ap.add_argument("--rates", default="4e-3,1e-3,2.5e-4")
ap.add_argument("--d10", default="")
ap.add_argument("--seeds", default="", help="seeds of the scene for the sample-to-sample scatter, e.g. 1,2,3,4,5,6")
ap.add_argument("--threads", default="1")
ap.add_argument("--out", default="bench-out/compaction")
args = ap.parse_args()
binary = os.path.join(args.build, "bin", "shearperm")
os.makedirs(args.out, exist_ok=True)


def compaction(name, overrides):
    run = os.path.join(args.out, name)
    path = os.path.join(run, "compaction.json")
    if not os.path.exists(path):
        cmd = [binary, "--quiet", "shear", args.scene, "-o", run, "--compaction-only"]
        for o in overrides:
            cmd += ["--set", o]
        print("running", " ".join(cmd), file=sys.stderr, flush=True)
        res = subprocess.run(cmd, capture_output=True, text=True, env=dict(os.environ, OMP_NUM_THREADS=args.threads))
        if res.returncode != 0:
            sys.exit(f"{name}: {res.stderr.strip()}")
    return json.load(open(path))


def lognormal_rcp(sigma_ln):
    """Desmond & Weeks (2014) Eq. 5: phi_RCP = phi_0 + c1 delta + c2 S delta^2 (phi_0 = 0.634,
    c1 = 0.0658, c2 = 0.0857), delta = std/mean and S the skewness of the diameters by number. A
    log-normal by volume is log-normal by number with the same sigma (Hatch-Choate)."""
    w = math.exp(sigma_ln**2)
    delta = math.sqrt(w - 1)
    skew = (w + 2) * delta
    return 0.634 + 0.0658 * delta + 0.0857 * skew * delta**2


def write(name, rows):
    with open(os.path.join(args.out, name), "w", newline="") as f:
        wr = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        wr.writeheader()
        wr.writerows(rows)


rates = []
for i in [float(x) for x in args.rates.split(",") if x]:
    c = compaction(f"rate_{i:g}", [f"compaction.inertial_number={i!r}"])
    scene = json.load(open(os.path.join(args.out, f"rate_{i:g}", "scene.json")))
    # the approach's largest rate: the cap, or the servo's gain (its rate at a 100% stress error) if lower
    largest = min(c["quasi_static_rate"], scene["compaction"]["gain"])
    to_inertial = scene["packing"]["d50"] * math.sqrt(scene["material"]["density"] / scene["compaction"]["mean_stress"])
    rates.append({"inertial_number": i, "quasi_static_rate": c["quasi_static_rate"], "largest_rate": largest,
                  "largest_inertial_number": largest * to_inertial, "grains": c["grains"], "porosity": c["porosity"],
                  "coordination": c["coordination"], "mechanical_coordination": c["mechanical_coordination"],
                  "rattler_fraction": c["rattler_fraction"], "unbalanced_force": c["unbalanced_force"], "kinetic_to_elastic": c["kinetic_to_elastic"],
                  "stress_anisotropy": c["stress_anisotropy"], "steps": c["steps"], "approach_steps": c["phase_steps"]["approach"],
                  "relax_steps": c["phase_steps"]["relax"], "wall_s": c["wall_s"]})
if rates:
    write("rates.csv", rates)
    print("| cap: inertial number I | largest approach rate (1/s) and its I | porosity | coordination | mechanical coordination | rattlers | unbalanced force | kinetic/elastic | steps (approach / relax) | wall s |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r in rates:
        print(f"| {r['inertial_number']:g} | {r['largest_rate']:.1f} ({r['largest_inertial_number']:.1e}) | {r['porosity']:.4f} | {r['coordination']:.3f} | {r['mechanical_coordination']:.3f} | "
              f"{100 * r['rattler_fraction']:.1f}% | {r['unbalanced_force']:.1e} | {r['kinetic_to_elastic']:.1e} | "
              f"{r['steps']} ({r['approach_steps']} / {r['relax_steps']}) | {r['wall_s']:.0f} |")
    por = [r["porosity"] for r in rates]
    z = [r["coordination"] for r in rates]
    print(f"\nspread over the two slowest rates: porosity {abs(por[-1] - por[-2]):.4f}, coordination {abs(z[-1] - z[-2]):.3f}" if len(rates) > 1 else "")

psd = []
for d10 in [float(x) for x in args.d10.split(",") if x]:
    c = compaction(f"d10_{d10:g}", [f"packing.d10={d10!r}"])
    scene = json.load(open(os.path.join(args.out, f"d10_{d10:g}", "scene.json")))
    sigma = scene["packing"]["sigma_ln"]
    cu = math.exp(sigma * (0.2533 + 1.2816))  # D60/D10 of a log-normal by volume
    psd.append({"d10": d10, "sigma_ln": sigma, "cu": cu, "grains": c["grains"], "porosity": c["porosity"], "coordination": c["coordination"],
                "mechanical_coordination": c["mechanical_coordination"], "rcp_porosity_desmond_weeks": 1 - lognormal_rcp(sigma), "wall_s": c["wall_s"]})
if psd:
    write("psd.csv", psd)
    print("\n| D10 (mm) | Cu | grains | porosity (this code) | porosity at RCP (Desmond & Weeks 2014) | coordination | mechanical coordination |")
    print("|---|---|---|---|---|---|---|")
    for r in psd:
        print(f"| {1e3 * r['d10']:.3f} | {r['cu']:.2f} | {r['grains']} | {r['porosity']:.4f} | {r['rcp_porosity_desmond_weeks']:.4f} | "
              f"{r['coordination']:.3f} | {r['mechanical_coordination']:.3f} |")

seeds = []
for seed in [int(x) for x in args.seeds.split(",") if x]:
    c = compaction(f"seed_{seed}", [f"packing.seed={seed}"])
    seeds.append({"seed": seed, "grains": c["grains"], "porosity": c["porosity"], "coordination": c["coordination"],
                  "mechanical_coordination": c["mechanical_coordination"], "steps": c["steps"], "wall_s": c["wall_s"]})
if seeds:
    write("seeds.csv", seeds)

    def spread(key):
        v = [r[key] for r in seeds]
        mean = sum(v) / len(v)
        return mean, math.sqrt(sum((x - mean) ** 2 for x in v) / max(1, len(v) - 1))

    print("\n| seeds | grains | porosity mean (σ) | coordination mean (σ) | mechanical coordination mean (σ) |")
    print("|---|---|---|---|---|")
    (pm, ps), (zm, zs), (mm, ms) = spread("porosity"), spread("coordination"), spread("mechanical_coordination")
    print(f"| {len(seeds)} | {seeds[0]['grains']} | {pm:.4f} ({ps:.4f}) | {zm:.3f} ({zs:.3f}) | {mm:.3f} ({ms:.3f}) |")
