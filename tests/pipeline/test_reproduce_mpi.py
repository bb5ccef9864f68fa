"""`mpirun -n 2 shearperm reproduce`: the campaign's jobs farmed over two ranks (rank 0 owning the
ledger) and the band block's LBM solves split over both, against the one-process campaign of
tests/pipeline/tiny.toml (the cross-check stage off: it is not farmed and CGAL's area moves in its
last bit from run to run). Run by ctest with the binary as argument; skipped (77) without mpirun.
- the same shear run adopted (tiny.toml's specimen stage on: the whole specimen's direct solves
  split over both ranks, its grid's cells farmed), both ranks run some of the perm stage's jobs (stages.json
  jobs_by_rank), and the farmed campaign's every job result (voxelize, morph, spheres, perm,
  rev, block, calibrate with its DEM runs) and its tables (cells.csv, block.csv, rev.csv,
  upscale.csv, anisotropy.csv, kc.json, calibrate.json) and headline equal the one process's, wall times aside;
- a farmed campaign killed (SIGKILL to the whole mpirun) during the calibrate stage and rerun over
  two ranks reuses the calibrate jobs that reached rank 0 and ends with the same results;
- a two-seed ensemble over two ranks (each rank one seed's campaign) gives seed 2 the one-process
  campaign's shear and cell permeabilities, and ensemble.json both seeds;
- bad input over ranks (an unknown --only stage, a missing scene file) exits 2 with one line of ours;
  a subcommand that runs on one rank only (`shear`) is refused under mpirun, one line, nothing written."""
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "cli"))
from cli_checks import our_lines  # noqa: E402

binary = sys.argv[1]
mpirun = shutil.which("mpirun")
if mpirun is None:
    print("mpirun not found (Debian openmpi-bin): skipped")
    sys.exit(77)
scene = os.path.join(os.path.dirname(os.path.abspath(__file__)), "tiny.toml")
work = tempfile.mkdtemp(prefix="shearperm-farm-")
env = dict(os.environ, OMP_NUM_THREADS="1", OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_rmaps_base_oversubscribe="1")
cheap = ("--set", "campaign.crosschecks=[]")
failures = []


def command(out, *extra, ranks=1):
    cmd = [binary, "--quiet", "reproduce", scene, "-o", out, *cheap, *extra]
    return [mpirun, "-n", str(ranks), *cmd] if ranks > 1 else cmd


def run(out, *extra, ranks=1):
    return subprocess.run(command(out, *extra, ranks=ranks), capture_output=True, text=True, timeout=900, env=env)


def without_timing(x):
    if isinstance(x, dict):
        # calibrate.json's "choices" are sentences that quote wall times; a specimen solve records its ranks
        return {k: without_timing(v) for k, v in x.items()
                if "wall" not in k and k not in ("particle_steps_per_s", "seconds_per_step", "shear_loop_s", "mflups", "choices", "ranks")}
    if isinstance(x, list):
        return [without_timing(v) for v in x]
    return x


def csv_without_timing(path):
    lines = open(path).read().splitlines()
    keep = [i for i, name in enumerate(lines[0].split(",")) if "wall" not in name]
    return [[row.split(",")[i] for i in keep] for row in lines]


def differences(a, b, stages=None):
    """Files of campaign `a` whose content (timings aside) differs in campaign `b`."""
    out = []
    for root, _, files in os.walk(os.path.join(a, "jobs")):
        if stages and os.path.relpath(root, os.path.join(a, "jobs")).split(os.sep)[0] not in stages:
            continue
        for f in files:
            if not f.endswith(".json"):
                continue
            pa = os.path.join(root, f)
            pb = os.path.join(b, os.path.relpath(pa, a))
            if not os.path.exists(pb) or without_timing(json.load(open(pa))) != without_timing(json.load(open(pb))):
                out.append(os.path.relpath(pa, a))
    if stages:
        return out
    for f in ("cells.csv", "block.csv", "rev.csv", "upscale.csv", "anisotropy.csv", "specimen.csv", "specimen_speed_y.csv", "specimen_speed_x.csv"):
        if csv_without_timing(os.path.join(a, f)) != csv_without_timing(os.path.join(b, f)):
            out.append(f)
    for f in ("kc.json", "calibrate.json"):
        if without_timing(json.load(open(os.path.join(a, f)))) != without_timing(json.load(open(os.path.join(b, f)))):
            out.append(f)
    ha, hb = (json.load(open(os.path.join(d, "results.json")))["headline"] for d in (a, b))
    if [(r["name"], r.get("value")) for r in ha] != [(r["name"], r.get("value")) for r in hb]:
        out.append("results.json headline")
    return out


def with_shear_of(reference, out):
    os.makedirs(out)
    shutil.copytree(os.path.join(reference, "shear"), os.path.join(out, "shear"))  # adopted: the DEM is not what is farmed here
    return out


def job_count(out, stage):
    folder = os.path.join(out, "jobs", stage)
    return len([f for f in os.listdir(folder) if f.endswith(".json")]) if os.path.isdir(folder) else 0


# ---- the one-process campaign, then the same over two ranks ----
one = os.path.join(work, "one")
res = run(one)
if res.returncode != 0:
    print(f"the one-process campaign failed: {res.stderr[-600:]}")
    sys.exit(1)
two = with_shear_of(one, os.path.join(work, "two"))
res = run(two, ranks=2)
if res.returncode != 0:
    failures.append(f"the campaign over two ranks failed (rc {res.returncode}): {res.stderr[-600:]}")
else:
    diff = differences(one, two)
    jobs = sum(job_count(two, s) for s in ("voxelize", "morph", "spheres", "perm", "rev", "block", "specimen_cells", "specimen", "calibrate"))
    print(f"two ranks: {jobs} job results and the tables against one process: {len(diff)} differ")
    if diff or jobs == 0:
        failures.append(f"two ranks against one process: {diff[:8]} differ ({jobs} jobs)")
    by_rank = {s: v.get("jobs_by_rank") for s, v in json.load(open(os.path.join(two, "stages.json")))["stages"].items() if "jobs_by_rank" in v}
    print(f"two ranks: jobs by rank {by_rank}")
    if not by_rank.get("perm") or min(by_rank["perm"]) == 0 or sum(by_rank["perm"]) != job_count(one, "perm"):
        failures.append(f"two ranks: perm's jobs by rank {by_rank.get('perm')} (each rank some, {job_count(one, 'perm')} in all)")
    if json.loads(res.stdout).get("stages", {}).get("shear") != "skipped":
        failures.append(f"two ranks: the copied shear run was not adopted: {json.loads(res.stdout).get('stages')}")

# ---- killed during the calibrate stage, rerun over two ranks ----
killed = with_shear_of(one, os.path.join(work, "killed"))
proc = subprocess.Popen(command(killed, ranks=2), env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
deadline = time.time() + 600
while time.time() < deadline and job_count(killed, "calibrate") < 3 and proc.poll() is None:
    time.sleep(0.02)
done_before_kill = job_count(killed, "calibrate")
os.killpg(proc.pid, signal.SIGKILL)
proc.wait()
total = job_count(one, "calibrate")
if not 3 <= done_before_kill < total:
    failures.append(f"kill: {done_before_kill} of {total} calibrate jobs done when killed (the kill came too late or never)")
else:
    res = run(killed, ranks=2)
    if res.returncode != 0:
        failures.append(f"rerun after the kill failed: {res.stderr[-600:]}")
    else:
        ledger = json.load(open(os.path.join(killed, "stages.json")))["stages"]["calibrate"]
        diff = differences(one, killed)
        print(f"killed with {done_before_kill} of {total} calibrate jobs done; the rerun reused {ledger.get('jobs_reused')}, "
              f"{len(diff)} files differ from one process")
        if ledger.get("jobs_reused", 0) < done_before_kill or diff:
            failures.append(f"rerun after the kill: reused {ledger.get('jobs_reused')} calibrate jobs (>= {done_before_kill}), differ: {diff[:8]}")

# ---- a two-seed ensemble over two ranks ----
ensemble = os.path.join(work, "ensemble")
res = run(ensemble, "--seeds", "2-3", "--set", "campaign.calibrate=false", "--set", "campaign.block=false", "--set", "campaign.specimen=false", ranks=2)
if res.returncode != 0:
    failures.append(f"the ensemble over two ranks failed: {res.stderr[-600:]}")
else:
    seed2 = os.path.join(ensemble, "seed_2")
    same_shear = all(open(os.path.join(one, "shear", f)).read() == open(os.path.join(seed2, "shear", f)).read()
                     for f in ("packing.csv", os.path.join("snapshots", "strain_0.040.csv"), "band.json"))
    diff = differences(one, seed2, stages={"perm", "morph", "voxelize"})
    seeds = json.load(open(os.path.join(ensemble, "ensemble.json")))["seeds"]
    print(f"ensemble over two ranks: seeds {seeds}; seed 2's shear {'equals' if same_shear else 'differs from'} one process's, "
          f"{len(diff)} of its cell jobs differ")
    if not same_shear or diff or sorted(seeds) != [2, 3]:
        failures.append(f"ensemble: shear equal {same_shear}, differing jobs {diff[:8]}, seeds {seeds}")


res = run(os.path.join(work, "bad"), "--only", "nosuchstage", ranks=2)
if res.returncode != 2 or len(our_lines(res)) != 1 or "nosuchstage" not in our_lines(res)[0]:
    failures.append(f"an unknown stage over two ranks: rc {res.returncode}, {our_lines(res)}")

res = subprocess.run([mpirun, "-n", "2", binary, "reproduce", os.path.join(work, "missing.toml"), "-o", os.path.join(work, "bad")],
                     capture_output=True, text=True, timeout=120, env=env)
if res.returncode != 2 or len(our_lines(res)) != 1 or "missing.toml" not in our_lines(res)[0]:
    failures.append(f"a missing scene over two ranks: rc {res.returncode}, {our_lines(res)}")

res = subprocess.run([mpirun, "-n", "2", binary, "shear", scene, "-o", os.path.join(work, "bad_shear")], capture_output=True, text=True, timeout=120, env=env)
if res.returncode != 2 or len(our_lines(res)) != 1 or "one rank only" not in our_lines(res)[0] or os.path.exists(os.path.join(work, "bad_shear")):
    failures.append(f"`shear` under mpirun: rc {res.returncode}, {our_lines(res)}")

shutil.rmtree(work, ignore_errors=True)
if failures:
    print("\n".join(failures))
    sys.exit(1)
print("reproduce over two ranks: the farmed campaign equals one process, resumes after a kill, farms an ensemble's seeds")
