"""YADE side of the shear cross-check: `yade -n -x -j1 simple_shear.py RUN/ [--strain S] [--timing] -o OUTDIR`.

Shears shearperm's compacted assembly (RUN/packing.csv) in YADE 2023.02a with every setting of
RUN/scene.json, as src/dem/simple_shear.cpp and src/app/cmd_shear.cpp do, and writes
OUTDIR/history.csv (the columns of history_header() in src/app/shear_output.cpp) and
OUTDIR/summary.json (strength as strength() in cmd_shear.cpp, wall_s, shear_loop_s,
particle_steps_per_s, steps, the mapping used).

The set-up, mirroring simple_shear.cpp:
  - platens: grains whose centres lie within platen_thickness of the compacted cell's bottom / top
    faces (y < lo + t: bottom, y >= hi - t: top). They are dynamic YADE bodies with all six DOFs
    blocked (velocity kept as set; angular velocity 0), the bottom at rest, the top moved by a
    TranslationEngine whose velocity the servo sets every step. Dynamic, so that
    Law2_ScGeom_MindlinPhys_Mindlin's viscous mass is the pair's reduced mass as shearperm's (for
    a non-dynamic body YADE takes the other body's mass). Grains of one platen do not interact
    (groupMask + the collider's avoidSelfInteractionMask), as grains of one shearperm rigid body.
  - cell: periodic in x and z at the compacted widths; along y the YADE cell is three compacted
    heights long, the sample in its middle third, so nothing touches across y (shearperm breaks the
    y-periodicity at the start of shear).
  - contact law: FrictMat(young = 2 G (1 + nu), poisson, density, frictionAngle = atan(mu)),
    Ip2_FrictMat_FrictMat_MindlinPhys with betan / betas from common.yade_damping (cn = cs =
    shearperm's C = beta sqrt(m* k_n)), Law2_ScGeom_MindlinPhys_Mindlin, NewtonIntegrator damping 0,
    dt = scene.json run.dt. YADE's tangential law is Mindlin's (incremental, no-slip stiffness
    8 G* sqrt(R* delta)): compare with shearperm runs made with run.tangential = "mindlin".
  - servo (SimpleShear's step_fraction law, scene.json shear.servo = "step_fraction"; a scene with the
    impedance law is refused): every step the top platen moves by
    dy = alpha (sigma - sigma*) A / K + v_I dt, v_I += alpha f_I (sigma - sigma*) A / (K dt) clamped
    to +-cap/dt, |dy| <= cap = 1% of the smallest radius, K = sum 3F/(2 delta) n_y^2 over the top
    platen's contacts with free grains, updated every stiffness_every servo steps; sigma from the
    platen's summed contact force of the previous step (shearperm's World keeps the body's force of
    the step before, the servo reads that one: emulated).
  - sequence: settle (servo only, x at rest) until |sigma/sigma* - 1| < settle_tolerance for
    settle_hold steps (at most 50 hold + 100000 steps); then H0 = the settled height, strain and
    the ramp start; the x speed rises linearly over ramp_strain to shear_rate H0.
  - history rows every max(1, round(1e-3 / (shear_rate dt))) shear steps and at every snapshot
    strain (snapshot_every), as cmd_shear.cpp; each row the mean of measure() samples taken every
    max(1, rows/10) steps (IntervalMean) and of the platen stresses of every step.
  - measure() (shear_output.cpp): Love-Weber sum over the sample volume A H (not utils.getStress,
    which divides by the cell volume), each contact's branch weighted by the free grains' share
    (r_i free_i + r_j free_j)/(r_i + r_j), sigma_ab = sum f_a l_b / V with f on the second body and
    l from the first to the second (compression positive, not symmetrized); porosity between the
    platens' inner faces from exact sphere-slab volumes of all grains; coordination = contact ends
    on free grains / free grains; sliding fraction = sliding contacts / contacts.
Energy columns: kinetic from utils.kineticEnergy(); the others NaN (not tracked here).
--timing: the seconds spent in each engine (the Python driver, PyRunner, included) go to summary.json.
"""
import argparse
import json
import math
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0])))
import common  # noqa: E402
import numpy as np  # noqa: E402

from yade import O, utils  # noqa: E402
from yade.wrapper import (FrictMat, ForceResetter, InsertionSortCollider, Bo1_Sphere_Aabb, InteractionLoop,  # noqa: E402
                          Ig2_Sphere_Sphere_ScGeom, Ip2_FrictMat_FrictMat_MindlinPhys, Law2_ScGeom_MindlinPhys_Mindlin,
                          NewtonIntegrator, PyRunner, MatchMaker, TranslationEngine)
from yade.minieigenHP import Vector3  # noqa: E402

T_START = time.time()


def shear_args():
    ap = argparse.ArgumentParser(prog="simple_shear.py", usage="yade -n -x -j1 simple_shear.py RUN/ [--strain S] -o OUTDIR [--timing]")
    ap.add_argument("run")
    ap.add_argument("--strain", type=float)
    ap.add_argument("-o", dest="out", required=True)
    ap.add_argument("--timing", action="store_true")
    return vars(ap.parse_args(common.script_args()))


CFG = shear_args()
SC = common.read_scene_json(CFG["run"])
PACK = common.read_particles_csv(os.path.join(CFG["run"], "packing.csv"))
MAT, SH, RUNS = SC["material"], SC["shear"], SC["run"]
if SH.get("servo", "step_fraction") != "step_fraction":
    sys.exit(f"{CFG['run']}/scene.json: servo {SH['servo']!r}; this script emulates the step_fraction servo only: shear with "
             "--set shear.servo='\"step_fraction\"' to compare with YADE")
FINAL = CFG["strain"] if CFG["strain"] is not None else SH["strain"]
if RUNS.get("damping_mass", "reduced") != "reduced":
    raise SystemExit("YADE's Mindlin law uses the reduced mass: run.damping_mass must be 'reduced'")
if float(RUNS.get("mass_damping", 0.0)) != 0.0:
    raise SystemExit("run.mass_damping has no counterpart in this script")

lo, hi = PACK["lo"], PACK["hi"]
L = [hi[k] - lo[k] for k in range(3)]
t_platen = SH["platen_thickness"]
G, nu, rho, mu, beta = MAT["shear_modulus"], MAT["poisson"], MAT["density"], MAT["friction"], MAT["damping"]
estar, gstar = common.e_star(G, nu, G, nu), common.g_star(G, nu, G, nu)
BETAN, BETAS = common.yade_damping(beta, estar, gstar, RUNS.get("damping_components", "normal+tangential"))
sph = PACK["spheres"]
N = len(sph)
kind = np.zeros(N, dtype=int)  # 0 free, 1 bottom, 2 top (simple_shear.cpp classify)
kind[sph[:, 1] < lo[1] + t_platen] = 1
kind[sph[:, 1] >= hi[1] - t_platen] = 2
if not (np.any(kind == 1) and np.any(kind == 2)):
    raise SystemExit("a platen slab holds no grain")
free = kind == 0
n_free = int(np.sum(free))
radii = sph[:, 3].copy()
CAP = 0.01 * float(np.min(radii))
A = L[0] * L[2]
PAD = L[1]  # the sample sits in the middle third of a cell 3 L_y tall
BOTTOM_FACE = PAD + t_platen  # in YADE coordinates (y - lo_y + PAD)

O.reset()
O.periodic = True
O.cell.setBox(Vector3(L[0], 3 * L[1], L[2]))
ymat = O.materials.append(FrictMat(young=common.young_of(G, nu), poisson=nu, density=rho, frictionAngle=math.atan(mu)))
MASK = {0: 0b0011, 1: 0b1001, 2: 0b1010}  # free, bottom, top; bit 3: no interaction within a platen
for k in range(N):
    x, y, z, r = sph[k]
    b = utils.sphere((x - lo[0], y - lo[1] + PAD, z - lo[2]), r, material=ymat)
    b.groupMask = MASK[int(kind[k])]
    if kind[k] != 0:
        b.state.blockedDOFs = "xyzXYZ"
    O.bodies.append(b)
TOP = [k for k in range(N) if kind[k] == 2]
TOP_SET = set(TOP)


class Shear:
    """The driver's state (SimpleShear's members)."""
    phase = "settle"
    held = 0
    settle_steps = 0
    servo_steps = 0
    shear_steps = 0
    stiffness = 0.0
    integral = 0.0
    disp = [0.0, 0.0]          # of the top platen: x since the start of shear, y since settle / shear start
    H0 = L[1] - 2 * t_platen
    prev_force = [0.0, 0.0]    # the top platen's summed contact force of the previous step (x, y)
    v = [0.0, 0.0]             # the velocity set for the coming step
    history_every = max(1, int(round(1e-3 / (SH["shear_rate"] * RUNS["dt"]))))
    rows = []
    interval = None
    next_snapshot = 1
    loop_start = None
    loop_iter0 = 0
    done = False
    settled = None


S = Shear()
S.sample_every = max(1, S.history_every // 10)


def height():
    return S.H0 + S.disp[1]


def update_stiffness():
    k_sum = 0.0
    seen = set()
    for b in TOP:
        for I in O.interactions.withBody(b):
            if not I.isReal:
                continue
            other = I.id2 if I.id1 == b else I.id1
            if other in TOP_SET or (I.id1, I.id2) in seen:
                continue
            seen.add((I.id1, I.id2))
            d = I.geom.penetrationDepth
            f = I.phys.normalForce.norm()
            if d > 0 and f > 0:
                ny = I.geom.normal[1]
                k_sum += 1.5 * f / d * ny * ny
    S.stiffness = k_sum


def apply_servo(speed_x):
    if S.servo_steps % SH["stiffness_every"] == 0:
        update_stiffness()
    S.servo_steps += 1
    dt = O.dt
    error = S.prev_force[1] / A - SH["vertical_stress"]  # > 0: too much load, move up
    if S.stiffness > 0:
        correction = error * A / S.stiffness
        S.integral = min(max(S.integral + SH["servo_gain"] * SH["integral_fraction"] * correction / dt, -CAP / dt), CAP / dt)
        dy = SH["servo_gain"] * correction + S.integral * dt
    else:
        S.integral = min(max(S.integral + SH["servo_gain"] * SH["integral_fraction"] * (-CAP) / dt, -CAP / dt), CAP / dt)
        dy = -CAP
    S.v = [speed_x, min(max(dy, -CAP), CAP) / dt]
    speed = math.hypot(S.v[0], S.v[1])
    mover.translationAxis = Vector3(S.v[0] / speed, S.v[1] / speed, 0) if speed > 0 else Vector3(1, 0, 0)
    mover.velocity = speed


def measure():
    """measure() of shear_output.cpp on the state now."""
    stress = np.zeros((3, 3))
    contacts = free_ends = sliding = 0
    fl = []
    for I in O.interactions:
        if not I.isReal:
            continue
        g, p = I.geom, I.phys
        d = g.penetrationDepth
        if d <= 0:
            continue
        i, j = I.id1, I.id2
        ri, rj = radii[i], radii[j]
        fi, fj = free[i], free[j]
        share = ((ri if fi else 0.0) + (rj if fj else 0.0)) / (ri + rj)
        n = g.normal
        f = p.normalForce + p.shearForce  # on body 2
        fl.append((f[0], f[1], f[2], n[0], n[1], n[2], share * (ri + rj - d)))
        contacts += 1
        free_ends += int(fi) + int(fj)
        sliding += int(p.isSliding)
    if fl:
        a = np.array(fl)
        branch = a[:, 3:6] * a[:, 6:7]  # from body 1 to body 2, times the free share
        stress = a[:, 0:3].T @ branch  # sum f_a l_b
    ys = np.array([O.bodies[k].state.pos[1] for k in range(N)])
    solid = common.slab_solid_volume(ys, radii, BOTTOM_FACE, BOTTOM_FACE + height())
    return {"stress": stress / (A * height()), "porosity": 1.0 - solid / (A * height()),
            "coordination": free_ends / n_free if n_free else 0.0, "sliding_fraction": sliding / contacts if contacts else 0.0,
            "contacts": contacts}


class Interval:
    def __init__(self):
        self.n = 0
        self.stress = np.zeros((3, 3))
        self.porosity = self.coordination = self.sliding = 0.0
        self.contacts = 0
        self.platen_n = 0
        self.platen = [0.0, 0.0]

    def add(self, m):
        self.n += 1
        self.stress += m["stress"]
        self.porosity += m["porosity"]
        self.coordination += m["coordination"]
        self.sliding += m["sliding_fraction"]
        self.contacts += m["contacts"]

    def add_platen(self, normal, shear):
        self.platen_n += 1
        self.platen[0] += normal
        self.platen[1] += shear


def history_row(interval):
    if interval.n == 0:
        interval.add(measure())
    if interval.platen_n == 0:
        interval.add_platen(S.prev_force[1] / A, -S.prev_force[0] / A)
    n = interval.n
    st = interval.stress / n
    mean = np.trace(st) / 3
    ratio = -st[0, 1] / st[1, 1] if st[1, 1] != 0 else 0.0
    nan = float("nan")
    kinetic = utils.kineticEnergy()
    vals = [O.iter, O.time, S.disp[0] / S.H0, height(), height() / S.H0 - 1, st[0, 0], st[1, 1], st[2, 2], st[0, 1], st[0, 2], st[1, 2],
            mean, ratio, math.degrees(math.atan(ratio)), interval.platen[0] / interval.platen_n, interval.platen[1] / interval.platen_n,
            interval.porosity / n, interval.coordination / n, interval.sliding / n, int(round(interval.contacts / n)),
            kinetic, nan, nan, nan, nan, nan, nan, time.time() - T_START]
    fmt = ["{}", "{:.9e}", "{:.9e}", "{:.9e}", "{:.9e}"] + ["{:.6e}"] * 8 + ["{:.4f}", "{:.6e}", "{:.6e}", "{:.6e}", "{:.5f}", "{:.5f}", "{}"] + \
          ["{:.6e}"] * 7 + ["{:.3f}"]
    return ",".join(f.format(v) for f, v in zip(fmt, vals))


def driver():
    """After the InteractionLoop of every step: bookkeeping of the step just done, then the servo for the next."""
    fx = utils.sumForces(TOP, Vector3(1, 0, 0))
    fy = utils.sumForces(TOP, Vector3(0, 1, 0))
    if O.iter == 0:
        # shearperm's leap-frog start (World's constructor): the stored velocity is v(-dt/2) =
        # v(0) - (dt/2) F(0)/m with v(0) = 0; YADE takes the initial velocity as v(-dt/2) itself
        for k in np.nonzero(free)[0]:
            st = O.bodies[int(k)].state
            st.vel = -0.5 * O.dt * O.forces.f(int(k)) / st.mass
            st.angVel = -0.5 * O.dt * O.forces.t(int(k)) / st.inertia[0]
    if S.phase == "settle":
        if O.iter > 0:
            S.disp[1] += O.dt * S.v[1]
            S.held = S.held + 1 if abs(S.prev_force[1] / A / SH["vertical_stress"] - 1) < SH["settle_tolerance"] else 0
            S.settle_steps += 1
        if S.held >= SH["settle_hold"] or S.settle_steps >= 50 * SH["settle_hold"] + 100000:
            S.settled = S.held >= SH["settle_hold"]
            S.H0 += S.disp[1]
            S.disp = [0.0, 0.0]
            S.phase = "shear"
            S.interval = Interval()
            start = Interval()
            S.rows.append(history_row(start))
            S.loop_start = time.time()
            S.loop_iter0 = O.iter
        else:
            apply_servo(0.0)
            S.prev_force = [fx, fy]
            return
    elif S.phase == "shear":
        # the step just done
        S.disp[0] += O.dt * S.v[0]
        S.disp[1] += O.dt * S.v[1]
        S.shear_steps += 1
        step = S.shear_steps
        strain = S.disp[0] / S.H0
        S.interval.add_platen(S.prev_force[1] / A, -S.prev_force[0] / A)
        if step % S.sample_every == 0:
            S.interval.add(measure())
        label = S.next_snapshot * SH["snapshot_every"]
        snapshot = strain >= label - 1e-12 and label <= FINAL + 1e-12
        if step % S.history_every == 0 or snapshot or strain >= FINAL:
            S.rows.append(history_row(S.interval))
            S.interval = Interval()
        if snapshot:
            S.next_snapshot += 1
        if strain >= FINAL:
            S.done = True
            S.phase = "done"
            O.pause()
            return
    if S.phase == "shear":
        full = SH["shear_rate"] * S.H0
        ramp_time = SH["ramp_strain"] / SH["shear_rate"]
        t = S.shear_steps * O.dt
        apply_servo(full * min(1.0, t / ramp_time) if ramp_time > 0 else full)
    S.prev_force = [fx, fy]


mover = TranslationEngine(ids=TOP, translationAxis=Vector3(1, 0, 0), velocity=0.0)
O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb()], avoidSelfInteractionMask=0b1000),
    InteractionLoop([Ig2_Sphere_Sphere_ScGeom()],
                    [Ip2_FrictMat_FrictMat_MindlinPhys(betan=MatchMaker(matches=((ymat, ymat, BETAN),)),
                                                       betas=MatchMaker(matches=((ymat, ymat, BETAS),)))],
                    [Law2_ScGeom_MindlinPhys_Mindlin()]),
    PyRunner(command="driver()", iterPeriod=1, initRun=True),
    mover,
    NewtonIntegrator(damping=0.0, gravity=(0, 0, 0)),
]
O.dt = RUNS["dt"]
O.timingEnabled = CFG["timing"]
O.run()
O.wait()
loop_s = time.time() - S.loop_start if S.loop_start else 0.0
steps_run = O.iter - S.loop_iter0

os.makedirs(CFG["out"], exist_ok=True)
hist_path = os.path.join(CFG["out"], "history.csv")
with open(hist_path, "w") as f:
    f.write(f"# vertical_stress: {SH['vertical_stress']:f}\n# shear_rate: {SH['shear_rate']:f}\n")
    f.write(",".join(common.HISTORY_COLUMNS) + "\n")
    for row in S.rows:
        f.write(row + "\n")
hist = common.read_history(hist_path)
summary = {
    "code": "yade 2023.02a",
    "run": os.path.abspath(CFG["run"]),
    "grains": N,
    "free_grains": n_free,
    "platen_grains": {"bottom": int(np.sum(kind == 1)), "top": int(np.sum(kind == 2))},
    "dt": O.dt,
    "shear_rate": SH["shear_rate"],
    "initial_height": S.H0,
    "final_strain": S.disp[0] / S.H0,
    "settled": S.settled,
    "settle_steps": S.settle_steps,
    "shear_steps": S.shear_steps,
    "steps": O.iter,
    "strength": common.strength(hist, FINAL, SH["vertical_stress"]),
    "wall_s": time.time() - T_START,
    "shear_loop_s": loop_s,
    "seconds_per_step": loop_s / steps_run if steps_run else 0.0,
    "particle_steps_per_s": N * steps_run / loop_s if loop_s > 0 else 0.0,
    "tangential": "mindlin",
    "shearperm_tangential": RUNS.get("tangential"),
    "damping": {"beta": beta, "betan": BETAN, "betas": BETAS, "mapping": common.DAMPING_NOTE},
}
if CFG["timing"]:
    summary["engine_seconds"] = {type(e).__name__: e.execTime * 1e-9 for e in O.engines}
common.write_json(os.path.join(CFG["out"], "summary.json"), summary)
print("YADE_RESULT " + json.dumps({k: summary[k] for k in ("shear_steps", "wall_s", "strength")}))
