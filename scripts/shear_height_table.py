#!/usr/bin/python3
"""The residual state's stress fluctuations against the sample's height (bench/shear_height.sh).

Reads OUT/hHmm/seed_S/ (runs of `shearperm shear` with run.profile_every), measures each over 10-20%
strain with scripts/shear_waves.py, prints the markdown table of docs/validation.md and, with
--figure, draws (left) sigma_yy's and |sigma_xy|'s std/mean against the height, each seed a dot and
the seeds' mean a line, any --extra RUN (e.g. the paper scene) a star at its own height; (right)
the two stresses against time for one run (--trace RUN, default the tallest height's first seed),
to show that they swing together.

Usage: /usr/bin/python3 scripts/shear_height_table.py OUT --heights "15 30 60" --seeds "1 2 3"
       [--extra RUN ...] [--trace RUN] [--figure F.png]
"""
import argparse
import json
import pathlib
import statistics as st
import subprocess
import sys

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import shear_waves  # noqa: E402

COLS = ["H mm", "sigma_yy std/mean", "|sigma_xy| std/mean", "stress ratio std/mean", "corr(sigma_yy, |sigma_xy|)",
        "sigma_yy std not following sigma_xy", "platen std/mean", "period ms", "period / round trip 2H/c_p", "band centre/H", "peak deg", "residual deg"]


def measure(run):
    d = json.loads(subprocess.run(["/usr/bin/python3", str(HERE / "shear_waves.py"), str(run)], capture_output=True, text=True, check=True).stdout)
    m = json.loads((run / "summary.json").read_text())
    h, g = d["history"], m["strength"]
    return [1e3 * m["initial_height"], h["sigma_yy"]["std_over_mean"], h["abs_sigma_xy"]["std_over_mean"], h["stress_ratio"]["std_over_mean"],
            h["sigma_yy_follows_sigma_xy"]["correlation"], h["sigma_yy_follows_sigma_xy"]["unexplained_std_over_mean"],
            h["platen_sigma_yy"]["std_over_mean"], 1e3 * d["profiles"]["sample_sigma_yy_period_s"],
            d["profiles"]["sample_sigma_yy_period_s"] / d["waves"]["round_trip_s"], m["band"].get("centre_height_fraction", float("nan")),
            g["peak_friction_angle_deg"], g["residual_friction_angle_deg"]]


def figure(path, by_height, extra, trace):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (a, b) = plt.subplots(1, 2, figsize=(12, 4.4), gridspec_kw={"width_ratios": [1, 1.5]})
    for k, (name, colour) in ((1, ("Eq. 3 σ_yy", "tab:blue")), (2, ("|σ_xy|", "tab:orange"))):
        hs = sorted(by_height)
        for h in hs:
            a.plot([r[0] for r in by_height[h]], [100 * r[k] for r in by_height[h]], "o", color=colour, alpha=0.45, ms=5)
        a.plot([st.mean(r[0] for r in by_height[h]) for h in hs], [100 * st.mean(r[k] for r in by_height[h]) for h in hs], "-", color=colour,
               label=f"{name}: seeds (dots) and their mean")
        for label, r in extra:
            a.plot(r[0], 100 * r[k], "*", ms=13, color=colour, markeredgecolor="black", label=f"{name}, {label}")
    a.axhline(5, color="grey", lw=0.8, ls=":")
    a.set_xlabel("free height H between the platens (mm)")
    a.set_ylabel("std / mean over 10-20% strain (%)")
    a.set_title("stress fluctuations against the height")
    a.grid(alpha=0.3)
    a.legend(fontsize=8)
    h = shear_waves.read_csv(trace / "history.csv")
    w = (h["strain"] >= 0.10) & (h["strain"] <= 0.20)
    syy, sxy = h["sigma_yy"][w], np.abs(h["sigma_xy"][w])
    b.plot(100 * h["strain"][w], 100 * (syy / syy.mean() - 1), color="tab:blue", label="Eq. 3 σ_yy / mean − 1")
    b.plot(100 * h["strain"][w], 100 * (sxy / sxy.mean() - 1), color="tab:orange", label="|σ_xy| / mean − 1")
    r = np.corrcoef(syy, sxy)[0, 1]
    b.set_xlabel("shear strain γ (%)")
    b.set_ylabel("(%)")
    b.set_title(f"{trace.parent.name}/{trace.name}: the two swing together (r = {r:.2f})")
    b.grid(alpha=0.3)
    b.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", type=pathlib.Path)
    ap.add_argument("--heights", default="15 30 60")
    ap.add_argument("--seeds", default="1 2 3")
    ap.add_argument("--extra", nargs="*", default=[], help="LABEL=RUN, drawn as a star")
    ap.add_argument("--trace", type=pathlib.Path)
    ap.add_argument("--figure", type=pathlib.Path)
    a = ap.parse_args()
    print("| seed | " + " | ".join(COLS) + " |")
    print("|" + "---|" * (len(COLS) + 1))
    by_height = {}
    for h in a.heights.split():
        rows = []
        for s in a.seeds.split():
            run = a.out / f"h{h}mm" / f"seed_{s}"
            if not (run / "summary.json").is_file():
                print(f"{run}: no summary.json (not finished); left out", file=sys.stderr)
                continue
            rows.append(measure(run))
            print(f"| {s} | " + " | ".join(f"{v:.3g}" for v in rows[-1]) + " |")
        if len(rows) > 1:
            print("| mean ± sd | " + " | ".join(f"{st.mean(c):.3g} ± {st.stdev(c):.2g}" for c in zip(*rows)) + " |")
        if rows:
            by_height[h] = rows
    extra = []
    for e in a.extra:
        label, run = e.split("=", 1)
        extra.append((label, measure(pathlib.Path(run))))
        print(f"| {label} | " + " | ".join(f"{v:.3g}" for v in extra[-1][1]) + " |")
    if a.figure and by_height:
        trace = a.trace or a.out / f"h{max(by_height, key=float)}mm" / f"seed_{a.seeds.split()[0]}"
        if not (trace / "history.csv").is_file():
            trace = a.out / f"h{max(by_height, key=float)}mm" / f"seed_{a.seeds.split()[-1]}"
        figure(a.figure, by_height, extra, trace)
    return 0


if __name__ == "__main__":
    sys.exit(main())
