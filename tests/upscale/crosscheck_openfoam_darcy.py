"""OpenFOAM Darcy flow (simpleFoam + explicitPorositySource/DarcyForchheimer) against `shearperm upscale`
(Q1 finite elements) on the same fields of unit cells. Run by ctest with the shearperm binary as argument
(label crosscheck); exits 77 (skipped) without OpenFOAM. `--foam-only` in place of the binary runs the
OpenFOAM checks alone. SHEARPERM_OPENFOAM_BASHRC names another bashrc, as for `shearperm foam`.

The fields: 3 x 3 x 1 unit cells of 4 mm (box 12 x 12 x 4 mm), scalar k, p = 1 / 0 on the two faces normal
to the axis, no flow through the other four; k = Q L / (A dp). Each case is checked against a reference that
does not involve the FEM. Where that reference is exact for both discretisations (the first three cases)
k_foam / k_fem - 1 must lie within its tolerance, either sign (measured -2e-11, -1.3e-5, -4.5e-5: OpenFOAM's
solver tolerance); on the log-normal field it must be negative and above -2% (measured -0.54% along x and
-0.62% along y; docs/validation.md): the two-point flux converges from below, the conforming Q1 elements
from above (see below):
- homogeneous k = 1e-11 m^2: OpenFOAM gives k back (1e-4; measured 2e-11): case, units, flux read-back;
- layers, k of the column i only: harmonic mean along x, arithmetic mean along y (1e-4; measured 1e-5 and
  5e-5), exact in both discretisations; a transposed index (the field is x fastest) or a wrong face turns
  one into the other (4.8e-12 against 1.73e-11);
- log-normal k = 1e-11 exp(0.8 N(0,1)), numpy default_rng(4), k_max / k_min = 14, along x and y: against a
  numpy two-point-flux solve of the same mesh (2e-5; measured 5e-6).
Why 2%: finite volumes (cell-centred, harmonic-mean face permeabilities) and Q1 elements (nodal, k constant
per element) are different discretisations of the same continuum problem; they differ near the corners
where four unit cells meet, the conforming FEM from above (it minimises the dissipation), the two-point
flux from below. Measured during development with a numpy Q1 stand-in for `upscale` on this log-normal
field: k_fem / k_fv - 1 = +1.3%, +0.54%, +0.22%, +0.09% along x at 8, 16, 32, 64 elements per unit cell
(+0.62% along y at 16), falling ~2.4 times per halving. 2% is over three times the gap at the 16 used here
and far below a series/parallel mix-up or a wrong L / A.

The OpenFOAM case (v1912, Debian's openfoam): blockMesh with one hex block per unit cell, each its own
cellZone c<i + nx j>, 16 x 16 x 1 hexahedra per block (= --refine 16,16,1), z faces empty (2D), the side
walls slip; constant/fvOptions with one explicitPorositySource/DarcyForchheimer per zone, d = (1/k 1/k 1/k),
f = 0: simpleFoam solves nu d U = -grad p (p kinematic) plus two terms made negligible:
- Brinkman, nu lap U: its discrete weight against the Darcy term is 4 k / dx^2 = 6e-4 here (sqrt(k) =
  3e-6 m against dx = 0.25 mm). At k ~ 1e-9 (weight 0.06-0.26) it moved the layers-along-y k by 0.4%,
  hence k ~ 1e-11; the FEM result is linear in k, the scale is immaterial to it;
- convection: dp = 1 m^2/s^2 and nu = 1e-6 m^2/s give Re = U sqrt(k_max) / nu ~ 1e-2 (printed).
DarcyForchheimer puts tr(nu d) = 3 nu/k on the momentum diagonal and the rest, -2 nu/k U, in the explicit
source. The U relaxation factor 3 undoes that exactly (diagonal / 3, relaxation source -(2/3) diagonal U),
leaving 1/A(U) = k/nu and H ~ 0: the face flux is then the pressure laplacian's alone, with 1/A(U)
interpolated harmonically (`Gauss harmonic`), i.e. the two-point flux. With the usual factor 1 (or 0.9)
the converged flux carries 2/3 of linearly interpolated cell velocities (Rhie-Chow) and came out +0.7%
above the two-point flux on the log-normal field; `Gauss linear` (arithmetic face means) +1.9%.
Five cases of 2304 cells, 6 SIMPLE iterations each: ~4 s of OpenFOAM in all, on one core."""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np

BASHRC = os.environ.get("SHEARPERM_OPENFOAM_BASHRC", "/usr/share/openfoam/etc/bashrc")  # as shearperm foam
NU = 1e-6      # m^2/s, kinematic viscosity
DP = 1.0       # m^2/s^2, kinematic pressure drop inlet -> outlet
K0 = 1e-11     # m^2, the permeability scale
REFINE = 16    # hexahedra (FV) and elements (FEM) per unit cell in x and y, 1 in z
CELLS = (3, 3)
H = (4e-3, 4e-3, 4e-3)
HEADER = "FoamFile\n{{\n    version     2.0;\n    format      ascii;\n    class       {cls};\n    object      {obj};\n}}\n"


def foam_missing():
    if not os.path.exists(BASHRC):
        return f"OpenFOAM not found (no {BASHRC})"
    res = subprocess.run(["bash", "-c", f"source {BASHRC} >/dev/null 2>&1; simpleFoam -help"], capture_output=True, text=True)
    if res.returncode != 0:
        return f"OpenFOAM not usable (simpleFoam -help after sourcing {BASHRC} exited {res.returncode})"
    return None


def write(case, rel, cls, text):
    path = os.path.join(case, rel)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(HEADER.format(cls=cls, obj=os.path.basename(rel)) + text)


def block_mesh_dict(axis):
    """One hex block per unit cell, cellZone c<i + nx j>; inlet / outlet the faces normal to axis (at 0 / L),
    walls the other two in-plane faces, frontAndBack the z faces."""
    nx, ny = CELLS
    hx, hy, hz = H
    vid = lambda i, j, k: i + (nx + 1) * (j + (ny + 1) * k)  # noqa: E731
    verts = [f"    ({i * hx:.17g} {j * hy:.17g} {k * hz:.17g})" for k in (0, 1) for j in range(ny + 1) for i in range(nx + 1)]
    blocks, faces = [], {"xmin": [], "xmax": [], "ymin": [], "ymax": [], "z": []}
    for j in range(ny):
        for i in range(nx):
            v = [vid(i, j, 0), vid(i + 1, j, 0), vid(i + 1, j + 1, 0), vid(i, j + 1, 0),
                 vid(i, j, 1), vid(i + 1, j, 1), vid(i + 1, j + 1, 1), vid(i, j + 1, 1)]
            blocks.append(f"    hex ({' '.join(map(str, v))}) c{i + nx * j} ({REFINE} {REFINE} 1) simpleGrading (1 1 1)")
            face = lambda *n: "(" + " ".join(str(v[m]) for m in n) + ")"  # noqa: E731  (outward normals)
            if i == 0:
                faces["xmin"].append(face(0, 4, 7, 3))
            if i == nx - 1:
                faces["xmax"].append(face(1, 2, 6, 5))
            if j == 0:
                faces["ymin"].append(face(0, 1, 5, 4))
            if j == ny - 1:
                faces["ymax"].append(face(3, 7, 6, 2))
            faces["z"] += [face(0, 3, 2, 1), face(4, 5, 6, 7)]
    inlet, outlet, walls = {"x": ("xmin", "xmax", ("ymin", "ymax")), "y": ("ymin", "ymax", ("xmin", "xmax"))}[axis]

    def patch(name, kind, fs):
        listed = "".join(f"            {f}\n" for f in fs)
        return f"    {name}\n    {{\n        type {kind};\n        faces\n        (\n{listed}        );\n    }}\n"
    return ("convertToMeters 1;\nvertices\n(\n" + "\n".join(verts) + "\n);\nblocks\n(\n" + "\n".join(blocks) +
            "\n);\nedges ();\nboundary\n(\n" + patch("inlet", "patch", faces[inlet]) + patch("outlet", "patch", faces[outlet]) +
            patch("walls", "wall", faces[walls[0]] + faces[walls[1]]) + patch("frontAndBack", "empty", faces["z"]) +
            ");\nmergePatchPairs ();\n")


def fv_options(k):
    """One Darcy source per unit cell: d = 1/k (isotropic), f = 0 (no Forchheimer term)."""
    out = ""
    for n, kn in enumerate(k):
        d = f"{1.0 / kn:.17g}"
        out += f"""porosity_c{n}
{{
    type            explicitPorositySource;
    active          true;
    explicitPorositySourceCoeffs
    {{
        type            DarcyForchheimer;
        selectionMode   cellZone;
        cellZone        c{n};
        DarcyForchheimerCoeffs
        {{
            d   [0 -2 0 0 0 0 0] ({d} {d} {d});
            f   [0 -1 0 0 0 0 0] (0 0 0);
            coordinateSystem
            {{
                type    cartesian;
                origin  (0 0 0);
                rotation {{ type axes; e1 (1 0 0); e2 (0 1 0); }}
            }}
        }}
    }}
}}
"""
    return out


CONTROL = """application     simpleFoam;
startFrom       startTime;
startTime       0;
stopAt          endTime;
endTime         500;
deltaT          1;
writeControl    timeStep;
writeInterval   500;
writeFormat     ascii;
writePrecision  17;
timeFormat      general;
runTimeModifiable false;
functions
{
    inletFlux
    {
        type            surfaceFieldValue;
        libs            ("libfieldFunctionObjects.so");
        writeControl    timeStep;
        writeInterval   1;
        log             false;
        writeFields     false;
        regionType      patch;
        name            inlet;
        operation       sum;
        fields          (phi);
    }
    outletFlux
    {
        $inletFlux;
        name            outlet;
    }
}
"""
# The pressure laplacian's coefficient is 1/A(U) = k/nu per cell: harmonic interpolation gives the two-point
# flux face permeability 2 k_P k_N / (k_P + k_N); at the inlet and outlet the boundary cell's own k over
# half a cell. Upwind convection: U k / (nu dx) ~ 3e-5 of the Darcy diagonal here.
SCHEMES = """ddtSchemes      { default steadyState; }
gradSchemes     { default Gauss linear; }
divSchemes
{
    default         none;
    div(phi,U)      bounded Gauss upwind;
    div((nuEff*dev2(T(grad(U))))) Gauss linear;
}
laplacianSchemes { default Gauss harmonic corrected; }
interpolationSchemes { default linear; }
snGradSchemes   { default corrected; }
"""
# U factor 3 = tr(d) / d: undoes DarcyForchheimer's split of nu d U into 3 nu/k implicit and -2 nu/k U explicit
# (see the docstring); stable while the Brinkman and convective terms are small against nu/k, as here.
SOLUTION = """solvers
{
    p { solver GAMG; smoother GaussSeidel; tolerance 1e-16; relTol 0.01; }
    U { solver smoothSolver; smoother symGaussSeidel; tolerance 1e-16; relTol 0.01; maxIter 20; }
}
SIMPLE
{
    nNonOrthogonalCorrectors 0;
    consistent      no;
    residualControl { p 1e-10; }
}
relaxationFactors
{
    equations { U 3; }
    fields    { p 1; }
}
"""


def foam_k(work, name, k, axis):
    """Darcy permeability along axis ('x' or 'y') from simpleFoam; a dict with k and convergence data."""
    case = os.path.join(work, name)
    write(case, "system/blockMeshDict", "dictionary", block_mesh_dict(axis))
    write(case, "system/controlDict", "dictionary", CONTROL)
    write(case, "system/fvSchemes", "dictionary", SCHEMES)
    write(case, "system/fvSolution", "dictionary", SOLUTION)
    write(case, "constant/fvOptions", "dictionary", fv_options(k))
    write(case, "constant/transportProperties", "dictionary", f"transportModel  Newtonian;\nnu              {NU:g};\n")
    write(case, "constant/turbulenceProperties", "dictionary", "simulationType  laminar;\n")
    # kinematic pressure (p/rho), m^2/s^2
    write(case, "0/p", "volScalarField", f"""dimensions      [0 2 -2 0 0 0 0];
internalField   uniform 0;
boundaryField
{{
    inlet        {{ type fixedValue; value uniform {DP:g}; }}
    outlet       {{ type fixedValue; value uniform 0; }}
    walls        {{ type zeroGradient; }}
    frontAndBack {{ type empty; }}
}}
""")
    # slip walls: no flow through them and no friction, the Darcy term carries the physics
    write(case, "0/U", "volVectorField", """dimensions      [0 1 -1 0 0 0 0];
internalField   uniform (0 0 0);
boundaryField
{
    inlet        { type zeroGradient; }
    outlet       { type zeroGradient; }
    walls        { type slip; }
    frontAndBack { type empty; }
}
""")
    for tool in ("blockMesh", "simpleFoam"):
        res = subprocess.run(["bash", "-c", f"source {BASHRC} >/dev/null 2>&1; cd '{case}' && {tool} > log.{tool} 2>&1"],
                             capture_output=True, text=True, timeout=300)
        if res.returncode != 0:
            raise SystemExit(f"{name}: {tool} failed (exit {res.returncode}), see {case}/log.{tool}")
    with open(os.path.join(case, "log.simpleFoam")) as f:
        log = f.read()
    zones = log.count(f"- selected {REFINE * REFINE} cell(s)")
    if 'Creating finite volume options from "constant/fvOptions"' not in log or zones != len(k):
        raise SystemExit(f"{name}: simpleFoam set up {zones} of {len(k)} porosity zones of {REFINE}x{REFINE} cells,"
                         f" see {case}/log.simpleFoam")
    flux = {}
    for side in ("inlet", "outlet"):
        with open(os.path.join(case, f"postProcessing/{side}Flux/0/surfaceFieldValue.dat")) as f:
            flux[side] = np.array([float(ln.split()[1]) for ln in f if ln.strip() and not ln.startswith("#")])
    q = flux["outlet"][-1]
    a = {"x": 0, "y": 1}[axis]
    length = CELLS[a] * H[a]
    area = CELLS[1 - a] * H[1 - a] * H[2]
    u = q / area
    return {"k": NU * q * length / (area * DP), "iterations": len(flux["outlet"]), "case": case,
            "converged": "SIMPLE solution converged" in log, "balance": (flux["inlet"][-1] + q) / q,
            "change": abs(q / flux["outlet"][-2] - 1), "Re": u * np.sqrt(max(k)) / NU}


def tpfa_k(k, axis):
    """Two-point-flux finite volumes with harmonic face means on the OpenFOAM mesh (numpy, dense)."""
    nx, ny = CELLS
    kc = np.repeat(np.repeat(np.asarray(k, float).reshape(ny, nx), REFINE, 0), REFINE, 1)  # [y, x]
    d = (H[0] / REFINE, H[1] / REFINE)
    if axis == "y":  # flow along the second index
        kc, d = kc.T, d[::-1]
    m1, m0 = kc.shape
    idx = np.arange(m0 * m1).reshape(m1, m0)
    a = np.zeros((m0 * m1, m0 * m1))
    b = np.zeros(m0 * m1)
    t0 = d[1] / d[0] * 2 * kc[:, 1:] * kc[:, :-1] / (kc[:, 1:] + kc[:, :-1])  # per unit depth, nu = 1
    t1 = d[0] / d[1] * 2 * kc[1:, :] * kc[:-1, :] / (kc[1:, :] + kc[:-1, :])
    for t, p, q in ((t0, idx[:, :-1], idx[:, 1:]), (t1, idx[:-1, :], idx[1:, :])):
        p, q, t = p.ravel(), q.ravel(), t.ravel()
        np.add.at(a, (p, p), t)
        np.add.at(a, (q, q), t)
        np.add.at(a, (p, q), -t)
        np.add.at(a, (q, p), -t)
    t_in, t_out = 2 * d[1] / d[0] * kc[:, 0], 2 * d[1] / d[0] * kc[:, -1]
    a[idx[:, 0], idx[:, 0]] += t_in
    b[idx[:, 0]] = t_in  # p = 1 at the inlet face, 0 at the outlet face
    a[idx[:, -1], idx[:, -1]] += t_out
    p = np.linalg.solve(a, b).reshape(m1, m0)
    return np.sum(t_out * p[:, -1]) * (m0 * d[0]) / (m1 * d[1])


def fem_k(binary, work, name, k, axis):
    field = os.path.join(work, name + ".json")
    with open(field, "w") as f:
        json.dump({"cells": [CELLS[0], CELLS[1], 1], "cell_size": list(H), "k": [float(v) for v in k]}, f)
    cmd = [binary, "upscale", field, "--axis", axis, "--refine", f"{REFINE},{REFINE},1"]
    what = f"shearperm upscale {name}.json --axis {axis}"
    try:
        res = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    except (OSError, subprocess.TimeoutExpired) as e:
        raise SystemExit(f"{what}: {e}")
    if res.returncode != 0:
        raise SystemExit(f"{what} failed (exit {res.returncode}): {res.stderr.strip()}")
    try:
        return float(json.loads(res.stdout)["k_fem"])
    except (ValueError, KeyError, TypeError) as e:
        raise SystemExit(f"{what}: no k_fem in its output ({type(e).__name__}: {e}): {res.stdout.strip()[:200]}")


# references under which the FV and the FEM are both exact (k_foam / k_fem - 1 within the tolerance, any sign)
EXACT = ("exact", "harmonic mean", "arithmetic mean")


def main():
    sys.stdout.reconfigure(line_buffering=True)  # in order with the one-line failures on stderr
    if len(sys.argv) != 2:
        raise SystemExit(f"usage: {sys.argv[0]} /path/to/shearperm | --foam-only")
    missing = foam_missing()
    if missing:
        print(f"{missing}: skipping the OpenFOAM Darcy cross-check")
        sys.exit(77)
    binary = None if sys.argv[1] == "--foam-only" else sys.argv[1]
    work = tempfile.mkdtemp(prefix="shearperm-darcy-")
    start = time.time()
    failures = []
    n = CELLS[0] * CELLS[1]
    layers = K0 * np.array([1.0, 4.0, 0.2] * CELLS[1])  # k of column i, x fastest
    lognormal = K0 * np.exp(0.8 * np.random.default_rng(4).standard_normal(n))
    cases = [  # name, field, axis, reference, what the reference is, its tolerance
        ("homogeneous", np.full(n, K0), "x", lambda k, ax: K0, "exact", 1e-4),
        ("layers_x", layers, "x", lambda k, ax: CELLS[0] / np.sum(1 / k[:CELLS[0]]), "harmonic mean", 1e-4),
        ("layers_y", layers, "y", lambda k, ax: np.mean(k[:CELLS[0]]), "arithmetic mean", 1e-4),
        ("lognormal_x", lognormal, "x", tpfa_k, "numpy two-point flux", 2e-5),
        ("lognormal_y", lognormal, "y", tpfa_k, "numpy two-point flux", 2e-5),
    ]
    print("log-normal field, m^2 (x fastest): " + " ".join(f"{v:.3e}" for v in lognormal))
    for name, k, axis, reference, what, tol in cases:
        r = foam_k(work, name, k, axis)
        ref = reference(k, axis)
        d_ref = r["k"] / ref - 1
        line = (f"{name}: k_foam = {r['k']:.6e} m^2 ({r['iterations']} SIMPLE iterations, Re {r['Re']:.0e}),"
                f" {what} {ref:.6e} ({d_ref:+.1e}, tolerance {tol:.0e})")
        if not r["converged"] or abs(r["balance"]) > 1e-6 or r["change"] > 1e-7:
            failures.append(f"{name}: simpleFoam not converged in {r['iterations']} iterations (inlet + outlet flux {r['balance']:+.1e}"
                            f" of the flux, last change {r['change']:.1e}), see {r['case']}")
        if not abs(d_ref) < tol:
            failures.append(f"{name}: k_foam = {r['k']:.6e} and the {what} {ref:.6e} differ by {d_ref:+.1e} (tolerance {tol:.0e})")
        if binary:
            k_fem = fem_k(binary, work, name, k, axis)
            diff = r["k"] / k_fem - 1
            line += f"; k_fem = {k_fem:.6e}, k_foam / k_fem - 1 = {diff:+.3%}"
            if what in EXACT:  # both discretizations reproduce the closed form: equal to its tolerance, either sign
                if not abs(diff) < tol:
                    failures.append(f"{name}: k_foam = {r['k']:.6e} and k_fem = {k_fem:.6e} differ by {diff:+.1e}"
                                    f" (both exact here: expected within {tol:.0e})")
            elif not -0.02 < diff < 0:  # the two-point flux below Q1, strictly (measured -0.54% and -0.62%)
                failures.append(f"{name}: k_foam = {r['k']:.6e} and k_fem = {k_fem:.6e} differ by {diff:+.3%}"
                                " (expected negative and above -2%: the two-point flux lies below Q1)")
        print(line)
    print(f"{time.time() - start:.1f} s")
    if failures:
        print("\n".join(failures) + f"\n(cases in {work})")
        sys.exit(1)
    shutil.rmtree(work, ignore_errors=True)
    if binary:
        print("OpenFOAM Darcy flow matches shearperm upscale within 2% (homogeneous, layers, log-normal along x and y)")
    else:
        print("--foam-only: OpenFOAM matches the references; shearperm upscale not run")


if __name__ == "__main__":
    main()
