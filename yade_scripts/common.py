"""Shared helpers of the YADE cross-check scripts (yade_scripts/*.py).

Plain Python 3 with numpy: imported both inside YADE (`yade -n -x -j1 script.py ...`, Debian's
yade 2023.02a runs Python 3.11 and sees Debian's python3-numpy) and by the /usr/bin/python3
drivers (crosscheck.py, tests/yade/*.py). Nothing here imports yade.

What is here:
  - the project's particle CSV (`# box:` / `# periodic:` lines, then x,y,z,r in SI) and the run's
    scene.json (every setting `shearperm shear` resolved);
  - material constants in YADE's terms: FrictMat takes Young's modulus, shearperm's scenes give the
    shear modulus G, so E = 2 G (1 + nu);
  - the damping mapping between shearperm's contact viscosity and YADE's
    Ip2_FrictMat_FrictMat_MindlinPhys betan / betas (see `yade_damping` below);
  - the equilibrium measures of src/dem/equilibrium.cpp (rattlers, mechanical coordination);
  - the exact sphere-slab volume of src/micro/slab_porosity.cpp;
  - command-line helpers (yade hands the script's arguments on in sys.argv, after the script
    name; a bare `--` separator is passed on too and is dropped here).
"""
import json
import math
import os
import sys

import numpy as np


# ----------------------------------------------------------------------------------------------
# files

def read_csv_lines(path):
    """The project's CSV files: ({key: value} of the leading '# key: value' lines, [the other
    non-empty lines])."""
    meta, lines = {}, []
    with open(path) as f:
        for line in f:
            line = line.strip()
            if not line:
                continue
            if line.startswith("#"):
                key, _, value = line[1:].partition(":")
                meta[key.strip()] = value.strip()
            else:
                lines.append(line)
    return meta, lines


def read_particles_csv(path):
    """Returns {'lo': [3], 'hi': [3], 'periodic': 'xyz'|..., 'spheres': (N, 4) array x, y, z, r}."""
    meta, lines = read_csv_lines(path)
    if "box" not in meta:
        raise SystemExit(f"{path}: no '# box:' line")
    v = [float(t) for t in meta["box"].split(",")]
    rows = [[float(t) for t in line.split(",")[:4]] for line in lines if not line[0].isalpha()]  # not the header x,y,z,r
    return {"lo": v[:3], "hi": v[3:6], "periodic": meta.get("periodic", ""), "spheres": np.array(rows, dtype=float).reshape(-1, 4)}


def read_scene_json(run_dir):
    path = os.path.join(run_dir, "scene.json")
    if not os.path.exists(path):
        raise SystemExit(f"{path} is missing: run `shearperm shear SCENE -o {run_dir}` first (it writes scene.json)")
    with open(path) as f:
        return json.load(f)


def write_json(path, data):
    d = os.path.dirname(os.path.abspath(path))
    os.makedirs(d, exist_ok=True)
    with open(path, "w") as f:
        json.dump(data, f, indent=1, sort_keys=True, default=_json_default)
        f.write("\n")


def _json_default(o):
    if isinstance(o, (np.floating,)):
        return float(o)
    if isinstance(o, (np.integer,)):
        return int(o)
    if isinstance(o, np.ndarray):
        return o.tolist()
    raise TypeError(type(o))


def script_args():
    """sys.argv[1:] without the `--` that may separate yade's own options from the script's."""
    return [a for a in sys.argv[1:] if a != "--"]


# ----------------------------------------------------------------------------------------------
# materials and contact constants (src/dem/material.hpp: 1/E* = sum (1-nu^2)/E, 1/G* = sum (2-nu)/G)

def young_of(shear_modulus, poisson):
    return 2.0 * shear_modulus * (1.0 + poisson)


def shear_of(young, poisson):
    return young / (2.0 * (1.0 + poisson))


def e_star(ga, nua, gb, nub):
    return 1.0 / ((1 - nua ** 2) / young_of(ga, nua) + (1 - nub ** 2) / young_of(gb, nub))


def g_star(ga, nua, gb, nub):
    return 1.0 / ((2 - nua) / ga + (2 - nub) / gb)


def damping_from_restitution(e):
    """shearperm's restitution -> beta (src/dem/restitution.cpp): 2 sqrt(5/6) |ln e| / sqrt(ln^2 e + pi^2)."""
    if not (0 < e <= 1):
        raise ValueError("restitution must be in (0, 1]")
    l = math.log(e)
    return 2 * math.sqrt(5.0 / 6.0) * -l / math.sqrt(l * l + math.pi ** 2)


def yade_damping(beta, estar, gstar, components="normal+tangential"):
    """YADE's (betan, betas) that give shearperm's contact viscosity.

    shearperm (src/dem/contact_damping.hpp, contact_law.cpp): one coefficient C = beta sqrt(m* k_n),
    k_n = 2 E* sqrt(R* delta) the Hertz tangent stiffness and m* the reduced mass, applied to the
    normal relative velocity and, the SAME C, to the tangential relative velocity (the tangential
    dashpot is off while the contact slides).

    YADE 2023.02a (pkg/dem/HertzMindlin.cpp, Law2_ScGeom_MindlinPhys_Mindlin::go): cn = 2 betan
    sqrt(mbar kn) and cs = 2 betas sqrt(mbar ks), kn = (3/2) kno sqrt(delta) = 2 E* sqrt(R* delta),
    ks = kso sqrt(delta) = 8 G* sqrt(R* delta) (Ip2_FrictMat_FrictMat_MindlinPhys::go: kno =
    4/3 E* sqrt(R*), kso = 8 sqrt(R*) G*, G* = 1/((2-nu1)/G1 + (2-nu2)/G2)), mbar the reduced mass of
    two dynamic bodies or the mass of the dynamic one.

    So cn = C needs betan = beta/2, and cs = C needs betas = (beta/2) sqrt(kn/ks) =
    (beta/2) sqrt(E*/(4 G*)): both stiffnesses grow as sqrt(delta), the ratio is a constant of the
    pair ((2-nu)/(2(1-nu)) for two equal materials: 1.0294 for nu = 0.15).
    """
    normal = components in ("normal+tangential", "normal")
    tangential = components in ("normal+tangential", "tangential")
    betan = 0.5 * beta if normal else 0.0
    betas = 0.5 * beta * math.sqrt(estar / (4.0 * gstar)) if tangential else 0.0
    return betan, betas


DAMPING_NOTE = (
    "shearperm: C = beta sqrt(m* k_n) on the normal and (same C, from k_n) the tangential relative velocity; "
    "YADE Law2_ScGeom_MindlinPhys_Mindlin: cn = 2 betan sqrt(mbar kn), cs = 2 betas sqrt(mbar ks); "
    "so betan = beta/2 and betas = (beta/2) sqrt(kn/ks) = (beta/2) sqrt(E*/(4 G*)) give cn = cs = C "
    "(mbar = m* because the platen grains are dynamic bodies with blocked DOFs). Remaining differences: "
    "YADE tests Coulomb on the elastic shear force alone and adds the dashpot only when not sliding "
    "(the total may exceed mu N); shearperm limits elastic + dashpot together to mu N. YADE clamps the "
    "normal force (elastic - viscous) at zero, shearperm lets the viscous part pull at the end of a "
    "contact. YADE rotates the shear force with the contact frame (ScGeom::rotate), shearperm projects "
    "it on the new tangent plane and rescales it.")


# ----------------------------------------------------------------------------------------------
# equilibrium measures (src/dem/equilibrium.cpp)

def contact_network(n_grains, pairs, min_contacts=4):
    """coordination (2 contacts / grains), mechanical coordination (mean coordination of the grains
    left after removing, repeatedly, those with fewer than min_contacts contacts) and rattlers."""
    neighbours = [[] for _ in range(n_grains)]
    for i, j in pairs:
        neighbours[i].append(j)
        neighbours[j].append(i)
    degree = [len(nb) for nb in neighbours]
    removed = [d < min_contacts for d in degree]
    stack = [g for g in range(n_grains) if removed[g]]
    while stack:
        g = stack.pop()
        for k in neighbours[g]:
            if removed[k]:
                continue
            degree[k] -= 1
            if degree[k] < min_contacts:
                removed[k] = True
                stack.append(k)
    kept = [g for g in range(n_grains) if not removed[g]]
    kept_ends = sum(degree[g] for g in kept)
    return {
        "coordination": 2.0 * len(pairs) / n_grains,
        "mechanical_coordination": kept_ends / len(kept) if kept else 0.0,
        "rattlers": n_grains - len(kept),
        "rattler_fraction": (n_grains - len(kept)) / n_grains,
    }


# ----------------------------------------------------------------------------------------------
# porosity between two planes (src/micro/slab_porosity.cpp: exact sphere-slab volumes)

def slab_solid_volume(centres, radii, lo, hi):
    """Sum over spheres of the volume between the planes y = lo and y = hi (centres: the y values)."""
    a = np.clip(lo - centres, -radii, radii)
    b = np.clip(hi - centres, -radii, radii)
    v = math.pi * (radii * radii * (b - a) - (b ** 3 - a ** 3) / 3.0)
    return float(np.sum(np.where(b > a, v, 0.0)))


# ----------------------------------------------------------------------------------------------
# history.csv (src/app/shear_output.cpp history_header())

HISTORY_COLUMNS = ("step,time,strain,height,volumetric_strain,sigma_xx,sigma_yy,sigma_zz,sigma_xy,sigma_xz,sigma_yz,mean_stress,"
                   "stress_ratio,friction_angle_deg,platen_sigma_yy,platen_sigma_xy,porosity,coordination,sliding_fraction,contacts,"
                   "kinetic,elastic,friction,viscous,mass_damping,external_work,energy_balance,wall_s").split(",")


def read_history(path):
    """history.csv as {column: np.array}, the '# key: value' lines in ['meta']."""
    meta, lines = read_csv_lines(path)
    header = lines[0].split(",")
    rows = [[float(t) if t.lower() != "nan" else math.nan for t in line.split(",")] for line in lines[1:]]
    data = np.array(rows, dtype=float).reshape(-1, len(header))
    out = {h: data[:, k] for k, h in enumerate(header)}
    out["meta"] = meta
    return out


def strength(history, final_strain, vertical_stress):
    """Peak and residual stress ratio as strength() in src/app/cmd_shear.cpp."""
    strain, ratio = history["strain"], history["stress_ratio"]
    dil, servo = history["volumetric_strain"], history["platen_sigma_yy"]
    peak = int(np.argmax(ratio))  # first maximum, as the C++ loop with '>'
    late = strain >= 0.75 * final_strain
    residual = float(np.mean(ratio[late])) if np.any(late) else float(ratio[-1])
    after = strain >= 0.01
    servo_error = float(np.max(np.abs(servo[after] / vertical_stress - 1))) if np.any(after) else 0.0
    deg = 180 / math.pi
    return {
        "peak_stress_ratio": float(ratio[peak]),
        "peak_friction_angle_deg": math.atan(ratio[peak]) * deg,
        "peak_strain": float(strain[peak]),
        "residual_stress_ratio": residual,
        "residual_friction_angle_deg": math.atan(residual) * deg,
        "residual_strain_range": [0.75 * final_strain, final_strain],
        "max_volumetric_strain": float(max(0.0, np.max(dil))),
        "final_volumetric_strain": float(dil[-1]),
        "servo_max_error_after_1pct": servo_error,
    }
