"""`shearperm dem` against YADE 2023.02a (yade_scripts/impact.py) on the same scenes:
  - Chung & Ooi (2011) test 1 (two glass, then two limestone spheres head-on, scenes/dem/chung_ooi_test1.toml
    with --set) and test 2 (aluminium and magnesium alloy spheres on rigid planes,
    scenes/dem/chung_ooi_test2.toml): max overlap, max normal force and contact duration of the two
    codes within 1e-8 of each other (measured <= 2.2e-9: both integrate the same Hertz force by
    leap-frog with the same dt), and shearperm's against Hertz theory (Johnson 1985; Chung & Ooi
    2011: delta = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5), F = 4/3 E* sqrt(R*) delta^1.5,
    t_c = 2.9432 delta / v) within 8e-8 (overlap), 1.2e-7 (force) and 7e-4 (duration, a whole
    number of steps), ~3x the worst measured (2.8e-8, 4.2e-8, 2.3e-4);
  - two oblique frictional impacts with tangential = "mindlin" (Hertz + incremental no-slip Mindlin +
    Coulomb, no viscosity; formerly tests/dem/crosscheck_yade.py): tests/yade/oblique_stick_slip.toml
    (unequal spheres, stick then slip) and oblique_glancing.toml (sliding throughout): final velocities
    and spins within 5e-4 of the impact speed (spins: of speed / r; measured <= 1.55e-4). The codes differ in details: YADE
    rotates the shear force with the contact frame (ScGeom::rotate), shearperm projects and rescales it.
Run by ctest with the shearperm binary as argument (label crosscheck);
exits 77 (skipped) when yade is not on PATH."""
import json
import math
import os
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from yade_test_setup import setup  # noqa: E402

binary, here, root, work = setup("impact")
impact = os.path.join(root, "yade_scripts", "impact.py")
failures = []


def run_ours(name, scene, overrides):
    out = os.path.join(work, "ours_" + name)
    cmd = [binary, "dem", scene, "-o", out] + [a for o in overrides for a in ("--set", o)]
    res = subprocess.run(cmd, capture_output=True, text=True, timeout=300, env=dict(os.environ, OMP_NUM_THREADS="1"))
    if res.returncode != 0:
        raise SystemExit(f"shearperm dem failed on {name}: {res.stderr}")
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f)


def run_yade(name, scene, overrides):
    out = os.path.join(work, "yade_" + name)
    cmd = ["yade", "-n", "-x", "-j1", impact, scene, "-o", out] + [a for o in overrides for a in ("--set", o)]
    res = subprocess.run(cmd, capture_output=True, text=True, timeout=300, cwd=work)
    path = os.path.join(out, "summary.json")
    if res.returncode != 0 or not os.path.exists(path):
        raise SystemExit(f"impact.py failed on {name}: {(res.stdout + res.stderr)[-2000:]}")
    with open(path) as f:
        return json.load(f)


def e_star(e1, nu1, e2, nu2):
    return 1 / ((1 - nu1 ** 2) / e1 + (1 - nu2 ** 2) / e2)


def hertz(m_star, es, r_star, v):
    overlap = (15 * m_star * v * v / (16 * es * math.sqrt(r_star))) ** 0.4
    integral = 0.4 * math.gamma(0.4) * math.gamma(0.5) / math.gamma(0.9)
    return {"max_overlap": overlap, "max_normal_force": 4 / 3 * es * math.sqrt(r_star) * overlap ** 1.5, "duration": 2 * integral * overlap / v}


# YADE against shearperm: both integrate the same Hertz force by leap-frog with the same dt; measured
# |YADE/shearperm - 1| <= 2.2e-9 (test 2's force; test 1 agrees to the last bit); the bound is the
# double-precision floor 1e-8 (4.6x the worst measured), formerly 1%.
CODES_BOUND = 1e-8
# shearperm against Hertz theory (Johnson 1985; Chung & Ooi 2011), |shearperm/Hertz - 1|, each ~3x
# the worst measured: the maxima are sampled at the steps (dt/t_c = 2.5e-4 in test 1, 2.0e-4 in
# test 2), the duration is a whole number of steps (measured within 1.0 dt of t_c). Measured worst:
# overlap 2.8e-8 and force 4.2e-8 (test 1, glass), duration 2.3e-4 (test 1,
# glass: 0.95 dt short of t_c).
HERTZ_BOUND = {"max_overlap": 8e-8, "max_normal_force": 1.2e-7, "duration": 7e-4}


def compare_contacts(name, ours, theirs, theory):
    if len(ours["contacts"]) != len(theirs["contacts"]):
        failures.append(f"{name}: shearperm recorded {len(ours['contacts'])} contacts, YADE {len(theirs['contacts'])}")
        return
    if len(ours["contacts"]) != len(theory):
        failures.append(f"{name}: shearperm recorded {len(ours['contacts'])} contacts, Hertz theory has {len(theory)}")
        return
    for k, (a, b) in enumerate(zip(ours["contacts"], theirs["contacts"])):
        if (a["i"], a["j"]) != (b["i"], b["j"]):
            failures.append(f"{name}: contact {k} is ({a['i']}, {a['j']}) in shearperm, ({b['i']}, {b['j']}) in YADE")
            continue
        for key in ("max_overlap", "max_normal_force", "duration"):
            rel = b[key] / a[key] - 1
            th = theory[k][key]
            hertz_rel = a[key] / th - 1
            print(f"{name} contact ({a['i']}, {a['j']}) {key}: shearperm {a[key]:.9e}, YADE {b[key]:.9e} (YADE/shearperm - 1 = {rel:+.2e}), "
                  f"Hertz {th:.9e} (shearperm/Hertz - 1 = {hertz_rel:+.2e})")
            if not abs(rel) <= CODES_BOUND:
                failures.append(f"{name}: {key} of contact ({a['i']}, {a['j']}): YADE/shearperm - 1 = {rel:+.2e}, beyond {CODES_BOUND:.0e}")
            if not abs(hertz_rel) <= HERTZ_BOUND[key]:
                failures.append(f"{name}: {key} of contact ({a['i']}, {a['j']}): shearperm/Hertz - 1 = {hertz_rel:+.2e}, "
                                f"beyond {HERTZ_BOUND[key]:.1e}")


def sphere_mass(rho, r):
    return rho * 4 / 3 * math.pi * r ** 3


# Chung & Ooi test 1: equal spheres (R = 10 mm) head-on at 10 m/s each
test1 = os.path.join(root, "scenes", "dem", "chung_ooi_test1.toml")
for name, (young, nu, rho) in {"test1_glass": (4.8e10, 0.20, 2800.0), "test1_limestone": (2.0e10, 0.25, 2500.0)}.items():
    sets = [f"material[0].young={young!r}", f"material[0].poisson={nu!r}", f"material[0].density={rho!r}", "run.duration=1.2e-4"]
    r = 0.01
    theory = [hertz(0.5 * sphere_mass(rho, r), e_star(young, nu, young, nu), 0.5 * r, 20.0)]
    compare_contacts(name, run_ours(name, test1, sets), run_yade(name, test1, sets), theory)

# Chung & Ooi test 2: R = 0.1 m on a rigid plane at 0.2 m/s, Al and Mg alloy in one scene
test2 = os.path.join(root, "scenes", "dem", "chung_ooi_test2.toml")
theory = [hertz(sphere_mass(rho, 0.1), e_star(young, nu, young * 1e6, nu), 0.1, 0.2)
          for young, nu, rho in ((7.0e10, 0.30, 2699.0), (4.0e10, 0.35, 1800.0))]
compare_contacts("test2", run_ours("test2", test2, []), run_yade("test2", test2, []), theory)

# oblique frictional impacts (Mindlin): final velocities and spins; measured worst 1.55e-4 of the scale
# (stick-slip, body 0's velocity), the bound ~3x that (formerly 1e-3)
OBLIQUE_BOUND = 5e-4
for name in ("oblique_stick_slip", "oblique_glancing"):
    scene = os.path.join(here, name + ".toml")
    ours, theirs = run_ours(name, scene, []), run_yade(name, scene, [])
    if len(ours["contacts"]) != 1 or len(theirs["contacts"]) != 1:
        failures.append(f"{name}: expected one contact, got {ours['contacts']} and {theirs['contacts']}")
    v0 = ours["particles"][0]["velocity"]  # at the end; the impact speed comes from the scene
    with open(scene, "rb") as f:
        import tomllib
        sc = tomllib.load(f)
    speed = math.sqrt(sum(c * c for c in sc["particle"][0]["velocity"]))
    for b in range(2):
        r = sc["particle"][b]["radius"]
        for key, scale in (("velocity", speed), ("angular_velocity", speed / r)):
            a, c = ours["particles"][b][key], theirs["particles"][b][key]
            diff = max(abs(x - y) for x, y in zip(a, c))
            print(f"{name}: body {b} {key}: shearperm {a}, YADE {c}, max diff {diff / scale:.2e} of the scale")
            if not diff <= OBLIQUE_BOUND * scale:
                failures.append(f"{name}: body {b} {key} differs by {diff / scale:.2e} of the scale")

if failures:
    print("\n".join(failures))
    sys.exit(1)
shutil.rmtree(work, ignore_errors=True)
print("shearperm dem agrees with YADE (yade_scripts/impact.py) on Chung & Ooi tests 1-2 and the two oblique Mindlin impacts")
