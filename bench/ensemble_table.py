"""The Markdown table of a seed ensemble's headline numbers (the README's "Results beside the
paper" is printed by it): per row the paper's value and tolerance band, the seeds' mean ± sample
standard deviation, the 95% interval of the mean (Student's t), min – max, how many seeds fall in
the band, and whether the interval holds the paper's value. Reads only ENS/ensemble.json
(`shearperm reproduce SCENE --seeds 1-5 -o ENS` or `shearperm ensemble ENS --seeds ...`).

Usage: /usr/bin/python3 bench/ensemble_table.py ENS [--also LABEL=ENS2 ...]
--also adds a column "LABEL: mean ± sd (n)" of another ensemble (e.g. the former log-normal grains).
"""
import argparse
import json
import pathlib
import sys


def load(ens):
    path = pathlib.Path(ens) / "ensemble.json"
    if not path.is_file():
        sys.stderr.write(f"{path}: missing; run `shearperm ensemble {ens} --seeds LIST` first\n")
        sys.exit(2)
    return json.loads(path.read_text())


def num(x):
    if x is None:
        return "–"
    a = abs(x)
    if a >= 1000:
        return f"{x:,.0f}"
    if a >= 100:
        return f"{x:.0f}"
    if a >= 10:
        return f"{x:.1f}"
    if a >= 1:
        return f"{x:.2f}"
    return f"{x:.3g}"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("ens")
    ap.add_argument("--also", action="append", default=[])
    args = ap.parse_args()
    ens = load(args.ens)
    others = []
    for a in args.also:
        label, sep, path = a.rpartition("=")
        if not sep:
            sys.exit(f"--also {a!r}: expected LABEL=ENS")
        others.append((label, {r["name"]: r for r in load(path)["rows"]}))
    n = len(ens["seeds"])
    head = (f"| quantity | paper | tolerance | {n} seeds: mean ± sd | 95% interval of the mean | min – max | seeds within | paper in the interval |"
            + "".join(f" {label} |" for label, _ in others))
    print(head)
    print("|" + "---|" * (8 + len(others)))
    for r in ens["rows"]:
        band = "–" if r.get("low") is None else f"{num(r['low'])} – {num(r['high'])}"
        inside = {True: "✓", False: "✗"}.get(r.get("paper_in_ci95"), "–")
        cells = [r.get("what") or r["name"], num(r.get("paper")), band, f"{num(r['mean'])} ± {num(r['std'])}",
                 f"{num(r['ci95'][0])} – {num(r['ci95'][1])}", f"{num(r['min'])} – {num(r['max'])}",
                 f"{r.get('seeds_within', 0)} of {r['n']}", inside]
        for _, rows in others:
            o = rows.get(r["name"])
            cells.append("–" if o is None else f"{num(o['mean'])} ± {num(o['std'])} ({o['n']})")
        print("| " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
