"""`shearperm shear` and `shearperm micro` on the command line, on tests/shear/small.toml (~2200 grains,
sheared to 12%): the compaction reaches static equilibrium at 416 kPa (unbalanced force, kinetic
energy, each normal stress, an isostatic network) and writes sparse.csv and scene.json, the sample dilates and its stress
ratio peaks above the residual, the servo holds sigma_yy within 3%, snapshots and band.json are written;
bad scenes get one line naming the file and line, a non-zero exit and no summary.
Run by ctest with the shearperm binary as argument."""
import csv
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cli_checks import one_line_failure  # noqa: E402

binary = sys.argv[1]
here = os.path.dirname(os.path.abspath(__file__))
small = os.path.join(here, "..", "shear", "small.toml")
work = tempfile.mkdtemp(prefix="shearperm-shear-")
failures = []
GOOD = open(small).read()


def run(*args, **kw):
    return subprocess.run([binary, *args], capture_output=True, text=True, timeout=600, **kw)


def write(name, text):
    path = os.path.join(work, name)
    with open(path, "w") as f:
        f.write(text)
    return path


def expect_failure(label, text, must_mention, extra=()):
    scene = write(label.replace(" ", "_") + ".toml", text)
    out = os.path.join(work, "run_" + label.replace(" ", "_"))
    failures.extend(one_line_failure(label, run("shear", scene, "-o", out, *extra), must_mention))
    if os.path.exists(os.path.join(out, "summary.json")):
        failures.append(f"{label}: a summary.json was written")


def history(path):
    with open(path) as f:
        return list(csv.DictReader(l for l in f if not l.startswith("#")))


# bad scenes
expect_failure("unknown key", GOOD.replace("seed = 3", "seed = 3\nsead = 4"), ".toml:15:")
expect_failure("impossible psd", GOOD.replace("d10 = 0.754e-3", "d10 = 1.2e-3"), "d10 < d50")
# sieve curves (one line naming the file, the line and the point): not increasing, not from 0 to 100%,
# a size <= 0, beside d50/d10
NO_LOGNORMAL = GOOD.replace("d50 = 1.0e-3\n", "").replace("d10 = 0.754e-3\n", "")
for label, curve, mention in (("gradation decreasing sizes", "[[0.8e-3, 0], [0.6e-3, 50], [1.4e-3, 100]]", "point 1: the diameters must increase"),
                              ("gradation passing falls", "[[0.6e-3, 0], [0.9e-3, 60], [1.1e-3, 40], [1.4e-3, 100]]", "point 2: the percent passing must not decrease"),
                              ("gradation short of 100", "[[0.6e-3, 0], [1.4e-3, 90]]", "must end at 100%"),
                              ("gradation not from 0", "[[0.6e-3, 5], [1.4e-3, 100]]", "must start at 0%"),
                              ("gradation negative size", "[[-0.6e-3, 0], [1.4e-3, 100]]", "positive number of metres"),
                              ("gradation not pairs", "[[0.6e-3, 0, 1], [1.4e-3, 100]]", "[d in m, percent passing]")):
    expect_failure(label, NO_LOGNORMAL.replace("[packing]", f"[packing]\ngradation = {curve}"), mention)
expect_failure("gradation beside d50", GOOD.replace("[packing]", "[packing]\ngradation = [[0.6e-3, 0], [1.4e-3, 100]]"), "either 'gradation' or 'd50'")
expect_failure("zero stress", GOOD.replace("mean_stress = 416e3", "mean_stress = 0.0"), "must be positive")
expect_failure("negative vertical stress", GOOD.replace("inertial_number", "vertical_stress = -1.0\ninertial_number"), "vertical_stress")
expect_failure("unknown section", GOOD + "\n[output]\nevery = 3\n", "unknown key 'output'")
expect_failure("no material", GOOD.replace("[material]", "[materials]"), "material")
expect_failure("syntax error", GOOD.replace("[shear]", "[shear"), ".toml:")
expect_failure("bad override", GOOD, "--set", extra=("--set", "nodot=3"))
expect_failure("unknown servo law", GOOD.replace("inertial_number", 'servo = "stiff"\ninertial_number'), "servo must be")

failures.extend(one_line_failure("micro without snapshots", run("micro", work), "snapshots"))

# the small scene
out = os.path.join(work, "small")
res = run("shear", small, "-o", out)
if res.returncode != 0:
    failures.append(f"small scene failed: {res.stderr}")
else:
    s = json.load(open(os.path.join(out, "summary.json")))
    c, st = s["compaction"], s["strength"]
    if not (0.33 < c["porosity"] < 0.37 and c["coordination"] > 5.5 and c["stress_anisotropy"] < 0.01):
        failures.append(f"compaction: porosity {c['porosity']}, coordination {c['coordination']}, largest normal stress error {c['stress_anisotropy']}")
    if abs(c["mean_stress"] / 416e3 - 1) > 0.01:
        failures.append(f"compaction mean stress {c['mean_stress']}")
    # static equilibrium (the scene's stopping tests) and an isostatic frictionless network (Z_mech >= 6)
    if not (c["unbalanced_force"] < 1e-3 and c["kinetic_to_elastic"] < 1e-6 and c["mechanical_coordination"] >= 5.95 and c["rattler_fraction"] < 0.2):
        failures.append(f"compaction not in equilibrium: {c}")
    scene = json.load(open(os.path.join(out, "scene.json")))
    if scene["run"]["dt"] != s["dt"] or scene["compaction"]["mean_stress"] != 416e3 or scene["packing"]["seed"] != 3:
        failures.append(f"scene.json does not hold the run's settings: {scene}")
    with open(os.path.join(out, "sparse.csv")) as f:
        sparse_rows = sum(1 for line in f if line[:1].isdigit() or line[:1] == "-")
    if sparse_rows != s["grains"]:
        failures.append(f"sparse.csv holds {sparse_rows} grains, the run {s['grains']}")
    if not st["final_volumetric_strain"] > 0.01:
        failures.append(f"no dilation: volumetric strain {st['final_volumetric_strain']}")
    # a peak: the ratio's maximum before half the final strain, the last quarter's mean 5% below it
    if not (st["residual_stress_ratio"] < 0.95 * st["peak_stress_ratio"] and st["peak_strain"] < 0.06):
        failures.append(f"no peak: peak {st['peak_stress_ratio']} at {st['peak_strain']}, residual {st['residual_stress_ratio']}")
    if not (math.tan(math.radians(25)) < st["peak_stress_ratio"] < math.tan(math.radians(40))):
        failures.append(f"peak friction angle {st['peak_friction_angle_deg']} outside 25-40 deg")
    # the impedance servo absorbs the sample's waves, so a passing one shows on the platen (Z v):
    # 2.4% on this scene, where the step_fraction law that reflected them held 2%
    if st["servo_max_error_after_1pct"] > 0.03:
        failures.append(f"servo error {st['servo_max_error_after_1pct']} above 3% after 1% strain")
    rows = history(os.path.join(out, "history.csv"))
    # the late fluctuations of summary.json: recomputed here from the history rows of the second half
    late = [r for r in rows if float(r["strain"]) >= 0.5 * float(scene["shear"]["strain"])]
    syy = [float(r["sigma_yy"]) for r in late]
    sxy = [abs(float(r["sigma_xy"])) for r in late]
    def mean(v):
        return sum(v) / len(v)
    def sd(v):
        return math.sqrt(sum((x - mean(v)) ** 2 for x in v) / len(v))
    corr = sum((a - mean(syy)) * (b - mean(sxy)) for a, b in zip(syy, sxy)) / (len(syy) * sd(syy) * sd(sxy))
    lf = st["late_fluctuations"]
    for key, value in (("sigma_yy_std_over_mean", sd(syy) / mean(syy)), ("abs_sigma_xy_std_over_mean", sd(sxy) / mean(sxy)), ("correlation", corr)):
        if abs(lf[key] - value) > 1e-6 * max(1.0, abs(value)):
            failures.append(f"summary.json late_fluctuations {key} {lf[key]} against {value} from history.csv")
    porosity = [float(r["porosity"]) for r in rows]
    if not porosity[-1] > porosity[0] + 0.005:
        failures.append(f"porosity did not grow: {porosity[0]} -> {porosity[-1]}")
    for label in ("0.000", "0.020", "0.040", "0.060", "0.080", "0.100", "0.120"):
        for name in (f"strain_{label}.csv", f"strain_{label}.vtp", f"contacts_{label}.csv"):
            if not os.path.exists(os.path.join(out, "snapshots", name)):
                failures.append(f"missing snapshot {name}")
    band = json.load(open(os.path.join(out, "band.json")))
    if not (s["band"]["strain_to"] > 0.119 and band["platen_faces"][0] < band["centre"] < band["platen_faces"][1] and band["thickness"] > 0):
        failures.append(f"band.json: {band}")
    for name in ("profiles.csv", "fabric.csv"):
        if not os.path.exists(os.path.join(out, name)):
            failures.append(f"missing {name}")
    # an impedance servo too soft to settle at the step is refused when the shear is set up, on the
    # compacted packing (resumed from it), with one line, exit 2 and no summary
    soft = os.path.join(work, "soft_servo")
    os.makedirs(soft)
    for name in ("compaction.json", "packing.csv", "scene.json", "sparse.csv"):
        shutil.copy(os.path.join(out, name), soft)
    failures.extend(one_line_failure("soft servo", run("shear", small, "-o", soft, "--resume", "--set", "shear.servo_impedance_factor=1e-4"),
                                     "raise shear.servo_impedance_factor"))
    if os.path.exists(os.path.join(soft, "summary.json")):
        failures.append("soft servo: a summary.json was written")
    # `shearperm micro` on the run reproduces the band of the shear run
    res = run("micro", out, "--from", "0.04", "--to", "0.06")
    if res.returncode != 0 or abs(json.loads(res.stdout)["strain_to"] - 0.06) > 1e-3:
        failures.append(f"micro --from 0.04 --to 0.06: {res.stderr or res.stdout[:200]}")

shutil.rmtree(work, ignore_errors=True)
if failures:
    print("\n".join(failures))
    sys.exit(1)
print("shear CLI: all checks passed")
