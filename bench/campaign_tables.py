"""Markdown tables of finished `shearperm reproduce` campaigns, side by side (the README's campaign
tables are printed by this script; it reads only OUT/'s files).

Usage: /usr/bin/python3 bench/campaign_tables.py OUT [OUT2 ...] [--label NAME ...]

Prints: wall time per stage (from stages.json: seconds, jobs run, and the summed single-core time
of the LBM jobs), the headline numbers beside the paper's with their tolerance bands
(results.json), k band / host along y at every strain (cells.csv), FEM and the three means against
the block's direct solve (block.csv, upscale.csv) and the cross-checks (crosschecks.json)."""
import argparse
import csv
import json
import math
import os
import sys

STAGES = ["shear", "band", "voxelize", "morph", "perm", "upscale", "kc", "rev", "block", "crosschecks", "calibrate", "results", "report"]
JOB_TIMED = {"perm": "perm", "block": "block"}  # stages whose job files carry the solve's wall_s


def fail(path, what):
    sys.stderr.write(f"{path}: {what}; run `shearperm reproduce` on it first\n")
    sys.exit(2)


def read_json(path):
    if not os.path.exists(path):
        fail(path, "missing")
    with open(path) as f:
        return json.load(f)


def read_csv(path):
    if not os.path.exists(path):
        fail(path, "missing")
    with open(path) as f:
        return list(csv.DictReader(f))


def job_seconds(out, stage):
    """Summed wall time of a stage's single-threaded LBM jobs (one core each)."""
    folder = os.path.join(out, "jobs", stage)
    if not os.path.isdir(folder):
        return None
    total = 0.0
    for name in os.listdir(folder):
        with open(os.path.join(folder, name)) as f:
            total += json.load(f).get("result", {}).get("wall_s", 0.0)
    return total


def fmt(v, digits=3):
    if v is None:
        return "–"
    if isinstance(v, bool):
        return "yes" if v else "**no**"
    if isinstance(v, (int, float)):
        if v == 0 or (1e-3 <= abs(v) < 1e5):
            return f"{v:.{digits}g}"
        return f"{v:.{digits}e}"
    return str(v)


def stage_table(outs, labels):
    print("| stage | " + " | ".join(f"{l}: wall s (jobs)" for l in labels) + " |")
    print("|---|" + "---|" * len(outs))
    totals = [0.0] * len(outs)
    ledgers = [read_json(os.path.join(o, "stages.json"))["stages"] for o in outs]
    for s in STAGES:
        cells = []
        for i, (o, led) in enumerate(zip(outs, ledgers)):
            e = led.get(s)
            if e is None:
                cells.append("–")
                continue
            totals[i] += e.get("wall_s", 0.0)
            adopted = e.get("status") == "skipped" and e.get("wall_s", 0.0) == 0.0  # e.g. a shear run copied in
            text = "adopted" if adopted else f"{e.get('wall_s', 0.0):.0f} ({e.get('jobs_run', 0)})"
            if s in JOB_TIMED:
                js = job_seconds(o, JOB_TIMED[s])
                if js:
                    text += f", {js:.0f} core-s"
            cells.append(text)
        print(f"| {s} | " + " | ".join(cells) + " |")
    print("| **total** | " + " | ".join(f"**{t:.0f}**" for t in totals) + " |")


def headline_table(outs, labels):
    results = [read_json(os.path.join(o, "results.json")) for o in outs]
    print("| quantity | paper | tolerance | " + " | ".join(labels) + " |")
    print("|---|---|---|" + "---|" * len(outs))
    for h in results[0]["headline"]:
        band = f"{fmt(h['low'])} – {fmt(h['high'])}" if "low" in h else "–"
        row = [f"{fmt(next(x for x in r['headline'] if x['name'] == h['name'])['value'])}"
               + ("" if h.get("within") is None else (" ✓" if next(x for x in r['headline'] if x['name'] == h['name'])["within"] else " ✗"))
               for r in results]
        print(f"| {h.get('what', h['name'])} | {fmt(h.get('paper'))} | {band} | " + " | ".join(row) + " |")
    def closest(c):
        if not isinstance(c, dict):
            return "–"
        n = c.get("counts", {})
        mark = "" if c.get("within") is None else (" ✓" if c["within"] else " ✗")
        return f"{c.get('most_often')}{mark} (a {n.get('arithmetic', 0)}, g {n.get('geometric', 0)}, h {n.get('harmonic', 0)})"

    for key, what in (("closest_average_to_fem", "mean closest to the FEM (times chosen over strains and axes)"),
                      ("closest_average_to_block", "mean closest to the block's direct solve")):
        paper = results[0].get(key, {}).get("paper") if isinstance(results[0].get(key), dict) else None
        print(f"| {what} | {fmt(paper)} | – | " + " | ".join(closest(r.get(key)) for r in results) + " |")


def band_host_table(outs, labels):
    print("| strain | " + " | ".join(f"{l}: k_y band / host (φ band, φ host)" for l in labels) + " |")
    print("|---|" + "---|" * len(outs))
    per = []
    for o in outs:
        rows = [r for r in read_csv(os.path.join(o, "cells.csv")) if r["axis"] == "y"]
        by = {}
        for r in rows:
            by.setdefault(r["strain"], {}).setdefault(r["zone"], []).append(r)
        per.append(by)
    for s in sorted(set().union(*[set(p) for p in per]), key=float):
        cells = []
        for by in per:
            z = by.get(s)
            if not z:
                cells.append("–")
                continue
            mean = lambda zone, key: sum(float(r[key]) for r in z[zone]) / len(z[zone])
            kb, kh = mean("shear band", "k"), mean("host matrix", "k")
            cells.append(f"{kb / kh:.2f} ({mean('shear band', 'porosity'):.3f}, {mean('host matrix', 'porosity'):.3f})" if kh > 0 else "–")
        print(f"| {float(s):.0%} | " + " | ".join(cells) + " |")


def block_table(out):
    rows = read_csv(os.path.join(out, "block.csv"))
    if not rows:
        print("(no block solve in this campaign)")
        return
    print("| strain | axis | k block (darcy) | FEM / block | arithmetic / block | geometric / block | harmonic / block | closest to block | block steps |")
    print("|---|---|---|---|---|---|---|---|---|")
    darcy = 9.869233e-13
    for r in rows:
        kb = float(r["k_block"])
        ratio = lambda key: f"{float(r[key]) / kb:.3f}" if kb > 0 else "–"
        print(f"| {float(r['strain']):.0%} | {r['axis']} | {kb / darcy:.0f} | {ratio('k_fem')} | {ratio('k_arithmetic')} | {ratio('k_geometric')} | "
              f"{ratio('k_harmonic')} | {r['closest_to_block']} | {r['steps']} |")


def crosscheck_lines(out, label):
    x = read_json(os.path.join(out, "crosschecks.json"))
    vdb = x.get("openvdb")
    if isinstance(vdb, list):
        print(f"- {label}, OpenVDB: {sum(r['voxels_differing'] for r in vdb)} voxels differ of {sum(r['voxels'] for r in vdb)} ({len(vdb)} images)")
    cg = x.get("cgal")
    if isinstance(cg, list):
        print(f"- {label}, CGAL: Crofton / CGAL area " + ", ".join(f"{r['zone']} {r['crofton_over_cgal']:.4f}" for r in cg))
    of = x.get("openfoam")
    if isinstance(of, dict) and "cells" in of:
        parts = [f"{r['zone']} LBM / OpenFOAM {r['lbm_over_openfoam']:.3f} (OpenFOAM {r['wall_s']:.0f} s)" for r in of["cells"]]
        bh = of.get("band_over_host", {})
        if bh:
            parts.append(f"band / host {bh['lbm']:.3f} (LBM) vs {bh['openfoam']:.3f} (OpenFOAM)")
        print(f"- {label}, OpenFOAM at {of['cells'][0]['strain']:.0%} along {of['cells'][0]['axis']}: " + "; ".join(parts))
    for code in ("openvdb", "cgal", "openfoam"):
        if isinstance(x.get(code), dict) and "skipped" in x[code]:
            print(f"- {label}, {code}: skipped ({x[code]['skipped']})")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("outs", nargs="+")
    ap.add_argument("--label", action="append")
    a = ap.parse_args()
    labels = a.label or [os.path.basename(os.path.normpath(o)) for o in a.outs]
    if len(labels) != len(a.outs):
        sys.stderr.write("campaign_tables.py: give one --label per OUT\n")
        sys.exit(2)
    print("Wall time per stage\n")
    stage_table(a.outs, labels)
    print("\nHeadline numbers\n")
    headline_table(a.outs, labels)
    print("\nBand / host permeability along y\n")
    band_host_table(a.outs, labels)
    for o, l in zip(a.outs, labels):
        print(f"\nBlock solve against its upscaling ({l})\n")
        block_table(o)
    print("\nCross-checks\n")
    for o, l in zip(a.outs, labels):
        crosscheck_lines(o, l)
    for o in a.outs:
        if not all(math.isfinite(h["value"]) for h in read_json(os.path.join(o, "results.json"))["headline"] if h["value"] is not None):
            sys.stderr.write(f"{o}: a headline number is not finite\n")


if __name__ == "__main__":
    main()
