"""`shearperm reproduce` on tests/pipeline/tiny.toml (~2,000 grains, shear to 4%, cells at 0 and 4% at
0.2 mm). Run by ctest with the shearperm binary as argument.
- the whole campaign runs; every stage is recorded as run; results.json holds a finite value for
  every headline number; cells.json places the nine band-block cells on a 3 x 3 grid of pitch
  one cell size (Table 1) and three host cells outside it; cells.csv has a row per cell, strain and axis;
  rev.csv a curve of 8 cubes per REV cell and strain, ending at 1; block.csv the direct LBM solve of
  the band block per strain and axis, within 5% of its FEM upscaling; specimen.json the whole
  specimen's direct k along y and x, its porosity that of its grid of cells, the grid's FEM within
  its Wiener bounds and 0-20% below the direct k (campaign_checks.specimen_problems); crosschecks.json: OpenVDB's
  voxelizer equals the seed fill, CGAL's areas and OpenFOAM's k are there (or the reason they are not);
- an unchanged rerun skips every stage and rewrites no job file; a finished shear run of the same
  scene copied into a new OUT/shear/ is adopted (--only band runs on it);
- --dry-run says what would rerun and why and writes nothing; a changed LBM setting reruns perm
  and everything that reads it (rev too), nothing before; a changed refine only the FEM's stages;
- an upgraded morph (its code hash salted) reruns morph and its readers while the shear and the
  LBM are reused, and the new morph's values reach cells.csv and kc.json (recomputed here);
- a campaign directory of the layout before the stage graph is refused with one line;
- a campaign killed by SIGKILL during perm and rerun gives the same results.json as an
  uninterrupted one (wall times aside);
- bad input (an unknown stage, an unknown [campaign] key, a strain that is not a snapshot, --only
  a stage whose inputs are missing) gets exit code 2 and one line."""
import csv
import json
import re
import math
import os
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "cli"))
from cli_checks import one_line_failure  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from campaign_checks import block_problems, crosscheck_problems, headline_problems, kill_resume_problems, specimen_problems  # noqa: E402

binary = sys.argv[1]
scene = os.path.join(os.path.dirname(os.path.abspath(__file__)), "tiny.toml")
work = tempfile.mkdtemp(prefix="shearperm-reproduce-")
env = dict(os.environ, OMP_NUM_THREADS="1")
failures = []


def run(*args, **kw):
    return subprocess.run([binary, "--quiet", *args], capture_output=True, text=True, timeout=900, env=env, **kw)


def stages(res):
    return json.loads(res.stdout)["stages"]


def job_files(out):
    root = os.path.join(out, "jobs")
    return {os.path.join(d, f): os.stat(os.path.join(d, f)).st_mtime_ns for d, _, fs in os.walk(root) for f in fs}


def headline(out):
    return {r["name"]: r["value"] for r in json.load(open(os.path.join(out, "results.json")))["headline"]}


out = os.path.join(work, "out")
res = run("reproduce", scene, "-o", out)
if res.returncode != 0:
    print(f"the campaign failed: {res.stderr}")
    sys.exit(1)
if set(stages(res).values()) != {"run"}:
    failures.append(f"first run: {stages(res)}")
values = headline(out)
for name, v in values.items():
    if v is None or not math.isfinite(v):
        failures.append(f"headline {name} is {v}")
for name in ("k_band_over_host_y", "kc_k0_darcy", "porosity_band_cells", "peak_friction_angle_deg"):
    if name not in values:
        failures.append(f"headline {name} missing")
cells = json.load(open(os.path.join(out, "cells.json")))["cells"]
block = {tuple(c["block"]): c for c in cells if c["block"][0] >= 0}
size = cells[0]["size"]
if len(cells) != 12 or len(block) != 9 or set(block) != {(i, j) for i in range(3) for j in range(3)}:
    failures.append(f"cells.json: {len(cells)} cells, block positions {sorted(block)}")
else:
    for (i, j), c in block.items():
        dx, dy = c["centre"][0] - block[(0, 0)]["centre"][0], c["centre"][1] - block[(0, 0)]["centre"][1]
        if abs(dx - i * size) > 1e-9 or abs(dy - j * size) > 1e-9:
            failures.append(f"block cell {(i, j)} at offset {dx, dy}, not {i * size, j * size}")
    host = [c for c in cells if c["block"][0] < 0]
    if len(host) != 3 or any(c["zone"] != "host matrix" for c in host):
        failures.append(f"host cells: {host}")
with open(os.path.join(out, "cells.csv")) as f:
    rows = list(csv.DictReader(f))
if len(rows) != 12 * 2 * 2 or not all(float(r["k"]) > 0 and r["converged"] == "1" for r in rows):
    failures.append(f"cells.csv: {len(rows)} rows, k > 0 and converged in {sum(float(r['k']) > 0 and r['converged'] == '1' for r in rows)}")

# the headline numbers recomputed from the files they come from (campaign_checks.py)
failures.extend(headline_problems(out))

with open(os.path.join(out, "rev.csv")) as f:
    rev = list(csv.DictReader(f))
# two cells (band, host) x two strains, 8 cubes each; the whole cell is 1 by definition
if len(rev) != 2 * 2 * 8 or not all(abs(float(r["normalized_dissipation"]) - 1) < 1e-9 for r in rev if r["edge_fraction"] == "1"):
    failures.append(f"rev.csv: {len(rev)} rows")

# the direct solve of the band block, per strain and axis, beside its FEM upscaling (campaign_checks.py)
failures.extend(block_problems(out, 4))
failures.extend(specimen_problems(out))

# calibrate: every study present; the finest voxel is its own reference; the TRT stability run at
# the campaign's tau and gradient is the campaign's own solve again (bit for bit: k_error exactly 0);
# dt = safety x the Rayleigh step, so the two short shears' steps are in the ratio of their safeties
cal = json.load(open(os.path.join(out, "calibrate.json")))
for key in ("voxel_measures", "lbm_voxel", "lbm_stability", "dem_timestep", "dem_rate", "dem_stability", "choices", "campaign"):
    if not cal.get(key):
        failures.append(f"calibrate.json has no {key}")
if cal.get("voxel_measures"):
    finest = min(cal["voxel_measures"], key=lambda r: r["voxel"])
    if len(cal["voxel_measures"]) != 2 or any(finest[k] != 0 for k in ("porosity_error", "euler_error", "sv_error")):
        failures.append(f"calibrate voxel_measures: {cal['voxel_measures']}")
if cal.get("lbm_voxel") and not all(r["status"] == "converged" and r["k"] > 0 for r in cal["lbm_voxel"]):
    failures.append(f"calibrate lbm_voxel: {cal['lbm_voxel']}")
stability = cal.get("lbm_stability", [])
own = [r for r in stability if r["collision"] == "trt" and r["tau"] == 1.0 and r["gradient"] == 1e-5]
if len(stability) != 8 or any(r["status"] not in ("converged", "not converged", "diverged") for r in stability) \
        or not own or any(r.get("k_error") != 0 for r in own):
    failures.append(f"calibrate lbm_stability: {stability}")
dem = {r["safety"]: r for r in cal.get("dem_timestep", [])}
STATUSES = ("stable", "energy drift", "servo did not settle", "blow-up")
if set(dem) != {0.3, 0.6} or any(r["status"] not in STATUSES for r in dem.values()):
    failures.append(f"calibrate dem_timestep: {cal.get('dem_timestep')}")
elif all("dt" in r for r in dem.values()) and abs(dem[0.6]["dt"] / dem[0.3]["dt"] - 2) > 1e-12:
    failures.append(f"calibrate dem_timestep: dt {dem[0.3]['dt']} and {dem[0.6]['dt']} not in the ratio 0.6 / 0.3")
rate = {r["inertial_number"]: r for r in cal.get("dem_rate", [])}
if set(rate) != {2e-3, 4e-3} or any(r["status"] not in STATUSES for r in rate.values()):
    failures.append(f"calibrate dem_rate: {cal.get('dem_rate')}")
# the scene's own setting (safety 0.3, I = 2e-3) is one run a seed in both studies, each study's
# reference: the same measures and, against itself, changes of exactly 0
elif "peak_ratio" in dem.get(0.3, {}) and "peak_ratio" in rate[2e-3]:
    for key in ("peak_ratio", "residual_ratio", "dilation", "peak_ratio_std"):
        if dem[0.3][key] != rate[2e-3][key]:
            failures.append(f"calibrate: safety 0.3 and I = 2e-3 are one run, but their {key} differ: {dem[0.3][key]} and {rate[2e-3][key]}")
    for row in (dem[0.3], rate[2e-3]):
        if not row.get("reference") or any(row.get(k + "_change") != 0 for k in ("peak_ratio", "residual_ratio", "dilation")):
            failures.append(f"calibrate: the reference row is not its own reference: {row}")
# one packing a seed: every run of a seed sheared the same compacted packing (its compaction record),
# and the two seeds' packings differ
runs_dir = os.path.join(out, "jobs", "calibrate", "dem_runs")
packings = {}
for seed in ("seed_1", "seed_2"):
    for run_name in sorted(os.listdir(os.path.join(runs_dir, seed))) if os.path.isdir(os.path.join(runs_dir, seed)) else []:
        summary = os.path.join(runs_dir, seed, run_name, "summary.json")
        if os.path.isfile(summary):
            packings.setdefault(seed, []).append(json.dumps(json.load(open(summary))["compaction"], sort_keys=True))
if len(packings) != 2 or any(len(v) != 3 or len(set(v)) != 1 for v in packings.values()) or packings["seed_1"][0] == packings["seed_2"][0]:
    failures.append(f"calibrate: not three runs of one packing per seed, two seeds' packings different: {dict((k, len(v)) for k, v in packings.items())} runs")
fields = sorted(os.listdir(os.path.join(out, "fields"))) if os.path.isdir(os.path.join(out, "fields")) else []
if len(fields) != 2 or not all(f.endswith(".vti") for f in fields):
    failures.append(f"fields/: {fields} (the band and host cells' velocity fields)")

# cross-checks: OpenVDB gives the seed fill's image voxel for voxel; the others run or say why not
xc = json.load(open(os.path.join(out, "crosschecks.json")))
for code in ("openvdb", "cgal", "openfoam"):
    if code not in xc:
        failures.append(f"crosschecks.json has no {code} entry")
# a code that is there must have been run: OpenVDB and CGAL when this build has them (asked of the
# binary itself), OpenFOAM when Debian's is installed; one that is not is reported as skipped here
probe = os.path.join(work, "probe.csv")
open(probe, "w").write("x,y,z,r\n0.5e-3,0.5e-3,0.5e-3,0.3e-3\n")
def cgal_in_build():
    res = run("surface-reference", probe, "--box", "0,0,0,1e-3,1e-3,1e-3")
    return res.returncode == 0 and "surface_area" in (json.loads(res.stdout).get("cgal") or {})


has = {"openvdb": run("voxelize", probe, "--box", "0,0,0,1e-3,1e-3,1e-3", "--voxel", "0.1e-3", "--method", "openvdb", "-o", os.path.join(work, "probe.mhd")).returncode == 0,
       "cgal": cgal_in_build(),
       "openfoam": os.path.exists("/usr/share/openfoam/etc/bashrc") or bool(shutil.which("simpleFoam"))}
failures.extend(crosscheck_problems(out, has))
if isinstance(xc.get("openvdb"), list) and any(r["voxels_differing"] != 0 for r in xc["openvdb"]):
    failures.append(f"OpenVDB voxelizer differs: {xc['openvdb']}")
if isinstance(xc.get("cgal"), list) and not all(0.5 < r["crofton_over_cgal"] < 1.1 for r in xc["cgal"]):
    failures.append(f"CGAL areas: {xc['cgal']}")
if "cells" in xc.get("openfoam", {}) and not all(r["converged"] and r["k_openfoam"] > 0 for r in xc["openfoam"]["cells"]):
    failures.append(f"OpenFOAM: {xc['openfoam']}")

# the report: index.html and every figure it links; provenance.json beside it
index = os.path.join(out, "report", "index.html")
if not os.path.exists(index):
    failures.append("no report/index.html")
else:
    page = open(index).read()
    images = re.findall(r'<img[^>]+src="([^"]+)"', page)
    missing = [i for i in images if not os.path.exists(os.path.join(out, "report", i))]
    if len(images) < 8 or missing:
        failures.append(f"report: {len(images)} images linked, missing {missing}")
prov = json.load(open(os.path.join(out, "provenance.json")))
if not prov.get("commit") or "libraries" not in prov:
    failures.append(f"provenance.json: {prov}")
# the generator refuses a campaign with a missing input, naming the stage to run
no_kc = os.path.join(work, "no_kc")
shutil.copytree(out, no_kc, ignore=shutil.ignore_patterns("images", "jobs", "foam", "report"))
os.remove(os.path.join(no_kc, "kc.json"))
res = run("report", no_kc)
failures.extend(one_line_failure("report without kc.json", res, "--from kc") if res.returncode == 2 else [f"report without kc.json: exit {res.returncode}"])
if os.path.exists(os.path.join(no_kc, "report")):
    failures.append("report without kc.json left a report folder")

# unchanged rerun: nothing runs, no job file rewritten
before = job_files(out)
res = run("reproduce", scene, "-o", out)
if res.returncode != 0 or set(stages(res).values()) != {"skipped"} or job_files(out) != before:
    failures.append(f"unchanged rerun: rc {res.returncode}, {stages(res) if res.returncode == 0 else res.stderr}")

def ran(res):
    return {name for name, status in stages(res).items() if status == "run"}


ALL = {"shear", "band", "voxelize", "morph", "spheres", "perm", "cells", "upscale", "kc", "rev", "block", "specimen_cells", "specimen", "crosschecks",
       "calibrate", "results", "report"}

# --dry-run on the finished campaign: every stage reused; with a changed setting, the stages that
# read it and those after them, each saying which parameter changed; nothing written
before = job_files(out)
res = run("reproduce", scene, "-o", out, "--dry-run")
plan = {s["stage"]: s for s in json.loads(res.stdout)["stages"]} if res.returncode == 0 else {}
if res.returncode != 0 or {s["action"] for s in plan.values()} != {"reuse"} or set(plan) != ALL:
    failures.append(f"dry run of a finished campaign: {res.stdout if res.returncode == 0 else res.stderr}")
res = run("reproduce", scene, "-o", out, "--dry-run", "--set", "campaign.tau=0.8")
plan = {s["stage"]: s for s in json.loads(res.stdout)["stages"]} if res.returncode == 0 else {}
lbm_after = {"perm", "cells", "upscale", "kc", "rev", "block", "specimen_cells", "specimen", "crosschecks", "calibrate", "results", "report"}
if {n for n, s in plan.items() if s["action"] == "rerun"} != lbm_after or "parameter campaign.tau changed: 1 -> 0.8" not in plan.get("perm", {}).get("why", []) \
        or "input perm changed" not in plan.get("cells", {}).get("why", []):
    failures.append(f"dry run with tau 0.8: {plan}")
if job_files(out) != before or json.load(open(os.path.join(out, "stages.json")))["stages"]["perm"]["fingerprint"] == plan.get("perm", {}).get("fingerprint"):
    failures.append("the dry run wrote to OUT/")

# a changed LBM setting: perm and later rerun, nothing before
changed = os.path.join(work, "changed")
shutil.copytree(out, changed)
res = run("reproduce", scene, "-o", changed, "--set", "campaign.tolerance=2e-5")
if res.returncode != 0 or ran(res) != lbm_after or set(stages(res)) != ALL:
    failures.append(f"changed perm tolerance: {stages(res) if res.returncode == 0 else res.stderr}")
# a changed upscaling setting: the FEM's stages and what reads them, nothing else
res = run("reproduce", scene, "-o", changed, "--set", "campaign.tolerance=2e-5", "--set", "campaign.refine=4")
if res.returncode != 0 or ran(res) != {"upscale", "block", "results", "report"}:
    failures.append(f"changed refine: {stages(res) if res.returncode == 0 else res.stderr}")

# an upgraded morph (SHEARPERM_CODE_SALT stands in for a new build of its code): morph and what
# reads it rerun, the shear and the LBM are reused; the new morph's values reach cells.csv and
# kc.json. The "new version's" results are planted under its fingerprint (porosity x 1.01) so
# that the test can see them travel.
upgraded = os.path.join(work, "upgraded")
shutil.copytree(out, upgraded)
salted = dict(env, SHEARPERM_CODE_SALT="stages/morph")
res = subprocess.run([binary, "--quiet", "reproduce", scene, "-o", upgraded, "--dry-run"], capture_output=True, text=True, timeout=900, env=salted)
plan = {s["stage"]: s for s in json.loads(res.stdout)["stages"]} if res.returncode == 0 else {}
morph_after = {"morph", "cells", "kc", "crosschecks", "results", "report"}
if {n for n, s in plan.items() if s["action"] == "rerun"} != morph_after or "code of stages/morph changed" not in plan.get("morph", {}).get("why", []):
    failures.append(f"dry run of an upgraded morph: {plan or res.stderr}")
new_fp = plan.get("morph", {}).get("fingerprint", "")
jobs_dir = os.path.join(upgraded, "jobs", "morph")
planted = {}
for name in os.listdir(jobs_dir):
    job = json.load(open(os.path.join(jobs_dir, name)))
    job["fingerprint"], job["result"]["porosity"] = new_fp, job["result"]["porosity"] * 1.01
    planted[name[:-len(".json")]] = job["result"]["porosity"]
    json.dump(job, open(os.path.join(jobs_dir, name), "w"))
res = subprocess.run([binary, "--quiet", "reproduce", scene, "-o", upgraded], capture_output=True, text=True, timeout=900, env=salted)
if res.returncode != 0 or ran(res) != morph_after:
    failures.append(f"upgraded morph: {stages(res) if res.returncode == 0 else res.stderr}")
else:
    ledger = json.load(open(os.path.join(upgraded, "stages.json")))["stages"]
    if ledger["morph"]["jobs_reused"] != len(planted) or ledger["shear"]["status"] != "skipped" or ledger["perm"]["status"] != "skipped":
        failures.append(f"upgraded morph: the ledger says {ledger['morph']}, shear {ledger['shear']['status']}, perm {ledger['perm']['status']}")
    with open(os.path.join(upgraded, "cells.csv")) as f:
        new_rows = list(csv.DictReader(f))
    wrong = [r for r in new_rows if abs(float(r["porosity"]) / planted[f"c{int(r['cell']):02d}_s{r['strain']}"] - 1) > 1e-8]
    if wrong:
        failures.append(f"cells.csv does not hold the upgraded morph's porosity in {len(wrong)} rows")
    kc = json.load(open(os.path.join(upgraded, "kc.json")))
    for axis in ("y", "x"):
        pts = [(float(r["porosity"]), float(r["k"])) for r in new_rows if r["axis"] == axis and float(r["k"]) > 0]
        f = [p ** 3 / (1 - p) ** 2 for p, _ in pts]
        k0 = sum(fi * k for fi, (_, k) in zip(f, pts)) / sum(fi * fi for fi in f)  # k0 = Σ f k / Σ f², the paper's Eq. 15 fitted
        if abs(kc[axis]["k0"] / k0 - 1) > 1e-7:
            failures.append(f"kc.json {axis}: k0 {kc[axis]['k0']} against {k0} from cells.csv")

# a campaign directory of the layout before the stage graph is refused, naming what to do
old = os.path.join(work, "old_layout")
os.makedirs(old)
json.dump({"stages": {"shear": {"fingerprint": "ba93d6146c3dd05f", "done": True}}}, open(os.path.join(old, "stages.json"), "w"))
expect_old = run("reproduce", scene, "-o", old)
failures.extend(one_line_failure("older campaign layout", expect_old, "stages.json"))
if expect_old.returncode != 2:
    failures.append(f"older campaign layout: exit {expect_old.returncode}")

# a finished shear run of the same scene placed in OUT/shear/ is adopted, not rerun
adopted = os.path.join(work, "adopted")
shutil.copytree(os.path.join(out, "shear"), os.path.join(adopted, "shear"))
res = run("reproduce", scene, "-o", adopted, "--only", "band")
if res.returncode != 0 or stages(res).get("band") != "run" or "shear" in stages(res):
    failures.append(f"adopting a shear run: {stages(res) if res.returncode == 0 else res.stderr}")

# campaign.cell_offset moves every cell of the shear's own band analysis (band.json) by [dx, 0, dz]
moved = os.path.join(work, "moved")
shutil.copytree(os.path.join(out, "shear"), os.path.join(moved, "shear"))
res = run("reproduce", scene, "-o", moved, "--only", "band", "--set", "campaign.cell_offset=[1.5e-3, -0.5e-3]")
if res.returncode != 0:
    failures.append(f"cell_offset: {res.stderr}")
else:
    band_cells = json.load(open(os.path.join(moved, "shear", "band.json")))["unit_cells"]
    cells = json.load(open(os.path.join(moved, "cells.json")))["cells"]
    want = [[u["centre"][0] + 1.5e-3, u["centre"][1], u["centre"][2] - 0.5e-3] for u in band_cells]
    if len(cells) != len(want) or any(abs(a - b) > 1e-15 for c, w in zip(cells, want) for a, b in zip(c["centre"], w)):
        failures.append(f"cell_offset: cells.json centres {[c['centre'] for c in cells]}, expected {want}")

# killed during perm, rerun: the same results, with the jobs the killed run finished reused (campaign_checks.py)
failures.extend(kill_resume_problems(binary, scene, out, os.path.join(work, "killed"), env, values))


# bad input
def expect_bad(label, args, must_mention):
    res = run(*args)
    failures.extend(one_line_failure(label, res, must_mention))
    if res.returncode != 2:
        failures.append(f"{label}: exit code {res.returncode}, not 2")


expect_bad("unknown stage", ["reproduce", scene, "-o", out, "--from", "lbm"], "unknown stage 'lbm'")
bad_key = os.path.join(work, "bad_key.toml")
open(bad_key, "w").write(open(scene).read().replace("refine = 8", "refine = 8\nvoxels = 3"))
expect_bad("unknown campaign key", ["reproduce", bad_key, "-o", os.path.join(work, "bad1")], "bad_key.toml:")
bad_strain = os.path.join(work, "bad_strain.toml")
open(bad_strain, "w").write(open(scene).read().replace("strains = [0.0, 0.04]", "strains = [0.0, 0.03]"))
expect_bad("strain not a snapshot", ["reproduce", bad_strain, "-o", os.path.join(work, "bad2")], "not a snapshot")
expect_bad("only without inputs", ["reproduce", scene, "-o", os.path.join(work, "empty"), "--only", "perm"], "--only perm")
expect_bad("repeated calibrate seed", ["reproduce", scene, "-o", os.path.join(work, "bad3"), "--set", "campaign.calibrate_dem_seeds=[1, 1]"],
           "calibrate_dem_seeds")
expect_bad("calibrate seed not whole", ["reproduce", scene, "-o", os.path.join(work, "bad4"), "--set", "campaign.calibrate_dem_seeds=[1.5]"],
           "calibrate_dem_seeds")
expect_bad("cell offset of three numbers", ["reproduce", scene, "-o", os.path.join(work, "bad6"), "--set", "campaign.cell_offset=[0, 0, 0]"],
           "cell_offset")
expect_bad("calibrate inertial number", ["reproduce", scene, "-o", os.path.join(work, "bad5"), "--set", "campaign.calibrate_inertial_numbers=[0.0]"],
           "calibrate_inertial_numbers")

shutil.rmtree(work, ignore_errors=True)
if failures:
    print("\n".join(failures))
    sys.exit(1)
print("reproduce CLI: all checks passed")
