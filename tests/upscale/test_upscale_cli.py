"""`shearperm upscale` and `shearperm fit-kc` on the command line. Run by ctest with the shearperm
binary as argument.
- fit-kc on synthetic Kozeny-Carman data with known k0 (the paper's 5,231 darcy) and 8% log-normal
  noise: k0, its standard error, the 95% bounds and R² against an independent computation with
  scipy (curve_fit's covariance, scipy.stats.t), in linear and log space; the true k0 inside the bounds.
- upscale on layers in series: k_fem equals the harmonic mean (and k_harmonic) to 1e-10, with the
  fluxes in balance; a wall of closed cells: k_fem = 0, not a failure.
- bad input (negative k, a tensor that is not positive definite, wrong counts, JSON syntax, one
  point to fit, a missing column, a bad --refine) gets exit code 2, one line naming the file, and
  no output file."""
import csv
import json
import os
import shutil
import subprocess
import sys
import tempfile

import numpy as np
from scipy import optimize, stats

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "cli"))
from cli_checks import one_line_failure  # noqa: E402

binary = sys.argv[1]
work = tempfile.mkdtemp(prefix="shearperm-upscale-")
failures = []
DARCY = 9.869233e-13


def run(*args):
    return subprocess.run([binary, *args], capture_output=True, text=True, timeout=120)


def write(name, text):
    path = os.path.join(work, name)
    with open(path, "w") as f:
        f.write(text)
    return path


def close(label, a, b, rel):
    if not abs(a - b) <= rel * abs(b):
        failures.append(f"{label}: {a!r} against {b!r} (relative tolerance {rel})")


# Kozeny-Carman against scipy
rng = np.random.default_rng(11)
k0_true = 5231 * DARCY
phi = rng.uniform(0.30, 0.45, 24)
f = phi ** 3 / (1 - phi) ** 2
k = k0_true * f * np.exp(rng.normal(0, 0.08, phi.size))
with open(os.path.join(work, "cells.csv"), "w", newline="") as out:
    w = csv.writer(out)
    w.writerow(["porosity", "k_lbm"])
    w.writerows(zip(phi, k))
t = stats.t.ppf(0.975, phi.size - 1)
for space in ("linear", "log"):
    res = run("fit-kc", os.path.join(work, "cells.csv"), "--k-column", "k_lbm", "--space", space)
    if res.returncode != 0:
        failures.append(f"fit-kc --space {space}: {res.stderr}")
        continue
    got = json.loads(res.stdout)
    if space == "linear":
        (k0,), cov = optimize.curve_fit(lambda x, c: c * x, f, k, p0=[1e-9])
        se = np.sqrt(cov[0, 0])
        low, high = k0 - t * se, k0 + t * se
        y, fitted = k, k0 * f
    else:
        (c,), cov = optimize.curve_fit(lambda x, c: c + x, np.log(f), np.log(k), p0=[-19.0])
        k0, se_log = np.exp(c), np.sqrt(cov[0, 0])
        se, low, high = k0 * se_log, np.exp(c - t * se_log), np.exp(c + t * se_log)
        y, fitted = np.log(k), c + np.log(f)
    r2 = 1 - np.sum((y - fitted) ** 2) / np.sum((y - y.mean()) ** 2)
    close(f"{space} k0", got["k0"], k0, 1e-7)
    close(f"{space} standard error", got["standard_error"], se, 1e-5)
    close(f"{space} lower bound", got["ci95"][0], low, 1e-6)
    close(f"{space} upper bound", got["ci95"][1], high, 1e-6)
    close(f"{space} R²", got["r2"], r2, 1e-8)
    close(f"{space} k0 in darcy", got["k0_darcy"], k0 / DARCY, 1e-7)
    close(f"{space} diameter", got["d"], np.sqrt(180 * k0), 1e-7)
    if not got["ci95"][0] < k0_true < got["ci95"][1]:
        failures.append(f"{space}: the true k0 {k0_true} is outside the 95% bounds {got['ci95']}")
    if got["n"] != phi.size:
        failures.append(f"{space}: n = {got['n']}")

# upscale: layers in series and a closed wall
layers = [1e-12, 8e-12, 3e-13]
field = write("series.json", json.dumps({"cells": [3, 1, 1], "cell_size": [4e-3, 4e-3, 4e-3], "k": layers}))
res = run("upscale", field, "--axis", "x", "--refine", "4", "-o", os.path.join(work, "series_out.json"))
if res.returncode != 0:
    failures.append(f"upscale series: {res.stderr}")
else:
    got = json.loads(res.stdout)
    harmonic = 3 / sum(1 / v for v in layers)
    close("series k_fem", got["k_fem"], harmonic, 1e-10)
    close("series k_harmonic", got["k_harmonic"], harmonic, 1e-12)
    close("series k_arithmetic", got["k_arithmetic"], sum(layers) / 3, 1e-12)
    if not got["flux_mismatch"] < 1e-10 or json.load(open(os.path.join(work, "series_out.json")))["k_fem"] != got["k_fem"]:
        failures.append(f"series: flux mismatch {got['flux_mismatch']} or -o file differs")
wall = write("wall.json", json.dumps({"cells": [3, 2, 1], "cell_size": [1e-3, 1e-3, 1e-3], "k": [1e-12, 0, 1e-12, 1e-12, 0, 1e-12]}))
res = run("upscale", wall, "--axis", "x", "--refine", "2")
if res.returncode != 0 or json.loads(res.stdout)["k_fem"] != 0 or json.loads(res.stdout)["open_path"]:
    failures.append(f"closed wall: rc {res.returncode} {res.stdout[:300]} {res.stderr}")


# bad input: one line naming the file, exit code 2, no output file
def expect_bad(label, args, must_mention):
    out = os.path.join(work, "bad_" + label.replace(" ", "_") + ".json")
    res = run(*args, "-o", out)
    failures.extend(one_line_failure(label, res, must_mention))
    if res.returncode != 2:
        failures.append(f"{label}: exit code {res.returncode}, not 2")
    if os.path.exists(out):
        failures.append(f"{label}: an output file was written")


def field_file(label, body):
    return write(label.replace(" ", "_") + ".json", body)


good = {"cells": [2, 1, 1], "cell_size": [1e-3, 1e-3, 1e-3], "k": [1e-12, 2e-12]}
expect_bad("negative k", ["upscale", field_file("negative k", json.dumps(dict(good, k=[1e-12, -2e-12])))], "k[1]")
expect_bad("not finite", ["upscale", field_file("not finite", json.dumps(good).replace("2e-12", "\"inf\""))], "k[1]")
expect_bad("indefinite tensor", ["upscale", field_file("indefinite", json.dumps(dict(good, k=[1e-12, [1e-12, 1e-12, 1e-12, 0, 0, 2e-12]])))], "positive definite")
expect_bad("wrong count", ["upscale", field_file("count", json.dumps(dict(good, k=[1e-12])))], "1 permeabilities for")
expect_bad("json syntax", ["upscale", field_file("syntax", '{"cells": [2, 1, 1],\n "cell_size": [1e-3, 1e-3, 1e-3]\n "k": [1, 2]}')], "syntax.json:3")
expect_bad("bad refine", ["upscale", field_file("refine", json.dumps(good)), "--refine", "2,2"], "--refine")
expect_bad("bad axis", ["upscale", field_file("axis", json.dumps(good)), "--axis", "w"], "--axis")
expect_bad("one point", ["fit-kc", write("one.csv", "porosity,k\n0.35,1e-12\n")], "at least 2")
expect_bad("missing column", ["fit-kc", write("nocol.csv", "phi,k\n0.35,1e-12\n0.4,2e-12\n")], "porosity")
expect_bad("porosity out of range", ["fit-kc", write("range.csv", "porosity,k\n0.35,1e-12\n1.4,2e-12\n")], "range.csv")

shutil.rmtree(work, ignore_errors=True)
if failures:
    print("\n".join(failures))
    sys.exit(1)
print("upscale / fit-kc CLI: all checks passed")
