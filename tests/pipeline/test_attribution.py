"""bench/attribution.py, the attribution table's arithmetic, on stored ensembles: the change of a
row's mean, its standard error sqrt(s_a²/n_a + s_r²/n_r) and Welch's p against values computed here
by hand (and Welch's t from its textbook formula, Welch 1947); a cause on the reference's own
shears (a subset of its seeds) paired seed by seed (mean difference, sd/sqrt(n), the paired t); a
row the cause does not reach (the same values seed by seed) is a dash; the table reaches the
ensemble report (report/ensemble.py).
Run by ctest (no binary needed)."""
import json
import math
import os
import subprocess
import sys
import tempfile

from scipy import stats

here = os.path.dirname(os.path.abspath(__file__))
repo = os.path.join(here, "..", "..")
work = tempfile.mkdtemp(prefix="shearperm-attribution-")
failures = []


def ensemble(path, rows, seeds=(1, 2, 3)):
    os.makedirs(path, exist_ok=True)
    out = []
    for name, values in rows.items():
        n = len(values)
        mean = sum(values) / n
        std = math.sqrt(sum((v - mean) ** 2 for v in values) / (n - 1))
        half = stats.t.ppf(0.975, n - 1) * std / math.sqrt(n)  # Student's t interval, as ensemble.json
        out.append({"name": name, "what": name, "values": values, "n": n, "mean": mean, "std": std, "paper": 2.25, "paper_in_ci95": False,
                    "ci95": [mean - half, mean + half], "min": min(values), "max": max(values)})
    json.dump({"seeds": list(seeds), "rows": out}, open(os.path.join(path, "ensemble.json"), "w"))


def attribution(what, *options):
    """Runs attribution.py on the reference with `options`; its JSON rows by name and the run, or
    (None, run) with a failure recorded."""
    run = subprocess.run([sys.executable, os.path.join(repo, "bench", "attribution.py"), ref, *options, "--json", att],
                         capture_output=True, text=True)
    if run.returncode != 0:
        failures.append(f"attribution.py, {what}: {run.stderr}")
        return None, run
    return {r["name"]: r for r in json.load(open(att))["rows"]}, run


ref, alt = os.path.join(work, "ref"), os.path.join(work, "alt")
ensemble(ref, {"k_ratio": [1.0, 2.0, 3.0], "porosity": [0.30, 0.31, 0.32], "band": [10.0, 10.1, 10.2]})
ensemble(alt, {"k_ratio": [2.0, 3.0, 5.0, 6.0], "porosity": [0.30, 0.31, 0.32], "band": [10.5, 10.6, 10.7]})
att = os.path.join(ref, "attribution.json")
rows, res = attribution("other shears", "--cause", f"grains=A={alt}")
if rows is not None:
    k = rows["k_ratio"]["causes"]["grains=A"]
    # by hand: means 2 and 4, variances 1 and 10/3, n 3 and 4
    se = math.sqrt(1 / 3 + (10 / 3) / 4)
    t = 2 / se
    df = se**4 / ((1 / 3) ** 2 / 2 + ((10 / 3) / 4) ** 2 / 3)  # Welch-Satterthwaite
    p = 2 * stats.t.sf(t, df)
    for what, got, want in (("delta", k["delta"], 2.0), ("se", k["se"], se), ("p", k["p"], p)):
        if abs(got - want) > 1e-12 * max(1, abs(want)):
            failures.append(f"k_ratio {what}: {got}, by hand {want}")
    same = rows["porosity"]["causes"]["grains=A"]
    if same["delta"] != 0 or same["se"] != 0:
        failures.append(f"porosity, the same values seed by seed: {same}, expected a change of exactly 0 ± 0")
    # each mean in the other's 95% interval: k_ratio's 2 lies in [4 ± 3.18 · 1.83 / 2] = [1.09, 6.91]
    # and 4 in [2 ± 4.30 · 1 / √3] = [-0.48, 4.48]: yes; band's 10.1 and 10.6 are 0.5 apart against
    # half-widths of 4.30 · 0.1 / √3 = 0.25: no; porosity, the same values: yes
    for name, want in (("k_ratio", True), ("band", False), ("porosity", True)):
        got = rows[name]["causes"]["grains=A"]["means_within_each_others_ci95"]
        if got is not want:
            failures.append(f"{name}: means within each other's 95% interval {got}, by hand {want}")
    if k["paired"] or same["paired"]:
        failures.append("grains=A (other shears) taken as paired")
    if "| — |" not in res.stdout:
        failures.append("the unreached row is not a dash in the Markdown table:\n" + res.stdout)
    rep = subprocess.run([sys.executable, os.path.join(repo, "report", "ensemble.py"), ref, "--quiet"], capture_output=True, text=True)
    page = os.path.join(ref, "ensemble_report", "index.html")
    # the report's seed figures need seed_N/ directories; this ensemble has none, so only the tables are checked
    if rep.returncode != 0 or "Attribution" not in open(page).read() or "+2 ± " not in open(page).read():
        failures.append(f"ensemble report without the attribution table: {rep.returncode} {rep.stderr[-500:]}")
# a cause on the reference's own shears (same_shears.sh) for seeds 1 and 3 only: the porosity (a
# DEM row) is the reference's seed by seed, so its change is a dash and the others are paired:
# k_ratio's differences 1.5 - 1 and 3.7 - 3 are 0.5 and 0.7: mean 0.6, sd 0.1414, se 0.1, t 6, 1 df
same_dir = os.path.join(work, "same")
ensemble(same_dir, {"k_ratio": [1.5, 3.7], "porosity": [0.30, 0.32], "band": [10.0, 10.2]}, seeds=(1, 3))
rows, _ = attribution("same shears", "--same-shears", f"voxel={same_dir}")
if rows is not None:
    k = rows["k_ratio"]["causes"]["voxel"]
    p = 2 * stats.t.sf(6.0, 1)
    for what, got, want in (("delta", k["delta"], 0.6), ("se", k["se"], 0.1), ("p", k["p"], p)):
        if abs(got - want) > 1e-9 * max(1, abs(want)):
            failures.append(f"same shears, k_ratio {what}: {got}, by hand {want}")
    if not k["paired"]:
        failures.append("same shears: not taken as paired")
    for name in ("porosity", "band"):
        c = rows[name]["causes"]["voxel"]
        if c["delta"] != 0 or c["se"] != 0:
            failures.append(f"same shears, {name} the reference's values on seeds 1 and 3: {c}, expected exactly 0 ± 0")
# a new shear on the same packings (a servo setting) for seeds 1 and 2: the compaction's porosity is
# the reference's on those seeds (a dash), k_ratio is Welch's: means 3 and 2, so +1
servo_dir = os.path.join(work, "servo")
ensemble(servo_dir, {"k_ratio": [2.0, 4.0], "porosity": [0.30, 0.31], "band": [10.3, 10.4]}, seeds=(1, 2))
rows, _ = attribution("subset of seeds", "--cause", f"servo={servo_dir}")
if rows is not None:
    if rows["porosity"]["causes"]["servo"]["delta"] != 0 or rows["porosity"]["causes"]["servo"]["se"] != 0:
        failures.append(f"subset of seeds, porosity the reference's on seeds 1 and 2: {rows['porosity']['causes']['servo']}, expected a dash")
    if abs(rows["k_ratio"]["causes"]["servo"]["delta"] - 1.0) > 1e-12:
        failures.append(f"subset of seeds, k_ratio: {rows['k_ratio']['causes']['servo']}, by hand +1")
bad = subprocess.run([sys.executable, os.path.join(repo, "bench", "attribution.py"), os.path.join(work, "none")], capture_output=True, text=True)
if bad.returncode == 0 or "ensemble.json" not in bad.stderr:
    failures.append(f"a missing ensemble: exit {bad.returncode}, {bad.stderr!r}")
if failures:
    print("\n".join(failures))
    sys.exit(1)
print("attribution: all checks passed")
