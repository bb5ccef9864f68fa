"""A `shearperm dem` verification scene run in YADE: `yade -n -x -j1 impact.py SCENE.toml -o OUTDIR [--set section.key=value ...]`.

Reads the scene with tomllib (the keys of src/dem/scene.hpp: [[material]], [[particle]], [[plane]],
[packing], [box], [run]), builds it in YADE 2023.02a and writes OUTDIR/summary.json with the keys of
`shearperm dem`'s summary where they exist: contacts (i, j as an index or "plane:K", first_time,
duration, max_overlap, max_normal_force), particles (id, position, velocity, angular_velocity),
time, steps, dt, wall_s, loop_s, particle_steps_per_s, tangential, and `yade` (what was mapped how).

Mapping (see common.py for the damping):
  - materials: FrictMat(young = 2 G (1 + nu) when the scene gives shear_modulus, poisson, density,
    frictionAngle = atan(friction)); contact viscosity beta (or restitution -> beta as
    src/dem/restitution.cpp) -> Ip2_FrictMat_FrictMat_MindlinPhys betan / betas per material pair
    (MatchMaker), the pair's beta the mean of the two as src/dem/material.cpp; damping_components
    picks which of the two is set;
  - contact law: Ig2_Sphere_Sphere_ScGeom / Ig2_Wall_Sphere_ScGeom + Law2_ScGeom_MindlinPhys_Mindlin,
    NewtonIntegrator(damping = 0, gravity = [run] gravity). YADE has one tangential law, incremental
    no-slip Mindlin: `tangential = "thornton-randall"` scenes run with it too (flagged in the output);
  - planes: YADE walls (utils.wall: axis-aligned normals only; `sense` keeps the scene's side). Ip2
    takes the wall's reference radius equal to the sphere's, so R* = r/2 where Hertz against a plane
    has R* = r; a PyRunner after the InteractionLoop therefore sets kno = 4/3 E* sqrt(r) and kso =
    8 G* sqrt(r) on every sphere-wall contact each step (the force of a contact's very first step
    still uses the r/2 value: ~(v dt / delta_max)^1.5 of the peak force, 1e-5 here);
  - fixed and driven particles: dynamic bodies with every DOF blocked (their velocity stays as set),
    so that the viscous mass is the pair's reduced mass as shearperm's, not YADE's "mass of the
    dynamic body" for a non-dynamic one;
  - steps: ceil(duration / dt), dt from [run] dt or safety x the Rayleigh step (src/dem/world.cpp).
  - records: after each InteractionLoop every touching pair adds dt to its duration and updates its
    maxima (the force: |normalForce|, elastic minus viscous, clamped at zero by YADE); first_time is
    the time of the first step in contact, as shearperm's (a PyRunner with initRun: YADE's
    periodic engines skip iteration 0 otherwise). Velocities are YADE's leap-frog values at
    t - dt/2 (shearperm reports v(t) = v(t - dt/2) + dt F/2m: equal once the contacts have ended).
Refused (one line): [[body]], mass_damping != 0, damping_mass = "lighter", periodic boxes other than
"xyz" or "none", plane normals not along an axis.
"""
import math
import os
import sys
import time
import tomllib

sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0])))
import common  # noqa: E402

from yade import O, utils  # noqa: E402
from yade.wrapper import (FrictMat, ForceResetter, InsertionSortCollider, Bo1_Sphere_Aabb, Bo1_Wall_Aabb, InteractionLoop,  # noqa: E402
                          Ig2_Sphere_Sphere_ScGeom, Ig2_Wall_Sphere_ScGeom, Ip2_FrictMat_FrictMat_MindlinPhys,
                          Law2_ScGeom_MindlinPhys_Mindlin, NewtonIntegrator, PyRunner, MatchMaker)
from yade.minieigenHP import Vector3  # noqa: E402


def fail(msg):
    print(f"impact.py: {msg}", file=sys.stderr)
    sys.exit(2)


def parse_args():
    args = common.script_args()
    if not args or args[0].startswith("-"):
        fail("usage: yade -n -x -j1 impact.py SCENE.toml -o OUTDIR [--set section.key=value ...]")
    a = {"scene": args[0], "out": None, "set": []}
    k = 1
    while k < len(args):
        if args[k] == "-o" and k + 1 < len(args):
            a["out"] = args[k + 1]
            k += 2
        elif args[k] == "--set" and k + 1 < len(args):
            a["set"].append(args[k + 1])
            k += 2
        else:
            fail(f"unknown argument {args[k]}")
    if not a["out"]:
        fail("-o OUTDIR is required")
    return a


def apply_override(root, text):
    """section.key=value or section[N].key=value; the value is TOML (a bare word is a string)."""
    path, eq, value = text.partition("=")
    if not eq:
        fail(f"--set {text}: expected section.key=value")
    try:
        v = tomllib.loads("v = " + value)["v"]
    except tomllib.TOMLDecodeError:
        v = value
    parts = path.split(".")
    t = root
    for name in parts[:-1]:
        if "[" in name:
            base, idx = name[:-1].split("[")
            t = t[base][int(idx)]
        else:
            t = t.setdefault(name, {})
    t[parts[-1]] = v


def material_of(t):
    nu = float(t["poisson"])
    if "young" in t and "shear_modulus" in t:
        fail(f"material '{t['name']}': give young or shear_modulus, not both")
    G = float(t["shear_modulus"]) if "shear_modulus" in t else common.shear_of(float(t["young"]), nu)
    if "restitution" in t and "damping" in t:
        fail(f"material '{t['name']}': give restitution or damping, not both")
    beta = common.damping_from_restitution(float(t["restitution"])) if "restitution" in t else float(t.get("damping", 0.0))
    return {"name": t["name"], "G": G, "nu": nu, "rho": float(t["density"]), "mu": float(t.get("friction", 0.0)), "beta": beta}


def rayleigh_step(radii_by_material):
    step = math.inf
    for m, r in radii_by_material:
        step = min(step, math.pi * r * math.sqrt(m["rho"] / m["G"]) / (0.1631 * m["nu"] + 0.8766))
    return step


args = parse_args()
with open(args["scene"], "rb") as f:
    root = tomllib.load(f)
for o in args["set"]:
    apply_override(root, o)
if root.get("body"):
    fail("[[body]] (rigid bodies) is not mapped to YADE by this script")
run = root.get("run", {})
if float(run.get("mass_damping", 0.0)) != 0:
    fail("mass_damping has no YADE counterpart here (NewtonIntegrator.damping is Cundall's, not viscous)")
if run.get("damping_mass", "reduced") != "reduced":
    fail("YADE's Mindlin law uses the reduced mass: damping_mass must be \"reduced\"")
components = run.get("damping_components", "normal+tangential")

mats = [material_of(t) for t in root.get("material", [])]
index = {m["name"]: k for k, m in enumerate(mats)}
particles = []
for t in root.get("particle", []):
    particles.append({"mat": index[t["material"]], "x": [float(c) for c in t["position"]], "r": float(t["radius"]),
                      "v": [float(c) for c in t.get("velocity", [0, 0, 0])], "w": [float(c) for c in t.get("angular_velocity", [0, 0, 0])],
                      "motion": t.get("motion", "free")})
if "packing" in root:
    pk = root["packing"]
    csv = pk["file"] if os.path.isabs(pk["file"]) else os.path.join(os.path.dirname(os.path.abspath(args["scene"])), pk["file"])
    for x, y, z, r in common.read_particles_csv(csv)["spheres"]:
        particles.append({"mat": index[pk["material"]], "x": [x, y, z], "r": r, "v": [float(c) for c in pk.get("velocity", [0, 0, 0])],
                          "w": [0.0, 0.0, 0.0], "motion": "free"})
planes = []
for t in root.get("plane", []):
    n = [float(c) for c in t["normal"]]
    axis = [k for k in range(3) if n[k] != 0]
    if len(axis) != 1:
        fail(f"plane normal {n}: only axis-aligned planes map to YADE walls here")
    planes.append({"mat": index[t["material"]], "point": [float(c) for c in t.get("point", [0, 0, 0])], "axis": axis[0],
                   "sense": 1 if n[axis[0]] > 0 else -1})
box = root.get("box")
periodic = box.get("periodic", "none") if box else "none"
if periodic not in ("none", "xyz"):
    fail(f"[box] periodic = \"{periodic}\": YADE's cell is periodic in all three axes or none")
shift = [0.0, 0.0, 0.0]

dt_auto = rayleigh_step([(mats[p["mat"]], p["r"]) for p in particles])
dt = float(run["dt"]) if "dt" in run else float(run.get("safety", 0.2)) * dt_auto
if dt > dt_auto:
    fail(f"dt = {dt} s is above the critical (Rayleigh) step {dt_auto} s")
steps = int(math.ceil(float(run["duration"]) / dt - 1e-9))

O.reset()
if periodic == "xyz":
    lo, hi = [float(c) for c in box["lo"]], [float(c) for c in box["hi"]]
    O.periodic = True
    O.cell.setBox(Vector3(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]))
    shift = [-c for c in lo]
ymat = [O.materials.append(FrictMat(young=common.young_of(m["G"], m["nu"]), poisson=m["nu"], density=m["rho"], frictionAngle=math.atan(m["mu"])))
        for m in mats]
for p in particles:
    b = utils.sphere([p["x"][k] + shift[k] for k in range(3)], p["r"], material=ymat[p["mat"]])
    b.state.vel = Vector3(*p["v"]) if p["motion"] != "fixed" else Vector3(0, 0, 0)
    b.state.angVel = Vector3(*p["w"]) if p["motion"] != "fixed" else Vector3(0, 0, 0)
    if p["motion"] in ("fixed", "driven"):
        b.state.blockedDOFs = "xyzXYZ"
    O.bodies.append(b)
n_particles = len(particles)
for pl in planes:
    O.bodies.append(utils.wall(pl["point"][pl["axis"]] + shift[pl["axis"]], axis=pl["axis"], sense=pl["sense"], material=ymat[pl["mat"]]))

# per material pair: beta the mean of the two (src/dem/material.cpp), then YADE's betan, betas
bn, bs, pair_constants = [], [], {}
for a in range(len(mats)):
    for b in range(a, len(mats)):
        ma, mb = mats[a], mats[b]
        es, gs = common.e_star(ma["G"], ma["nu"], mb["G"], mb["nu"]), common.g_star(ma["G"], ma["nu"], mb["G"], mb["nu"])
        betan, betas = common.yade_damping(0.5 * (ma["beta"] + mb["beta"]), es, gs, components)
        bn.append((ymat[a], ymat[b], betan))
        bs.append((ymat[a], ymat[b], betas))
        pair_constants[(ymat[a], ymat[b])] = pair_constants[(ymat[b], ymat[a])] = (es, gs)

records = {}


def key_of(I):
    i, j = I.id1, I.id2
    if i >= n_particles and j < n_particles:
        i, j = j, i
    return (i, j)


def after_contacts():
    # sphere-wall stiffness with R* = r (see the module doc), then the contact records
    t = O.time
    for I in O.interactions:
        if not I.isReal:
            continue
        i, j = key_of(I)
        if j >= n_particles:
            es, gs = pair_constants[(O.bodies[i].material.id, O.bodies[j].material.id)]
            r = O.bodies[i].shape.radius
            I.phys.kno = 4.0 / 3.0 * es * math.sqrt(r)
            I.phys.kso = 8.0 * gs * math.sqrt(r)
        d = I.geom.penetrationDepth
        if d <= 0:
            continue
        rec = records.setdefault((i, j), {"first_time": t, "duration": 0.0, "max_overlap": 0.0, "max_normal_force": 0.0})
        if O.iter > 0:  # shearperm's first evaluation (its constructor's) adds no time
            rec["duration"] += O.dt
        rec["max_overlap"] = max(rec["max_overlap"], d)
        rec["max_normal_force"] = max(rec["max_normal_force"], I.phys.normalForce.norm())


O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Wall_Aabb()]),
    InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom()],
                    [Ip2_FrictMat_FrictMat_MindlinPhys(betan=MatchMaker(matches=bn), betas=MatchMaker(matches=bs))],
                    [Law2_ScGeom_MindlinPhys_Mindlin()]),
    PyRunner(command="after_contacts()", iterPeriod=1, initRun=True),
    NewtonIntegrator(damping=0.0, gravity=Vector3(*[float(c) for c in run.get("gravity", [0, 0, 0])])),
]
O.dt = dt
start = time.time()
O.run(steps, True)
loop_s = time.time() - start

contacts = []
for (i, j), rec in sorted(records.items(), key=lambda kv: (kv[0][0], kv[0][1] >= n_particles, kv[0][1])):
    contacts.append({"i": i, "j": j if j < n_particles else f"plane:{j - n_particles}", **rec})
out_particles = []
kinetic = 0.0
for k in range(n_particles):
    s = O.bodies[k].state
    out_particles.append({"id": k, "position": [s.pos[c] - shift[c] for c in range(3)], "velocity": list(s.vel), "angular_velocity": list(s.angVel)})
    kinetic += 0.5 * s.mass * s.vel.squaredNorm() + 0.5 * s.inertia[0] * s.angVel.squaredNorm()
law = run.get("tangential", "thornton-randall")
summary = {
    "scene": os.path.abspath(args["scene"]),
    "overrides": args["set"],
    "time": O.time,
    "steps": O.iter,
    "dt": O.dt,
    "critical_step": dt_auto,
    "tangential": "mindlin",
    "scene_tangential": law,
    "energy": {"kinetic": kinetic},
    "wall_s": loop_s,
    "loop_s": loop_s,
    "particle_steps_per_s": n_particles * O.iter / loop_s if loop_s > 0 else 0.0,
    "contacts": contacts,
    "particles": out_particles,
    "yade": {
        "version": "2023.02a",
        "law": "Ig2_Sphere_Sphere_ScGeom/Ig2_Wall_Sphere_ScGeom + Ip2_FrictMat_FrictMat_MindlinPhys + Law2_ScGeom_MindlinPhys_Mindlin",
        "betan": [list(x) for x in bn], "betas": [list(x) for x in bs],
        "plane_stiffness": "kno, kso reset to R* = r on sphere-wall contacts",
        "damping_mapping": common.DAMPING_NOTE,
        "warning": "" if law == "mindlin" else f"the scene asks for tangential = \"{law}\"; YADE ran its Mindlin law",
    },
}
os.makedirs(args["out"], exist_ok=True)
common.write_json(os.path.join(args["out"], "summary.json"), summary)
print("YADE_RESULT " + __import__("json").dumps({k: summary[k] for k in ("steps", "time", "contacts", "particles")}))
