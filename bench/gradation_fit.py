"""The paper's sieve curve reconstructed from its own numbers (its Fig. 1 is not in the text).

The paper states D10 = 0.754 mm, D50 = 1.00 mm (by volume), Cu = D60/D10 = 1.4, 129,000 grains in
its 50.6 x 118 x 12.7 mm box and a compacted porosity of 0.337 (Sect. 2.1.2). A curve through
(d_min, 0%), (D10, 10%), (D50, 50%), (D60, 60%), (d_max, 100%), log-linear between the points as a
laboratory sieve curve is drawn, has two free tails. Two conditions fix them:

* the count: 129,000 grains at solid fraction 0.663 in the paper's box need a mean grain volume
  (by number) of 0.663 V / 129,000 = 0.3897 mm^3. The mean volume is a closed form of the curve
  (each segment's volume density is uniform in ln d, its number density ~ d^-3), so for each d_max
  one d_min gives it ("count-matched");
* the porosity: the frictionless compaction of the scene (scenes/paper.toml's [compaction]) of
  small periodic cubes, a few seeds each, measured by `shearperm shear --compaction-only`.

Beside the count-matched family, each tail alone is moved at fixed other tail (how count and
porosity move with each). Beside each DEM porosity, the random close packing of Desmond & Weeks
(2014, Phys. Rev. E 90:022204, Eq. 5; an independent estimate, outside its fitted range of skewness
for the widest curves).

Usage: /usr/bin/python3 bench/gradation_fit.py BUILD [--cube 12e-3] [--seeds 1,2,3,4,5] [--jobs 2]
       [--out bench-out/gradation_fit] [--figure F.png]
Runs are cached in OUT/ (a run with compaction.json is not run again). Writes OUT/runs.csv (one row
per run), OUT/curves.csv (one row per curve: seed mean and standard deviation) and prints the
Markdown table of docs/validation.md and the fitted tails.
"""
import argparse
import concurrent.futures as cf
import csv
import json
import math
import os
import pathlib
import re
import statistics as st
import subprocess
import sys

from scipy.optimize import brentq

REPO = pathlib.Path(__file__).resolve().parent.parent
D10, D50, D60 = 0.754e-3, 1.00e-3, 1.4 * 0.754e-3
PAPER_BOX = 50.6e-3 * 118e-3 * 12.7e-3  # m^3
PAPER_GRAINS, PAPER_POROSITY = 129_000, 0.337
TARGET_MEAN_VOLUME = (1 - PAPER_POROSITY) * PAPER_BOX / PAPER_GRAINS
# the scenes' curve (scenes/default.toml, scenes/paper.toml): this fit's d_max (1.707 mm) rounded,
# with its count-matched d_min
RECONSTRUCTED = [(0.512e-3, 0.0), (D10, 10.0), (D50, 50.0), (D60, 60.0), (1.70e-3, 100.0)]


def points(d_min, d_max):
    return [(d_min, 0.0), (D10, 10.0), (D50, 50.0), (D60, 60.0), (d_max, 100.0)]


def number_moment(pts, k):
    """E_V[d^(k-3)]: with the volume density w = dP/d(ln d) uniform on a segment, the number
    density is w d^-3 / (pi/6), so the number moments are volume moments of d^(k-3)."""
    total = 0.0
    for (a, pa), (b, pb) in zip(pts, pts[1:]):
        w = (pb - pa) / 100 / math.log(b / a)
        e = k - 3
        total += w * (math.log(b / a) if e == 0 else (b**e - a**e) / e)
    return total


def mean_grain_volume(pts):
    return math.pi / 6 * number_moment(pts, 3) / number_moment(pts, 0)


def desmond_weeks_porosity(pts):
    """1 - phi_RCP, phi_RCP = 0.634 + 0.0658 delta + 0.0857 S delta^2 (delta = std/mean and S the
    skewness of the diameters by number)."""
    m = [number_moment(pts, k) / number_moment(pts, 0) for k in range(4)]
    sd = math.sqrt(m[2] - m[1] ** 2)
    skew = (m[3] - 3 * m[1] * m[2] + 2 * m[1] ** 3) / sd**3
    delta = sd / m[1]
    return 1 - (0.634 + 0.0658 * delta + 0.0857 * skew * delta**2)


def lognormal_desmond_weeks_porosity():
    """The same for the untruncated log-normal (by number with the same sigma, Hatch-Choate)."""
    w = math.exp((math.log(D50 / D10) / 1.2815516) ** 2)
    delta = math.sqrt(w - 1)
    return 1 - (0.634 + 0.0658 * delta + 0.0857 * (w + 2) * delta * delta**2)


def count_matched_d_min(d_max):
    return brentq(lambda d: mean_grain_volume(points(d, d_max)) - TARGET_MEAN_VOLUME, 0.2e-3, D10 * 0.999)


def scene_text(pts, cube, seed):
    """scenes/paper_lognormal.toml with its [packing] replaced: the curve (None: the log-normal
    through D10 and D50), a periodic cube, expected solid fraction 0.663 (the sparse cell is sized
    for it; the porosity is what the compaction gives)."""
    text = (REPO / "scenes" / "paper_lognormal.toml").read_text()
    psd = f"d50 = {D50!r}\nd10 = {D10!r}" if pts is None else "gradation = [" + ", ".join(f"[{d:.6g}, {p:g}]" for d, p in pts) + "]"
    packing = (f"[packing]\n{psd}\nsize = [{cube!r}, {cube!r}, {cube!r}]\n"
               f"expected_solid_fraction = {1 - PAPER_POROSITY:g}\nseed = {seed}\n\n")
    text, n = re.subn(r"\[packing\]\n(?:[^\[].*\n|\n)*", packing, text)
    assert n == 1, "scenes/paper_lognormal.toml has no [packing] table"
    return text


def compaction(binary, out, name, pts, cube, seed):
    run = out / name / f"seed_{seed}"
    result = run / "compaction.json"
    if not result.exists():
        run.mkdir(parents=True, exist_ok=True)
        scene = run.parent / f"seed_{seed}.toml"
        scene.write_text(scene_text(pts, cube, seed))
        cmd = [str(binary), "--quiet", "shear", str(scene), "-o", str(run), "--compaction-only", "--resume"]
        print("running", name, "seed", seed, file=sys.stderr, flush=True)
        res = subprocess.run(cmd, capture_output=True, text=True, env=dict(os.environ, OMP_NUM_THREADS="1"))
        if res.returncode != 0:
            sys.exit(f"{name} seed {seed}: {res.stderr.strip()}")
    c = json.loads(result.read_text())
    cell = math.prod(c["cell"])
    dist = c["gradation"]["distribution"]
    return {"curve": name, "seed": seed, "d_min_mm": dist["d_min"] * 1e3, "d_max_mm": dist["d_max"] * 1e3,
            "grains": c["grains"], "porosity": c["porosity"], "coordination": c["coordination"],
            "mean_grain_volume_mm3": c["gradation"]["distribution"]["mean_grain_volume"] * 1e9,
            "sample_mean_grain_volume_mm3": c["gradation"]["sample"]["mean_grain_volume"] * 1e9,
            "grains_in_paper_box": c["grains"] * PAPER_BOX / cell, "steps": c["steps"], "wall_s": c["wall_s"]}


def curve_set():
    """name -> points: the log-normal of the former scenes (None), the count-matched family over
    d_max, then each tail alone."""
    curves = {"lognormal": None, "reconstructed": RECONSTRUCTED}
    for d_max in (1.3e-3, 1.4e-3, 1.5e-3, 1.6e-3, 1.8e-3, 2.0e-3):
        curves[f"matched_dmax{d_max * 1e3:.1f}"] = points(count_matched_d_min(d_max), d_max)
    for d_min in (0.45e-3, 0.50e-3, 0.55e-3, 0.60e-3):
        curves[f"dmin{d_min * 1e3:.2f}_dmax1.6"] = points(d_min, 1.6e-3)
    for d_max in (1.3e-3, 2.0e-3):
        curves[f"dmin0.50_dmax{d_max * 1e3:.1f}"] = points(0.5e-3, d_max)
    return curves


def summarise(rows, curves):
    out = []
    for name, pts in curves.items():
        rs = [r for r in rows if r["curve"] == name]
        phi = [r["porosity"] for r in rs]
        count = [r["grains_in_paper_box"] for r in rs]
        out.append({"curve": name, "d_min_mm": rs[0]["d_min_mm"], "d_max_mm": rs[0]["d_max_mm"],
                    "mean_grain_volume_mm3": rs[0]["mean_grain_volume_mm3"],
                    "count_at_0.337": (1 - PAPER_POROSITY) * PAPER_BOX / (rs[0]["mean_grain_volume_mm3"] * 1e-9),
                    "porosity": st.mean(phi), "porosity_sd": st.stdev(phi) if len(phi) > 1 else 0.0,
                    "porosity_desmond_weeks": lognormal_desmond_weeks_porosity() if pts is None else desmond_weeks_porosity(pts),
                    "grains_in_paper_box": st.mean(count), "grains_in_paper_box_sd": st.stdev(count) if len(count) > 1 else 0.0,
                    "coordination": st.mean(r["coordination"] for r in rs), "grains": st.mean(r["grains"] for r in rs),
                    "seeds": len(rs)})
    return out


def write_csv(path, rows):
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)


def fit(summary):
    """d_max where the count-matched family's porosity crosses 0.337 (linear between the two
    bracketing curves), and its count-matched d_min."""
    fam = sorted((s for s in summary if s["curve"].startswith("matched")), key=lambda s: s["d_max_mm"])
    for a, b in zip(fam, fam[1:]):
        if (a["porosity"] - PAPER_POROSITY) * (b["porosity"] - PAPER_POROSITY) <= 0:
            t = (a["porosity"] - PAPER_POROSITY) / (a["porosity"] - b["porosity"])
            d_max = (a["d_max_mm"] + t * (b["d_max_mm"] - a["d_max_mm"])) * 1e-3
            return d_max, count_matched_d_min(d_max)
    return None


def table(summary):
    lines = ["| curve | d_min mm | d_max mm | mean grain volume mm³ | grains in the paper's box at 0.337 | porosity (seeds: mean ± sd) | porosity, Desmond & Weeks | grains in the paper's box at that porosity | coordination |",
             "|---|---|---|---|---|---|---|---|---|"]
    for s in summary:
        lines.append(f"| {s['curve']} | {s['d_min_mm']:.3f} | {s['d_max_mm']:.2f} | {s['mean_grain_volume_mm3']:.4f} | {s['count_at_0.337']:,.0f} | "
                     f"{s['porosity']:.4f} ± {s['porosity_sd']:.4f} | {s['porosity_desmond_weeks']:.4f} | "
                     f"{s['grains_in_paper_box']:,.0f} ± {s['grains_in_paper_box_sd']:,.0f} | {s['coordination']:.2f} |")
    return "\n".join(lines)


def figure(path, summary, curves, fitted):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    from scipy.stats import norm

    fig, (a, b, c) = plt.subplots(1, 3, figsize=(16, 4.8))
    sigma = math.log(D50 / D10) / norm.ppf(0.9)
    d = np.geomspace(0.4e-3, 2.6e-3, 300)
    tr = 2.5  # the code's truncation of the log-normal at +-2.5 sigma, renormalised
    z = np.clip(np.log(d / D50) / sigma, -tr, tr)
    lo, hi = norm.cdf(-tr), norm.cdf(tr)
    a.plot(d * 1e3, 100 * (norm.cdf(z) - lo) / (hi - lo), "k--", label="log-normal through D10, D50 (previous scenes)")
    for name, pts in curves.items():
        if name.startswith("matched"):
            a.plot([p[0] * 1e3 for p in pts], [p[1] for p in pts], color="tab:blue", alpha=0.35, lw=1)
    a.plot([p[0] * 1e3 for p in RECONSTRUCTED], [p[1] for p in RECONSTRUCTED], color="tab:red", lw=2.2, label="reconstructed (the scenes' gradation)")
    a.plot([D10 * 1e3, D50 * 1e3, D60 * 1e3], [10, 50, 60], "ko", label="the paper's D10, D50, D60")
    a.plot([], [], color="tab:blue", alpha=0.35, label="count-matched family (d_max 1.3-2.0 mm)")
    a.set_xscale("log")
    a.set_xticks([0.5, 0.75, 1, 1.5, 2, 2.5])
    a.get_xaxis().set_major_formatter(matplotlib.ticker.ScalarFormatter())
    a.get_xaxis().set_minor_formatter(matplotlib.ticker.NullFormatter())
    a.set_xlabel("grain diameter d (mm)")
    a.set_ylabel("percent passing by volume")
    a.set_title("sieve curves")
    a.legend(fontsize=8, loc="upper left")
    a.grid(alpha=0.3)

    fam = sorted((s for s in summary if s["curve"].startswith("matched")), key=lambda s: s["d_max_mm"])
    x = [s["d_max_mm"] for s in fam]
    b.errorbar(x, [s["porosity"] for s in fam], yerr=[s["porosity_sd"] for s in fam], fmt="o-", color="tab:blue", capsize=3,
               label="DEM compaction (seed mean ± sd)")
    b.plot(x, [s["porosity_desmond_weeks"] for s in fam], "s:", color="gray", label="Desmond & Weeks (2014) RCP")
    rec = next(s for s in summary if s["curve"] == "reconstructed")
    b.errorbar([rec["d_max_mm"]], [rec["porosity"]], yerr=[rec["porosity_sd"]], fmt="*", ms=13, color="tab:red", capsize=3,
               label=f"reconstructed (d_min {rec['d_min_mm']:.3f}, d_max {rec['d_max_mm']:.2f} mm)")
    if fitted:
        b.axvline(fitted[0] * 1e3, color="tab:red", ls=":", lw=1, label=f"fit: d_max {fitted[0] * 1e3:.3f} mm")
    b.axhspan(PAPER_POROSITY - 0.003, PAPER_POROSITY + 0.003, color="tab:red", alpha=0.15, label="paper 0.337 ± 0.003")
    b.axhline(PAPER_POROSITY, color="tab:red", lw=1)
    b.set_xlabel("d_max (mm), d_min count-matched (129,000 grains at 0.337)")
    b.set_ylabel("compacted porosity")
    b.set_title("count-matched family")
    b.legend(fontsize=8)
    b.grid(alpha=0.3)

    # x: the curve's own count at the paper's porosity (closed form, no seed scatter)
    count = "count_at_0.337"
    for key, marker, label in (("dmin", "^", "d_min moved (d_max 1.6 mm)"), ("dmax", "v", "d_max moved (d_min 0.50 mm)")):
        pick = [s for s in summary if s["curve"].startswith("dmin") and
                ((key == "dmin" and abs(s["d_max_mm"] - 1.6) < 1e-9) or (key == "dmax" and abs(s["d_min_mm"] - 0.5) < 1e-9))]
        pick.sort(key=lambda s: s["d_min_mm"] if key == "dmin" else s["d_max_mm"])
        c.errorbar([s[count] / 1e3 for s in pick], [s["porosity"] for s in pick], yerr=[s["porosity_sd"] for s in pick],
                   fmt=marker + "-", capsize=3, label=label)
        for s in pick:
            if key == "dmax" and abs(s["d_max_mm"] - 1.6) < 1e-9:
                continue  # the point both lines share, labelled by the d_min line
            c.annotate(f"{s['d_min_mm'] if key == 'dmin' else s['d_max_mm']:.2f} mm", (s[count] / 1e3, s["porosity"]),
                       textcoords="offset points", xytext=(5, -10 if key == "dmin" else 4), fontsize=7)
    c.errorbar([s[count] / 1e3 for s in fam], [s["porosity"] for s in fam], yerr=[s["porosity_sd"] for s in fam],
               fmt="o", color="tab:blue", alpha=0.5, label="count-matched family")
    c.errorbar([rec[count] / 1e3], [rec["porosity"]], yerr=[rec["porosity_sd"]], fmt="*", ms=13, color="tab:red", capsize=3, label="reconstructed")
    c.add_patch(matplotlib.patches.Rectangle((PAPER_GRAINS * 0.99 / 1e3, PAPER_POROSITY - 0.003), PAPER_GRAINS * 0.02 / 1e3, 0.006,
                                             color="tab:red", alpha=0.2, label="paper: 129,000 ± 1%, 0.337 ± 0.003"))
    c.set_xlabel("grains in the paper's box at porosity 0.337 (thousands)")
    c.set_ylabel("compacted porosity (seed mean ± sd)")
    c.set_title("each tail alone")
    c.set_ylim(0.329, 0.3515)
    c.legend(fontsize=8, loc="upper left")
    c.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("build")
    ap.add_argument("--cube", type=float, default=12e-3)
    ap.add_argument("--seeds", default="1,2,3,4,5")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", default="bench-out/gradation_fit")
    ap.add_argument("--figure")
    args = ap.parse_args()
    binary = pathlib.Path(args.build).resolve() / "bin" / "shearperm"
    out = pathlib.Path(args.out)
    seeds = [int(s) for s in args.seeds.split(",")]
    curves = curve_set()
    with cf.ThreadPoolExecutor(args.jobs) as pool:
        jobs = [pool.submit(compaction, binary, out, name, pts, args.cube, s) for name, pts in curves.items() for s in seeds]
        rows = [j.result() for j in jobs]
    write_csv(out / "runs.csv", rows)
    summary = summarise(rows, curves)
    write_csv(out / "curves.csv", summary)
    print(table(summary))
    fitted = fit(summary)
    if fitted:
        d_max, d_min = fitted
        print(f"\nfit: the count-matched family reaches porosity {PAPER_POROSITY} at d_max = {d_max * 1e3:.3f} mm, "
              f"d_min = {d_min * 1e3:.3f} mm (mean grain volume {mean_grain_volume(points(d_min, d_max)) * 1e9:.4f} mm^3)")
    else:
        print("\nfit: the count-matched family does not bracket the paper's porosity")
    if args.figure:
        figure(args.figure, summary, curves, fitted)


if __name__ == "__main__":
    main()
