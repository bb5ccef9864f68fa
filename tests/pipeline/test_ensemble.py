"""Seed ensembles (`shearperm reproduce --seeds`, `shearperm ensemble`). Run by ctest with the
shearperm binary as argument.
- the statistics against scipy on stored numbers: five seeds' results.json made from the report
  fixture's, each headline value scaled by a stored factor; `shearperm ensemble` must give scipy's
  mean, sample standard deviation, 95% Student-t interval, min and max of every row, the flags
  (paper inside the interval, inside the range) and the count of seeds within each band;
- a real ensemble of tests/pipeline/tiny.toml (two seeds, the calibrate, block, specimen and cross-check
  stages off) killed by SIGKILL during the second seed and rerun with the same command: the first
  seed is reused whole (every stage skipped), the second finishes, ensemble.json holds both seeds'
  values as their own results.json have them, and the two packings differ;
- bad --seeds (backwards, repeated, not a number) and a missing seed get exit code 2 and one line."""
import csv
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time

import numpy as np
from scipy import stats

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "cli"))
from cli_checks import one_line_failure  # noqa: E402

binary = sys.argv[1]
here = os.path.dirname(os.path.abspath(__file__))
work = tempfile.mkdtemp(prefix="shearperm-ensemble-")
env = dict(os.environ, OMP_NUM_THREADS="1")
failures = []


def run(*args):
    return subprocess.run([binary, "--quiet", *args], capture_output=True, text=True, timeout=900, env=env)


# ---- the statistics against scipy, on stored numbers ----
fixture = json.load(open(os.path.join(here, "..", "report", "tiny_campaign", "results.json")))
factors = {1: 0.97, 2: 1.02, 3: 1.00, 4: 1.05, 5: 0.99}
DROPPED = "kc_r2"
stored = os.path.join(work, "stored")
for seed, f in factors.items():
    r = json.loads(json.dumps(fixture))
    for e in r["headline"]:
        if isinstance(e.get("value"), (int, float)):
            e["value"] *= f
            if e.get("low") is not None:
                e["within"] = e["low"] <= e["value"] <= e["high"]
    if seed == 3:  # a seed whose results lack a row (e.g. from a campaign without that stage)
        r["headline"] = [e for e in r["headline"] if e["name"] != DROPPED]
    os.makedirs(os.path.join(stored, f"seed_{seed}"))
    json.dump(r, open(os.path.join(stored, f"seed_{seed}", "results.json"), "w"))
res = run("ensemble", stored, "--seeds", "1-5")
if res.returncode != 0:
    failures.append(f"ensemble on stored numbers: {res.stderr}")
else:
    ens = json.load(open(os.path.join(stored, "ensemble.json")))
    rows = {r["name"]: r for r in ens["rows"]}
    with open(os.path.join(stored, "ensemble.csv")) as fcsv:
        csv_rows = {r["name"]: r for r in csv.DictReader(fcsv)}
    numeric = [e for e in fixture["headline"] if isinstance(e.get("value"), (int, float))]
    if set(rows) != {e["name"] for e in numeric} or set(csv_rows) != set(rows):
        failures.append(f"ensemble rows {sorted(rows)} against the numeric headline rows {sorted(e['name'] for e in numeric)}")
    for e in numeric:
        row = rows.get(e["name"])
        if row is None:
            continue
        having = [s for s in sorted(factors) if not (s == 3 and e["name"] == DROPPED)]
        v = np.array([e["value"] * factors[s] for s in having])
        slots = [e["value"] * factors[s] if s in having else None for s in sorted(factors)]
        if len(row["values"]) != len(slots) or any((a is None) != (b is None) or (a is not None and abs(a - b) > 1e-12 * max(1.0, abs(b)))
                                                   for a, b in zip(row["values"], slots)) or row["n"] != len(v):
            failures.append(f"{e['name']}: values {row['values']} (n {row['n']}) against one slot per seed {slots}")
        mean, sd = v.mean(), v.std(ddof=1)
        half = stats.t.ppf(0.975, len(v) - 1) * sd / np.sqrt(len(v))
        expect = {"mean": mean, "std": sd, "min": v.min(), "max": v.max()}
        for key, value in expect.items():
            if abs(row[key] - value) > 1e-12 * max(1.0, abs(value)):
                failures.append(f"{e['name']} {key}: {row[key]} against scipy/numpy {value}")
        for got, want in zip(row["ci95"], (mean - half, mean + half)):
            if abs(got - want) > 1e-9 * max(1.0, abs(want)):
                failures.append(f"{e['name']} ci95: {row['ci95']} against scipy's {mean - half}, {mean + half}")
        if abs(float(csv_rows[e["name"]]["ci95_high"]) - (mean + half)) > 1e-8 * max(1.0, abs(mean + half)):
            failures.append(f"ensemble.csv {e['name']} ci95_high {csv_rows[e['name']]['ci95_high']} against {mean + half}")
        paper = e.get("paper")
        if isinstance(paper, (int, float)):
            if row["paper_in_ci95"] != bool(mean - half <= paper <= mean + half) or row["paper_in_range"] != bool(v.min() <= paper <= v.max()):
                failures.append(f"{e['name']}: paper flags {row['paper_in_ci95']}, {row['paper_in_range']} for paper {paper}")
        if e.get("low") is not None and row["seeds_within"] != int(sum(e["low"] <= x <= e["high"] for x in v)):
            failures.append(f"{e['name']}: seeds_within {row['seeds_within']}")

    page = os.path.join(stored, "ensemble_report", "index.html")
    if not os.path.exists(page) or open(page).read().count("<tr>") != len(rows) + 1:
        failures.append(f"ensemble_report/index.html: missing or not one table row per ensemble row ({len(rows)})")

# the report's mean curve: each seed interpolated on the grid, then averaged (NaN beyond a seed's end)
sys.path.insert(0, os.path.join(here, "..", "..", "report"))
import ensemble as ensemble_report  # noqa: E402
grid = np.linspace(0, 0.2, 21)
a_x, a_y = np.linspace(0, 0.2, 7), np.linspace(0, 0.2, 7) ** 2
b_x, b_y = np.linspace(0, 0.1, 5), 1 + np.linspace(0, 0.1, 5)
got = ensemble_report.mean_curve([(a_x, a_y), (b_x, b_y)], grid)
want = np.where(grid <= 0.1, 0.5 * (np.interp(grid, a_x, a_y) + np.interp(grid, b_x, b_y)), np.interp(grid, a_x, a_y))
if not np.allclose(got, want, rtol=1e-12, atol=0):
    failures.append(f"report/ensemble.py mean_curve {got} against {want}")

# ---- bad input ----
failures.extend(one_line_failure("backwards seeds", run("ensemble", stored, "--seeds", "5-1"), "runs backwards"))
failures.extend(one_line_failure("repeated seed", run("ensemble", stored, "--seeds", "1,2,1"), "given twice"))
failures.extend(one_line_failure("not a seed", run("ensemble", stored, "--seeds", "1,x"), "not a whole number"))
failures.extend(one_line_failure("missing seed", run("ensemble", stored, "--seeds", "1-6"), "seed_6"))

# ---- a real ensemble, killed during its second seed and resumed ----
scene = os.path.join(here, "tiny.toml")
cheap = ["--set", "campaign.calibrate=false", "--set", "campaign.block=false", "--set", "campaign.specimen=false", "--set", "campaign.crosschecks=[]", "--set", "run.profile_every=0"]
out = os.path.join(work, "ens")
cmd = [binary, "--quiet", "reproduce", scene, "-o", out, "--seeds", "2-3", *cheap]
proc = subprocess.Popen(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
second = os.path.join(out, "seed_3", "shear")
deadline = time.time() + 800
while time.time() < deadline and proc.poll() is None and not os.path.isdir(second):
    time.sleep(0.2)
time.sleep(2)
killed_in_second = proc.poll() is None
proc.send_signal(signal.SIGKILL)
proc.wait()
if not killed_in_second:
    failures.append("the ensemble finished (or failed) before the kill; the test did not kill it during the second seed")
first_ledger = json.load(open(os.path.join(out, "seed_2", "stages.json")))["stages"] if os.path.exists(os.path.join(out, "seed_2", "stages.json")) else {}
res = subprocess.run(cmd, capture_output=True, text=True, timeout=900, env=env)
if res.returncode != 0:
    failures.append(f"the resumed ensemble failed: {res.stderr}")
else:
    ens = json.loads(res.stdout)
    ledger2 = json.load(open(os.path.join(out, "seed_2", "stages.json")))["stages"]
    not_skipped = [n for n, s in ledger2.items() if s["status"] != "skipped"]
    if not_skipped or not first_ledger:
        failures.append(f"the finished first seed was not reused whole on the rerun: {not_skipped}")
    per_seed = {s: {r["name"]: r["value"] for r in json.load(open(os.path.join(out, f"seed_{s}", "results.json")))["headline"]} for s in (2, 3)}
    for row in ens["rows"]:
        want = [per_seed[2].get(row["name"]), per_seed[3].get(row["name"])]
        if row["values"] != want or row["n"] != sum(isinstance(x, (int, float)) for x in want):
            failures.append(f"ensemble row {row['name']}: values {row['values']} against the seeds' {want}")
    scenes = [json.load(open(os.path.join(out, f"seed_{s}", "shear", "scene.json"))) for s in (2, 3)]
    compactions = [json.load(open(os.path.join(out, f"seed_{s}", "shear", "compaction.json"))) for s in (2, 3)]
    if [sc["packing"]["seed"] for sc in scenes] != [2, 3] or compactions[0]["porosity"] == compactions[1]["porosity"]:
        failures.append(f"the seeds' packings: seeds {[sc['packing']['seed'] for sc in scenes]}, porosities {[c['porosity'] for c in compactions]}")

shutil.rmtree(work, ignore_errors=True)
if failures:
    print("\n".join(failures))
    sys.exit(1)
print("ensemble: statistics as scipy's on stored numbers; a killed two-seed ensemble resumed, the finished seed reused whole")
