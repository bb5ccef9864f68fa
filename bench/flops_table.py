#!/usr/bin/python3
"""The DEM's compute floor beside what the kernels reach, from one run of bench/run_dem_bench.sh.

usage: /usr/bin/python3 bench/flops_table.py BUILD [BENCH_OUT]

Runs BUILD/bin/bench_flops (the laws' operations counted per touching pair, and this machine's
measured multiply / add, division and square-root rates at its widest vector level, one thread)
and reads what bench/run_dem_bench.sh left in BENCH_OUT (default bench-out): particle-steps per
second of each code at one thread (dem.jsonl) and the touching contacts of the shearperm runs
(dem/run*_t1/history.csv, the mean of its rows). For each code at one thread it prints the
touching pairs per second, the nanoseconds of a whole step per touching pair, and the share of
that time the law's arithmetic would take at the measured peak: the multiplies and adds at the
peak rate plus the divisions and square roots at theirs (the divider takes both), i.e. the
compute floor if nothing else cost anything.

LIGGGHTS's operations are counted by reading its Hertz and history models (src/normal_model_hertz.h,
surfacesIntersect: 21 multiplies, 3 adds, 3 divisions, 3 square roots; src/tangential_model_history.h,
sticking: 32 multiplies, 16 adds, 1 square root; LIGGGHTS-PUBLIC 3.8); its pair geometry is taken
as ours (the same minimum-image distance, normal and relative velocity).
"""
import csv
import json
import os
import subprocess
import sys

LIGGGHTS_LAW = {"mul": 21 + 32, "add": 3 + 16, "div": 3, "sqrt": 3 + 1}


def mean_contacts(path):
    rows = list(csv.DictReader(open(path)))
    return sum(float(r["contacts"]) for r in rows) / len(rows)


def floor_ns(ops, peak):
    arithmetic = (ops["mul"] + ops["add"]) / peak["mul_add_flops_per_s"]
    divider = ops["div"] / peak["divisions_per_s"] + ops["sqrt"] / peak["square_roots_per_s"]
    return 1e9 * (arithmetic + divider)


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    build, out = sys.argv[1], sys.argv[2] if len(sys.argv) > 2 else "bench-out"
    jsonl = os.path.join(out, "dem.jsonl")
    if not os.path.exists(jsonl):
        sys.exit(f"{jsonl}: missing; run `STEPS=1000 bash bench/run_dem_bench.sh {build}` first")
    flops = json.loads(subprocess.run([os.path.join(build, "bin", "bench_flops")], capture_output=True, text=True, check=True).stdout)
    cases = {c["case"]: c for c in flops["cases"]}
    peak = flops["peak"]
    geometry = next(c for name, c in cases.items() if name.startswith("geometry"))
    sticking = cases["Hertz-Mindlin, sticking"]
    ours = {k: geometry[k] + sticking[k] for k in ("mul", "add", "div", "sqrt")}
    liggghts = {k: geometry[k] + LIGGGHTS_LAW[k] for k in ("mul", "add", "div", "sqrt")}
    runs = {(r["code"], r["workers"]): r for r in map(json.loads, open(jsonl))}
    contacts = mean_contacts(os.path.join(out, "dem", "run_vector_t1", "history.csv"))

    print(f"peak, one thread, {peak['level']} ({peak['lanes']} lanes): {peak['mul_add_flops_per_s']:.3g} multiplies + adds/s, "
          f"{peak['divisions_per_s']:.3g} divisions/s, {peak['square_roots_per_s']:.3g} square roots/s")
    print("\n| case | add | mul | div | sqrt | cbrt | compare | flops |")
    print("|---|---|---|---|---|---|---|---|")
    for c in flops["cases"]:
        print(f"| {c['case']} | {c['add']} | {c['mul']} | {c['div']} | {c['sqrt']} | {c['cbrt']} | {c['compare']} | {c['flops']} |")
    print(f"\nbench packing: {contacts:.0f} touching pairs (mean over the run)")
    print("\n| code, one thread | flops per touching pair (div, sqrt) | touching pairs/s | ns per pair, whole step | floor ns | floor / whole step |")
    print("|---|---|---|---|---|---|")
    for code, label, ops in (("shearperm", "shearperm, scalar kernel", ours), ("shearperm_vector", "shearperm, vector kernel", ours),
                             ("liggghts", "LIGGGHTS (its law, our geometry)", liggghts)):
        r = runs[(code, 1)]
        pairs = r["particle_steps_per_s"] / r["particles"] * contacts
        ns = 1e9 / pairs
        f = floor_ns(ops, peak)
        total = ops["mul"] + ops["add"] + ops["div"] + ops["sqrt"]
        print(f"| {label} | {total} ({ops['div']}, {ops['sqrt']}) | {pairs:.3g} | {ns:.1f} | {f:.2f} | {f / ns:.1%} |")


if __name__ == "__main__":
    main()
