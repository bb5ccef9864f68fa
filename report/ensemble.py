#!/usr/bin/python3
"""The report of a seed ensemble (`shearperm reproduce --seeds`): OUT/ensemble_report/index.html with
its figures, from OUT/ensemble.json and each OUT/seed_N/'s files only.

Usage: /usr/bin/python3 report/ensemble.py OUT [--quiet]

Figures: the stress ratio and the dilation against strain (each seed faint, the seeds' mean on a
common strain grid bold, the paper's peak and residual marked), and the band/host k_y ratio against
strain (each seed, the mean, the paper's 2-2.5). Table: every headline row's mean ± std, 95%
interval, min-max, the paper's value and whether the interval and the range hold it (ensemble.csv).
A seed without a file is left out of that figure and named in its caption. Where OUT/attribution.json
is (bench/attribution.py OUT ... --json OUT/attribution.json), its table follows: per headline row
the change of the mean by each cause taken alone, ± its standard error, * where Welch's test puts it
beyond the seed scatter (p < 0.05).
"""
import argparse
import csv
import html
import json
import math
import pathlib
import sys

import numpy as np

GRID = np.linspace(0.0, 0.20, 201)  # strain, for the seeds' mean curves


def history(run):
    lines = [l for l in (run / "shear" / "history.csv").read_text().splitlines() if l and not l.startswith("#")]
    names = lines[0].split(",")
    data = np.array([[float(v) for v in l.split(",")] for l in lines[1:]])
    return {n: data[:, k] for k, n in enumerate(names)}


def band_host_ratio(run):
    """(strains, mean k_y of the band cells / the host cells') from cells.csv."""
    rows = list(csv.DictReader(open(run / "cells.csv")))
    out = {}
    for r in rows:
        if r["axis"] != "y":
            continue
        out.setdefault(float(r["strain"]), {"shear band": [], "host matrix": []}).setdefault(r["zone"], []).append(float(r["k"]))
    xs = sorted(s for s, z in out.items() if z.get("shear band") and z.get("host matrix"))
    return np.array(xs), np.array([np.mean(out[s]["shear band"]) / np.mean(out[s]["host matrix"]) for s in xs])


def mean_curve(curves, grid):
    """The seeds' mean on `grid`, each curve interpolated (NaN where a curve does not reach)."""
    stack = [np.interp(grid, x, y, left=np.nan, right=np.nan) for x, y in curves]
    return np.nanmean(np.array(stack), axis=0) if stack else np.full_like(grid, np.nan)


def row_of(ens, name):
    return next((r for r in ens["rows"] if r["name"] == name), {})


def paper_value(ens, name):
    return row_of(ens, name).get("paper")


def save(fig, dest, name, title, caption, made):
    """Writes the figure beside the page and lists it (file, title, caption) for the page."""
    import matplotlib.pyplot as plt
    fig.tight_layout()
    fig.savefig(dest / name, dpi=110)
    plt.close(fig)
    made.append((name, title, caption))


def figures(out, ens, dest):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    seeds = ens["seeds"]
    runs = {s: out / f"seed_{s}" for s in seeds}
    made, missing = [], []
    hist = {}
    for s, r in runs.items():
        try:
            hist[s] = history(r)
        except OSError:
            missing.append(s)
    fig, (a, b) = plt.subplots(1, 2, figsize=(12, 4.3))
    for key, ax, label in (("stress_ratio", a, "stress ratio τ_xy / σ_yy (–)"), ("volumetric_strain", b, "volumetric strain (dilation +) (%)")):
        scale = 100 if key == "volumetric_strain" else 1
        curves = [(h["strain"], h[key]) for h in hist.values()]
        for s, (x, y) in zip(hist, curves):
            ax.plot(100 * x, scale * y, color="tab:blue", alpha=0.25, lw=1, label="each seed" if s == next(iter(hist)) else None)
        grid = GRID[GRID <= max((x.max() for x, _ in curves), default=0.2)]
        ax.plot(100 * grid, scale * mean_curve(curves, grid), color="tab:blue", lw=2.5, label=f"mean of {len(curves)} seeds")
        ax.set_xlabel("shear strain γ (%)")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    peak, ps, res = paper_value(ens, "peak_friction_angle_deg"), paper_value(ens, "peak_strain"), paper_value(ens, "residual_friction_angle_deg")
    if peak is not None and ps is not None:
        a.plot(100 * ps, math.tan(math.radians(peak)), "k*", ms=12, label="paper peak")
    if res is not None:
        a.axhline(math.tan(math.radians(res)), color="black", ls="--", lw=1, label="paper residual")
    a.legend(fontsize=8)
    b.legend(fontsize=8)
    save(fig, dest, "ensemble_shear.png", "The shear: stress ratio and dilation", "Stress ratio (left) and dilation (right) against shear strain: each seed faint, the seeds' mean "
                 "bold (interpolated on a common strain grid); the paper's peak (star) and residual (dashed) as tan φ."
                 + (f" Seeds without a history: {missing}." if missing else ""), made)
    fig, ax = plt.subplots(figsize=(6.5, 4.3))
    curves = []
    for s, r in runs.items():
        try:
            x, y = band_host_ratio(r)
        except OSError:
            continue
        curves.append((x, y))
        ax.plot(100 * x, y, "o-", color="tab:purple", alpha=0.3, ms=3, label="each seed" if len(curves) == 1 else None)
    if curves:
        grid = np.unique(np.concatenate([x for x, _ in curves]))
        ax.plot(100 * grid, mean_curve(curves, grid), "o-", color="tab:purple", lw=2.5, label=f"mean of {len(curves)} seeds")
    ratio = row_of(ens, "k_band_over_host_y")
    if ratio.get("low") is not None and ratio.get("high") is not None:
        ax.axhspan(ratio["low"], ratio["high"], color="black", alpha=0.08, label=f"paper: {ratio['low']:g}-{ratio['high']:g} at 12%")
    ax.axhline(1.0, color="grey", lw=0.8)
    ax.set_xlabel("shear strain γ (%)")
    ax.set_ylabel("k_y band / k_y host (–)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, dest, "ensemble_band_host.png", "Band over host permeability", "Mean k_y of the band cells over the host cells' against strain: each seed faint, "
         "the mean bold; grey: the paper's band.", made)
    return made


def table(ens):
    head = "<tr><th>quantity</th><th>n</th><th>mean ± std</th><th>95% interval</th><th>min – max</th><th>paper</th><th>paper in interval</th><th>paper in range</th><th>seeds in band</th></tr>"
    rows = []
    for r in ens["rows"]:
        flag = lambda v: "–" if v is None else ("✓" if v else "✗")
        paper = "–" if r.get("paper") is None else f"{r['paper']:.4g}"
        rows.append(f"<tr><td>{html.escape(r.get('what') or r['name'])}</td><td>{r['n']}</td><td>{r['mean']:.4g} ± {r['std']:.2g}</td>"
                    f"<td>{r['ci95'][0]:.4g} – {r['ci95'][1]:.4g}</td><td>{r['min']:.4g} – {r['max']:.4g}</td><td>{paper}</td>"
                    f"<td>{flag(r.get('paper_in_ci95'))}</td><td>{flag(r.get('paper_in_range'))}</td><td>{r.get('seeds_within', 0)} of {r['n']}</td></tr>")
    return "<table>" + head + "".join(rows) + "</table>"


def attribution_section(out):
    path = out / "attribution.json"
    if not path.is_file():
        return ""
    att = json.loads(path.read_text())
    return ("<h2>Attribution: each cause alone</h2><p>The change of each headline mean when one cause alone is changed "
            "(that cause's ensemble minus this one), ± its standard error over the seeds; * where Welch's t test puts it beyond "
            "the seed scatter (p &lt; 0.05); — where the cause does not reach the row.</p>" + attribution_table(att))


def short(x, sign=False):
    """Three significant figures, without an exponent for the sizes the table holds (1e-4 .. 1e5)."""
    if abs(x) >= 100:
        return f"{x:+,.0f}" if sign else f"{x:,.0f}"
    return f"{x:+.3g}" if sign else f"{x:.3g}"


def attribution_table(att):
    causes = att["causes"]
    head = "<tr><th>quantity</th><th>paper</th><th>reference mean ± std (n)</th>" + "".join(f"<th>{html.escape(c)}</th>" for c in causes) + "</tr>"
    rows = []
    for r in att["rows"]:
        cells = []
        for c in causes:
            ch = r["causes"].get(c)
            if ch is None:
                cells.append("<td>n/a</td>")
            elif ch["delta"] == 0 and ch["se"] == 0:
                cells.append("<td>—</td>")
            else:
                cells.append(f"<td>{short(ch['delta'], sign=True)} ± {short(ch['se'])}{' *' if ch['p'] < 0.05 else ''}</td>")
        paper = "–" if r.get("paper") is None else f"{r['paper']:.4g}"
        rows.append(f"<tr><td>{html.escape(r.get('what') or r['name'])}</td><td>{paper}</td><td>{short(r['mean'])} ± {short(r.get('std') or 0)} ({r['n']})</td>"
                    + "".join(cells) + "</tr>")
    return "<table>" + head + "".join(rows) + "</table>"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", type=pathlib.Path)
    ap.add_argument("--quiet", action="store_true")
    a = ap.parse_args()
    path = a.out / "ensemble.json"
    if not path.is_file():
        print(f"{path}:0: missing; run shearperm reproduce SCENE -o {a.out} --seeds LIST first", file=sys.stderr)
        return 2
    ens = json.loads(path.read_text())
    dest = a.out / "ensemble_report"
    dest.mkdir(exist_ok=True)
    made = figures(a.out, ens, dest)
    failed = "".join(f"<li>seed {f['seed']}: {html.escape(f['error'])}</li>" for f in ens.get("failed", []))
    page = ("<!doctype html><html><head><meta charset='utf-8'><title>shearperm seed ensemble</title>"
            "<style>body{font-family:sans-serif;max-width:1100px;margin:auto}td,th{border:1px solid #ccc;padding:3px 6px}"
            "table{border-collapse:collapse;font-size:13px}</style></head><body>"
            f"<h1>Seed ensemble: {len(ens['seeds'])} seeds ({', '.join(map(str, ens['seeds']))})</h1>"
            + (f"<p>Failed seeds:</p><ul>{failed}</ul>" if failed else "")
            + f"<h2>Headline numbers over the seeds</h2><p>{html.escape(ens.get('statistics', ''))}</p>" + table(ens)
            + "".join(f"<h2>{html.escape(t)}</h2><img src='{f}' style='max-width:100%'><p>{html.escape(c)}</p>" for f, t, c in made)
            + attribution_section(a.out)
            + "</body></html>")
    (dest / "index.html").write_text(page)
    if not a.quiet:
        print(json.dumps({"report": str(dest / "index.html")}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
