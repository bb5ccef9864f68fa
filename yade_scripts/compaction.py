"""YADE side of the compaction cross-check: `yade -n -x -j1 compaction.py RUN/ [-o OUT.json] [--cap servo|phases]
[--require-kinetic] [--max-steps N] [--progress EVERY]`.

Takes the sparse grains `shearperm shear` started its compaction from (RUN/sparse.csv) and every
setting it used (RUN/scene.json), compacts them in YADE 2023.02a without friction to the same
isotropic stress and prints (and writes to OUT.json) the state reached, with the keys of
RUN/compaction.json: porosity, coordination, mechanical_coordination, rattler_fraction,
unbalanced_force, kinetic_to_elastic, stress_diagonal, steps, wall_s.

The two codes' compaction (src/dem/packing.cpp compact_isotropic; read its phases there):
  - contact law: Hertz without friction and with the normal viscosity C = beta sqrt(m* k_n):
    Ip2_FrictMat_FrictMat_MindlinPhys + Law2_ScGeom_MindlinPhys_Mindlin with betan = beta/2
    (common.yade_damping), FrictMat young = 2 G (1 + nu), frictionAngle 0, the same dt;
  - the cell: YADE's PeriTriaxController (pkg/dem/PeriIsoCompressor.cpp) with stressMask 7 and
    goal = -mean_stress on each axis (YADE's stress is negative in compression). Its own servo
    (strain rate from the stress error over the cell stiffness, smoothed by growDamping) replaces
    shearperm's rate = gain (sigma - sigma*)/sigma*; its maxStrainRate follows shearperm's phases:
    gas_rate until the solid fraction reaches quasi_static_from or the mean stress 1% of the target,
    then (--cap phases) quasi_static_rate, or (--cap servo, the default) min(quasi_static_rate,
    gain |sigma_aa/sigma* - 1|) per axis, re-evaluated every measure_every steps. The second is
    shearperm's rate law as a ceiling: PeriTriaxController's own gain is so high that near the
    goal it flips between +-maxStrainRate, which keeps stirring the packing; with the phases cap it
    reached equilibrium after 198,853 steps on tests/shear/small.toml (I = 1e-3, 12.5/s cap;
    porosity 0.3482 against shearperm's 0.3473) but not in 13 minutes (~2e5 steps; the unbalanced
    force still 0.1 at step 75,000) with tests/yade/compaction.toml's 50/s cap at dt = 0.3 of the
    Rayleigh step, where the servo cap converged in 136,321 steps (porosity 0.3479 / 0.3465);
  - globUpdate = 1: the controller recomputes the stress from the contacts every step. Between
    recomputations it extrapolates with d(sigma) = d(eps)/L K/A, L^2 times the elastic estimate
    d(eps) L K/A: ~5000 times too large in a 1.4 cm cell (at step 10 of the gas phase it predicted
    -9e5 Pa where the contacts carried ~1 Pa, and the cell grew);
  - the stop: PeriTriaxController's doneHook runs when every normal stress is within
    relStressTol = stress_tolerance of the goal and Shop::unbalancedForce (mean resultant over
    dynamic bodies / mean contact force, the definition of shearperm's unbalanced_force_ratio) is
    below maxUnbalanced = max_unbalanced. absStressTol (1 kPa by default in YADE) is lifted to the
    same relative tolerance. With --require-kinetic the hook also waits for kinetic/elastic energy
    below max_kinetic_to_elastic (shearperm's third test); without it the ratio is only reported;
  - Cundall's local damping: NewtonIntegrator.damping = compaction.local_damping when scene.json has
    it (0 or absent: none, shearperm's frozen binary has none).
Equilibrium measures as src/dem/equilibrium.cpp: coordination = 2 contacts / grains, mechanical
coordination after removing grains with < 4 contacts repeatedly, rattler fraction.
"""
import math
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0])))
import common  # noqa: E402

from yade import O, utils  # noqa: E402
from yade.wrapper import (FrictMat, ForceResetter, InsertionSortCollider, Bo1_Sphere_Aabb, InteractionLoop,  # noqa: E402
                          Ig2_Sphere_Sphere_ScGeom, Ip2_FrictMat_FrictMat_MindlinPhys, Law2_ScGeom_MindlinPhys_Mindlin,
                          NewtonIntegrator, PeriTriaxController, PyRunner, MatchMaker)
from yade.minieigenHP import Vector3  # noqa: E402


def parse():
    args = common.script_args()
    if not args or args[0].startswith("-"):
        raise SystemExit("usage: yade -n -x -j1 compaction.py RUN/ [-o OUT.json] [--require-kinetic] [--max-steps N] [--progress EVERY] [--cap servo|phases]")
    opts = {"run": args[0], "out": None, "require_kinetic": False, "max_steps": None, "progress": 0, "cap": "servo"}
    k = 1
    while k < len(args):
        if args[k] == "-o":
            opts["out"] = args[k + 1]
            k += 2
        elif args[k] == "--require-kinetic":
            opts["require_kinetic"] = True
            k += 1
        elif args[k] == "--cap" and args[k + 1] in ("servo", "phases"):
            opts["cap"] = args[k + 1]
            k += 2
        elif args[k] == "--progress":
            opts["progress"] = int(args[k + 1])
            k += 2
        elif args[k] == "--max-steps":
            opts["max_steps"] = int(args[k + 1])
            k += 2
        else:
            raise SystemExit(f"compaction.py: unknown argument {args[k]}")
    return opts


cfg = parse()
scene = common.read_scene_json(cfg["run"])
sparse = common.read_particles_csv(os.path.join(cfg["run"], "sparse.csv"))
mat, comp, run = scene["material"], scene["compaction"], scene["run"]
lo, hi = sparse["lo"], sparse["hi"]
if sparse["periodic"] != "xyz":
    raise SystemExit("sparse.csv must be periodic in x, y and z")

G, nu, rho = mat["shear_modulus"], mat["poisson"], mat["density"]
beta = mat["damping"]
estar, gstar = common.e_star(G, nu, G, nu), common.g_star(G, nu, G, nu)
betan, betas = common.yade_damping(beta, estar, gstar, run.get("damping_components", "normal+tangential"))
if run.get("damping_mass", "reduced") != "reduced":
    raise SystemExit("YADE's Mindlin law uses the reduced mass: run.damping_mass must be 'reduced'")
sigma_star = comp["mean_stress"]
local_damping = float(comp.get("local_damping", 0.0) or 0.0)
max_steps = cfg["max_steps"] or int(comp["max_steps"])
every = max(1, int(comp.get("measure_every", 10)))

O.reset()
O.periodic = True
O.cell.setBox(Vector3(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]))
m = O.materials.append(FrictMat(young=common.young_of(G, nu), poisson=nu, density=rho, frictionAngle=0.0))
spheres = sparse["spheres"]
for x, y, z, r in spheres:
    O.bodies.append(utils.sphere((x - lo[0], y - lo[1], z - lo[2]), r, material=m))
n = len(O.bodies)
solid_volume = float(sum(4.0 / 3.0 * math.pi * r ** 3 for r in spheres[:, 3]))

state = {"done": False, "phase": "gas", "phase_steps": {"gas": 0, "approach": 0}}


def kinetic_to_elastic():
    elastic = 0.0
    for I in O.interactions:
        if I.isReal:
            d = I.geom.penetrationDepth
            if d > 0:
                elastic += 0.4 * I.phys.kno * d ** 2.5  # Hertz: integral of kno d^1.5
    return utils.kineticEnergy() / elastic if elastic > 0 else math.inf


def on_goal():
    # PeriTriaxController calls this when the stresses are within tolerance and the unbalanced force is low
    if cfg["require_kinetic"] and kinetic_to_elastic() >= comp["max_kinetic_to_elastic"]:
        return
    state["done"] = True
    O.pause()


def phases():
    # shearperm's gas phase ends at quasi_static_from or at 1% of the target mean stress
    if O.iter >= max_steps:
        O.pause()
    if cfg["progress"] and O.iter % cfg["progress"] == 0:
        s = utils.getStress()
        print(f"compaction.py: step {O.iter} {state['phase']} porosity {1 - solid_volume / O.cell.volume:.5f} "
              f"stress {-s[0, 0]:.0f} {-s[1, 1]:.0f} {-s[2, 2]:.0f} unbalanced {utils.unbalancedForce():.2e} "
              f"rate {O.cell.velGrad[0, 0]:.2f} {O.cell.velGrad[1, 1]:.2f} {O.cell.velGrad[2, 2]:.2f}", file=sys.stderr, flush=True)
    if state["phase"] != "gas":
        if cfg["cap"] == "servo":
            s = utils.getStress()
            triax.maxStrainRate = Vector3(*[min(comp["quasi_static_rate"], max(comp["gain"] * abs(-s[a, a] / sigma_star - 1), 1e-3))
                                            for a in range(3)])
        return
    s = utils.getStress()
    mean = -(s[0, 0] + s[1, 1] + s[2, 2]) / 3.0
    if solid_volume / O.cell.volume >= comp["quasi_static_from"] or mean >= 0.01 * sigma_star:
        state["phase"] = "approach"
        state["phase_steps"]["gas"] = O.iter
        triax.maxStrainRate = Vector3(*(3 * [comp["quasi_static_rate"]]))


# the same viscosity for every pair of the one material (MatchMaker over material ids)
O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb()]),
    InteractionLoop([Ig2_Sphere_Sphere_ScGeom()],
                    [Ip2_FrictMat_FrictMat_MindlinPhys(betan=MatchMaker(matches=((m, m, betan),)),
                                                       betas=MatchMaker(matches=((m, m, betas),)))],
                    [Law2_ScGeom_MindlinPhys_Mindlin()]),
    PeriTriaxController(label="triax", stressMask=7, goal=Vector3(-sigma_star, -sigma_star, -sigma_star),
                        maxStrainRate=Vector3(*(3 * [comp["gas_rate"]])), relStressTol=comp["stress_tolerance"],
                        absStressTol=comp["stress_tolerance"] * sigma_star, maxUnbalanced=comp["max_unbalanced"],
                        globUpdate=1, doneHook="on_goal()"),
    PyRunner(command="phases()", iterPeriod=every, initRun=True),
    NewtonIntegrator(damping=local_damping, gravity=(0, 0, 0)),
]
O.dt = run["dt"]

start = time.time()
O.run()
O.wait()
wall = time.time() - start

pairs = []
for I in O.interactions:
    if I.isReal and I.geom.penetrationDepth > 0:
        pairs.append((I.id1, I.id2))
net = common.contact_network(n, pairs)
stress = utils.getStress()  # Love-Weber over the cell volume, negative in compression
result = {
    "code": "yade " + "2023.02a",
    "reached": state["done"],
    "grains": n,
    "steps": O.iter,
    "phase_steps": {"gas": state["phase_steps"]["gas"], "approach_and_relax": O.iter - state["phase_steps"]["gas"]},
    "dt": O.dt,
    "porosity": 1.0 - solid_volume / O.cell.volume,
    "coordination": net["coordination"],
    "mechanical_coordination": net["mechanical_coordination"],
    "rattler_fraction": net["rattler_fraction"],
    "unbalanced_force": utils.unbalancedForce(),
    "kinetic_to_elastic": kinetic_to_elastic(),
    "stress_diagonal": [-stress[0, 0], -stress[1, 1], -stress[2, 2]],
    "mean_stress": -(stress[0, 0] + stress[1, 1] + stress[2, 2]) / 3.0,
    "cell": [O.cell.size[0], O.cell.size[1], O.cell.size[2]],
    "wall_s": wall,
    "settings": {"betan": betan, "betas": betas, "local_damping": local_damping, "require_kinetic": cfg["require_kinetic"],
                 "gas_rate": comp["gas_rate"], "quasi_static_rate": comp["quasi_static_rate"],
                 "quasi_static_from": comp["quasi_static_from"], "stress_tolerance": comp["stress_tolerance"],
                 "max_unbalanced": comp["max_unbalanced"], "cap": cfg["cap"],
                 "controller": "PeriTriaxController(stressMask=7, globUpdate=1)"},
}
if cfg["out"]:
    common.write_json(cfg["out"], result)
print("YADE_RESULT " + __import__("json").dumps(result, default=common._json_default))
