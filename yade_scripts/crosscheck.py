#!/usr/bin/python3
"""Shear cross-check driver (Debian's /usr/bin/python3, not YADE's):
`crosscheck.py RUN/ [--strain S] [--yade-out DIR] [--reuse] [-o OUT.json]`.

RUN/ is a finished `shearperm shear` run (scene.json, packing.csv, history.csv, summary.json).
Runs `yade -n -x -j1 yade_scripts/simple_shear.py RUN/ --strain S -o DIR` (S: RUN's strain unless
given; DIR: RUN/yade/ unless given; --reuse: take DIR/history.csv as it is if present), reads
both histories and prints (and writes to OUT.json) side by side, each up to S:
  - initial shear stiffness: secant of tau = -sigma_xy (the Love-Weber stress of the history) from
    the first row to 0.5% strain, Pa;
  - peak stress ratio -sigma_xy/sigma_yy and its strain, residual ratio (mean over the last quarter
    of S, as strength() in src/app/cmd_shear.cpp);
  - porosity at 5/10/20% (those reached) and at every 1% (linear interpolation between rows);
  - dilation: the largest and the final volumetric strain;
  - coordination and sliding fraction at the start and the end;
  - wall time and particle-steps per second of the shear loop of both codes;
  - the tangential law shearperm used, and, when it was "mindlin" (YADE's law), whether each bound
    holds: peak and residual ratio within 5% (relative), porosity within 0.005 at each 1% strain.
Exit status 0 when the comparison ran (whatever the bounds), 1 when a run failed.
"""
import argparse
import json
import math
import os
import subprocess
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import common  # noqa: E402


def parse(argv):
    ap = argparse.ArgumentParser(prog="crosscheck.py", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run")
    ap.add_argument("--strain", type=float)
    ap.add_argument("--yade-out", dest="yade_out")
    ap.add_argument("-o", dest="out")
    ap.add_argument("--reuse", action="store_true")
    return vars(ap.parse_args(argv))


def upto(h, strain):
    keep = h["strain"] <= strain + 1e-4  # the last row lies a step past S
    return {k: (v[keep] if isinstance(v, np.ndarray) else v) for k, v in h.items()}


def at(h, column, strain):
    """Linear interpolation in strain; None beyond the last row."""
    s = h["strain"]
    if strain > s[-1] + 1e-9:
        return None
    return float(np.interp(strain, s, h[column]))


def describe(h, final_strain, vertical_stress):
    st = common.strength(h, final_strain, vertical_stress)
    tau = -h["sigma_xy"]
    tau_05 = at(h, "sigma_xy", 0.005)
    stiffness = (-tau_05 - tau[0]) / (0.005 - h["strain"][0]) if tau_05 is not None else None
    out = {
        "initial_shear_stiffness_Pa": stiffness,
        "peak_stress_ratio": st["peak_stress_ratio"],
        "peak_strain": st["peak_strain"],
        "residual_stress_ratio": st["residual_stress_ratio"],
        "peak_friction_angle_deg": st["peak_friction_angle_deg"],
        "residual_friction_angle_deg": st["residual_friction_angle_deg"],
        "max_volumetric_strain": st["max_volumetric_strain"],
        "final_volumetric_strain": st["final_volumetric_strain"],
        "porosity_start": float(h["porosity"][0]),
        "porosity_at": {f"{p:.2f}": at(h, "porosity", p) for p in (0.05, 0.10, 0.20) if at(h, "porosity", p) is not None},
        "porosity_every_1pct": {f"{p / 100:.2f}": at(h, "porosity", p / 100) for p in range(0, 101)
                                if at(h, "porosity", p / 100) is not None and p / 100 <= final_strain + 1e-9},
        "coordination": [float(h["coordination"][0]), float(h["coordination"][-1])],
        "sliding_fraction": [float(h["sliding_fraction"][0]), float(h["sliding_fraction"][-1])],
        "servo_max_error_after_1pct": st["servo_max_error_after_1pct"],
        "rows": int(len(h["strain"])),
        "last_strain": float(h["strain"][-1]),
    }
    return out


def main():
    a = parse(sys.argv[1:])
    run = a["run"]
    scene = common.read_scene_json(run)
    strain = a["strain"] if a["strain"] is not None else scene["shear"]["strain"]
    ydir = a["yade_out"] or os.path.join(run, "yade")
    yhist = os.path.join(ydir, "history.csv")
    if not (a["reuse"] and os.path.exists(yhist)):
        cmd = ["yade", "-n", "-x", "-j1", os.path.join(HERE, "simple_shear.py"), run, "--strain", repr(strain), "-o", ydir]
        t0 = time.time()
        res = subprocess.run(cmd, capture_output=True, text=True)
        if res.returncode != 0 or not os.path.exists(yhist):
            print((res.stdout + res.stderr)[-3000:], file=sys.stderr)
            print("crosscheck.py: simple_shear.py failed", file=sys.stderr)
            sys.exit(1)
        print(f"crosscheck.py: YADE shear to {strain} took {time.time() - t0:.0f} s", file=sys.stderr)
    ours_h = common.read_history(os.path.join(run, "history.csv"))
    yade_h = common.read_history(yhist)
    sigma = scene["shear"]["vertical_stress"]
    if ours_h["strain"][-1] < strain - 2e-3:
        print(f"crosscheck.py: shearperm's history ends at {ours_h['strain'][-1]:.4f} < {strain}", file=sys.stderr)
    ours = describe(upto(ours_h, strain), strain, sigma)
    theirs = describe(upto(yade_h, strain), strain, sigma)
    with open(os.path.join(run, "summary.json")) as f:
        ours_summary = json.load(f)
    with open(os.path.join(ydir, "summary.json")) as f:
        yade_summary = json.load(f)
    ours["wall_s"] = ours_summary.get("wall_s")
    ours["shear_loop_s"] = ours_summary.get("shear_loop_s")
    ours["particle_steps_per_s"] = ours_summary.get("particle_steps_per_s")
    ours["shear_steps"] = ours_summary.get("shear_steps")
    ours["final_strain_of_run"] = ours_summary.get("final_strain")
    theirs["wall_s"] = yade_summary.get("wall_s")
    theirs["shear_loop_s"] = yade_summary.get("shear_loop_s")
    theirs["particle_steps_per_s"] = yade_summary.get("particle_steps_per_s")
    theirs["shear_steps"] = yade_summary.get("shear_steps")
    law = scene["run"]["tangential"]

    def rel(x, y):
        return y / x - 1 if x else math.inf

    porosity_diff = {k: theirs["porosity_every_1pct"][k] - v for k, v in ours["porosity_every_1pct"].items() if k in theirs["porosity_every_1pct"]}
    agreement = {
        "peak_stress_ratio_rel": rel(ours["peak_stress_ratio"], theirs["peak_stress_ratio"]),
        "residual_stress_ratio_rel": rel(ours["residual_stress_ratio"], theirs["residual_stress_ratio"]),
        "initial_shear_stiffness_rel": rel(ours["initial_shear_stiffness_Pa"], theirs["initial_shear_stiffness_Pa"])
        if ours["initial_shear_stiffness_Pa"] and theirs["initial_shear_stiffness_Pa"] else None,
        "porosity_diff_every_1pct": porosity_diff,
        "porosity_max_abs_diff": max((abs(v) for v in porosity_diff.values()), default=None),
    }
    bounds = None
    if law == "mindlin":
        bounds = {
            "peak_stress_ratio_within_5pct": abs(agreement["peak_stress_ratio_rel"]) <= 0.05,
            "residual_stress_ratio_within_5pct": abs(agreement["residual_stress_ratio_rel"]) <= 0.05,
            "porosity_within_0.005_every_1pct": bool(porosity_diff) and agreement["porosity_max_abs_diff"] <= 0.005,
        }
        bounds["all"] = all(bounds.values())
    report = {
        "run": os.path.abspath(run),
        "yade_out": os.path.abspath(ydir),
        "strain": strain,
        "tangential": law,
        "grains": ours_summary.get("grains"),
        "shearperm": ours,
        "yade": theirs,
        "agreement": agreement,
        "bounds": bounds if bounds is not None else f"not checked: shearperm used tangential = {law!r}, YADE has Mindlin's law only",
        "damping": yade_summary.get("damping"),
    }
    text = json.dumps(report, indent=1, sort_keys=True)
    print(text)
    if a["out"]:
        common.write_json(a["out"], report)


if __name__ == "__main__":
    main()
