"""Checks of a finished campaign directory that recompute its numbers from the files they come
from (used by test_reproduce_cli.py; each returns a list of problems, empty when it holds)."""
import csv
import json
import math
import os
import shutil
import signal
import subprocess
import time

DARCY = 9.869233e-13  # m², 1 darcy
BLOCK_BOUND = 0.05  # |FEM / direct block solve - 1|: 0.7-1.7% measured on tests/pipeline/tiny.toml (4 strain-axis pairs), held at ~3x


def headline_problems(out):
    """results.json's headline numbers against the same numbers recomputed here from cells.csv
    (9 digits), kc.json, the shear's history.csv and compaction.json, and each within flag against
    its band; the closest-average counts against upscale.csv."""
    failures = []
    with open(os.path.join(out, "cells.csv")) as f:
        rows = list(csv.DictReader(f))
    results = {r["name"]: r for r in json.load(open(os.path.join(out, "results.json")))["headline"]}
    last = max(float(r["strain"]) for r in rows)
    at_last = [r for r in rows if float(r["strain"]) == last]

    def zone_mean(zone, column, axis="y"):
        v = [float(r[column]) for r in at_last if r["zone"] == zone and r["axis"] == axis]
        return sum(v) / len(v)

    kc_now = json.load(open(os.path.join(out, "kc.json")))
    history = list(csv.DictReader(l for l in open(os.path.join(out, "shear", "history.csv")) if not l.startswith("#")))
    compaction = json.load(open(os.path.join(out, "shear", "compaction.json")))
    by_cell = {}
    for r in at_last:
        by_cell.setdefault(r["cell"], {})[r["axis"]] = float(r["k"])
    aniso = [c["y"] / c["x"] for c in by_cell.values() if c.get("x", 0) > 0 and c.get("y", 0) > 0]
    recomputed = {
        "peak_friction_angle_deg": math.degrees(math.atan(max(float(h["stress_ratio"]) for h in history))),
        "compacted_porosity": compaction["porosity"],
        "porosity_band_cells": zone_mean("shear band", "porosity"),
        "porosity_host_cells": zone_mean("host matrix", "porosity"),
        "k_band_over_host_y": zone_mean("shear band", "k") / zone_mean("host matrix", "k"),
        "kc_k0_darcy": kc_now["y"]["k0"] / DARCY,
        "kc_d_mm": 1e3 * math.sqrt(180 * kc_now["y"]["k0"]),  # Carman: k0 = d² / 180
        "euler_26_min": min(float(r["euler_26"]) for r in rows),
        "euler_26_max": max(float(r["euler_26"]) for r in rows),
        "surface_to_pore_volume_min": min(float(r["surface_to_pore_volume"]) for r in rows),
        "surface_to_pore_volume_max": max(float(r["surface_to_pore_volume"]) for r in rows),
        "exact_surface_to_pore_volume_min": min(float(r["exact_surface_to_pore_volume"]) for r in rows),
        "exact_surface_to_pore_volume_max": max(float(r["exact_surface_to_pore_volume"]) for r in rows),
        "mean_anisotropy_ky_over_kx": sum(aniso) / len(aniso),
    }
    for name, value in recomputed.items():
        entry = results.get(name)
        if entry is None or entry["value"] is None or abs(entry["value"] - value) > 1e-7 * max(1.0, abs(value)):
            failures.append(f"headline {name}: results.json {entry and entry['value']} against {value} recomputed from the files")
        elif entry["paper"] is not None and entry["within"] != (entry["low"] <= entry["value"] <= entry["high"]):
            failures.append(f"headline {name}: within {entry['within']} for {entry['value']} in [{entry['low']}, {entry['high']}]")
    # the image's measures against the spheres' (two independent methods on each cell): the voxel
    # porosity within 0.01 of the exact one; the voxel S/V below the exact (gaps narrower than a
    # voxel near the contacts are filled, which removes surface, ~1.3 dx / D50 of it on a DEM cell:
    # test_surface_area.cpp) but above 1 - 2 dx / D50 of it (0.6 at tiny.toml's 0.2 mm; 0.66-0.70 measured)
    for r in rows:
        if abs(float(r["porosity"]) - float(r["exact_porosity"])) > 0.01:
            failures.append(f"cell {r['cell']} at {r['strain']}: voxel porosity {r['porosity']} against the spheres' {r['exact_porosity']}")
        sv_ratio = float(r["surface_to_pore_volume"]) / float(r["exact_surface_to_pore_volume"])
        if not 0.6 < sv_ratio < 1.0:
            failures.append(f"cell {r['cell']} at {r['strain']}: voxel S/V {sv_ratio:.3f} of the spheres' exact one")
    closest = json.load(open(os.path.join(out, "results.json")))["closest_average_to_fem"]
    with open(os.path.join(out, "upscale.csv")) as f:
        counts = {m: 0 for m in ("arithmetic", "geometric", "harmonic")}
        for r in csv.DictReader(f):
            counts[r["closest_average"]] += 1
    if closest["counts"] != counts:
        failures.append(f"closest_average_to_fem {closest['counts']} against {counts} counted in upscale.csv")
    return failures


def block_problems(out, rows_expected):
    """block.csv: every direct solve converged, its FEM upscaling within BLOCK_BOUND of it and
    strictly inside the Wiener bounds."""
    with open(os.path.join(out, "block.csv")) as f:
        rows = list(csv.DictReader(f))
    if len(rows) != rows_expected or not all(r["converged"] == "1" and abs(float(r["fem_over_block"]) - 1) < BLOCK_BOUND for r in rows):
        return [f"block.csv: FEM / block {[r['fem_over_block'] for r in rows]} (bound {BLOCK_BOUND}), converged {[r['converged'] for r in rows]}"]
    # the FEM's k lies strictly between the harmonic and arithmetic means of a heterogeneous block
    # (Wiener bounds: the conforming FEM minimises the dissipation over fields that include the
    # uniform gradient, so k_fem <= arithmetic; it is above the true k, itself above harmonic)
    inside = [float(r["k_harmonic"]) < float(r["k_fem"]) < float(r["k_arithmetic"]) for r in rows]
    if not all(inside):
        return [f"block.csv: k_fem not strictly between the harmonic and arithmetic means in rows {[i for i, ok in enumerate(inside) if not ok]}"]
    return []


SPECIMEN_FEM_BAND = (0.8, 1.0)  # FEM of the cell grid / direct k: the cells' no-slip sides only lower k; 0.926 (y), 0.961 (x) measured on tiny.toml


def specimen_problems(out):
    """The specimen stage's table: the direct k along y and x converged and percolating; the
    specimen's porosity equal to the voxel-weighted mean of its grid cells' (they tile its voxels
    exactly: two voxelizations of the same voxel centres); the FEM of the grid within its Wiener
    bounds (harmonic, arithmetic) and below the direct k by under 20%; the mid-plane speed files
    the size of the specimen, non-negative, with flow."""
    failures = []
    spec = json.load(open(os.path.join(out, "specimen.json")))
    if not spec.get("on"):
        return ["specimen.json: the stage is off"]
    rows = {r["axis"]: r for r in spec["rows"]}
    if set(rows) != {"x", "y"}:
        return [f"specimen.json: rows {sorted(rows)}"]
    nx, ny, nz = spec["voxels"]
    cx, cy, cz = spec["cells"]
    pores = voxels = 0.0
    for l in range(cz):
        for j in range(cy):
            for i in range(cx):
                edge = [(n * (p + 1)) // c - (n * p) // c for n, p, c in ((nx, i, cx), (ny, j, cy), (nz, l, cz))]
                cell = json.load(open(os.path.join(out, "jobs", "specimen_cells", f"g{i}_{j}_{l}_x.json")))["result"]
                pores += cell["porosity"] * edge[0] * edge[1] * edge[2]
                voxels += edge[0] * edge[1] * edge[2]
    if voxels != nx * ny * nz or abs(pores / voxels - spec["porosity"]) > 1e-12:
        failures.append(f"specimen porosity {spec['porosity']} against {pores / voxels} from its {cx * cy * cz} cells ({voxels} of {nx * ny * nz} voxels)")
    for axis, r in rows.items():
        ratio = r["k_fem"] / r["k_direct"]
        print(f"specimen {axis}: direct {r['k_direct']:.4e} m2 ({r['direct_steps']} steps), FEM of the grid / direct {ratio:.4f}, "
              f"harmonic {r['k_harmonic'] / r['k_direct']:.4f}, arithmetic {r['k_arithmetic'] / r['k_direct']:.4f}, layers {r['k_layers_kc'] / r['k_direct']:.4f}")
        if not r["direct_converged"] or not SPECIMEN_FEM_BAND[0] < ratio < SPECIMEN_FEM_BAND[1]:
            failures.append(f"specimen {axis}: converged {r['direct_converged']}, FEM / direct {ratio:.4f} outside {SPECIMEN_FEM_BAND}")
        if not r["k_harmonic"] * (1 - 1e-9) <= r["k_fem"] <= r["k_arithmetic"] * (1 + 1e-9):
            failures.append(f"specimen {axis}: FEM {r['k_fem']} outside its Wiener bounds [{r['k_harmonic']}, {r['k_arithmetic']}]")
        speed = [[float(v) for v in line.split(",")] for line in open(os.path.join(out, f"specimen_speed_{axis}.csv")) if not line.startswith("#")]
        if len(speed) != ny or any(len(row) != nx for row in speed) or min(map(min, speed)) < 0 or max(map(max, speed)) <= 0:
            failures.append(f"specimen_speed_{axis}.csv: {len(speed)} rows (want {ny} of {nx}), or negative or no speed")
    return failures


def crosscheck_problems(out, has):
    """crosschecks.json: each code of `has` ({code: present on this build and machine}) that is
    present must have run; one that is not is printed as skipped, with the reason."""
    xc = json.load(open(os.path.join(out, "crosschecks.json")))
    failures = []
    for code, present in has.items():
        entry = xc.get(code)
        ran_it = isinstance(entry, list) or (isinstance(entry, dict) and "cells" in entry)
        if present and not ran_it:
            failures.append(f"crosschecks.json: {code} is available but was not run: {entry}")
        elif not present:
            print(f"crosscheck {code}: SKIPPED here, {entry.get('skipped') if isinstance(entry, dict) else entry}")
    return failures


def headline_values(out):
    return {r["name"]: r["value"] for r in json.load(open(os.path.join(out, "results.json")))["headline"]}


def kill_resume_problems(binary, scene, out, killed, env, values, perm_jobs_total=48):
    """A copy of the finished campaign `out` rerun from perm, killed by SIGKILL once 8 perm jobs
    are stored, then rerun: the same headline `values`, the shear not rerun, and exactly the perm
    jobs the killed run finished reused (the others run)."""
    failures = []
    shutil.copytree(out, killed)
    shutil.rmtree(os.path.join(killed, "jobs", "perm"))  # so that the files counted below are the new run's
    proc = subprocess.Popen([binary, "--quiet", "reproduce", scene, "-o", killed, "--from", "perm"], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    perm_jobs = os.path.join(killed, "jobs", "perm")
    deadline = time.time() + 300
    while time.time() < deadline and proc.poll() is None and (not os.path.isdir(perm_jobs) or len(os.listdir(perm_jobs)) < 8):
        time.sleep(0.02)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    done_before = len(os.listdir(perm_jobs)) if os.path.isdir(perm_jobs) else 0
    res = subprocess.run([binary, "--quiet", "reproduce", scene, "-o", killed], capture_output=True, text=True, timeout=900, env=env)
    if res.returncode != 0:
        return [f"rerun after the kill failed: {res.stderr}"]
    stages = json.loads(res.stdout)["stages"]
    if not 0 < done_before < perm_jobs_total:
        failures.append(f"the kill came at {done_before} of {perm_jobs_total} perm jobs (the test needs it mid-stage)")
    if stages["perm"] != "run" or stages["shear"] != "skipped":
        failures.append(f"rerun after the kill: {stages}")
    if headline_values(killed) != values:
        failures.append(f"results after the kill differ: {headline_values(killed)} vs {values}")
    perm_record = json.load(open(os.path.join(killed, "stages.json")))["stages"]["perm"]
    if perm_record["jobs_reused"] != done_before or perm_record["jobs_run"] != perm_jobs_total - done_before:
        failures.append(f"rerun after the kill: {perm_record['jobs_run']} perm jobs run and {perm_record['jobs_reused']} reused, "
                        f"not {perm_jobs_total - done_before} and the {done_before} the killed run finished")
    return failures
