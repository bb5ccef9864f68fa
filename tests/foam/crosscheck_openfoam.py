"""OpenFOAM (simpleFoam, `shearperm foam`) against the analytic square duct and against the LBM
(`shearperm perm --bc pressure --collision trt`) on the same images. Run by ctest with the shearperm
binary as argument (label crosscheck).
- Square duct of side L (all-pore image: the four sides are the no-slip walls), L = 8 and 16 cells:
  k above the analytic 0.0351443 L² by an error that falls as the square of the cell size (ratio 3-5)
  and is under 2% at 16.
- LBM vs OpenFOAM within 5% on the 16-cell duct, a sphere (diameter 14 voxels) in a 20³ cell with
  no-slip sides, and a DEM-like 2 mm cell at 0.05 mm (40³ voxels, the paper's PSD). The two
  discretizations differ where a throat is a voxel or two wide: the lattice also passes flow across
  voxel edges (D3Q19 diagonal links), the finite-volume mesh only across faces; half-way bounce-back
  and the face walls put the no-slip surface at the same place.
Exits 77 (ctest: skipped) when OpenFOAM is not installed."""
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

BASHRC = os.environ.get("SHEARPERM_OPENFOAM_BASHRC", "/usr/share/openfoam/etc/bashrc")
if not os.path.exists(BASHRC):
    print(f"OpenFOAM not found (no {BASHRC}): skipping the OpenFOAM cross-check (scripts/install-deps.sh installs it)")
    sys.exit(77)
binary = sys.argv[1]
work = tempfile.mkdtemp(prefix="shearperm-foam-")
failures = []


def write_image(name, solid, dx):
    """solid: numpy array indexed [z, y, x], 1 = solid."""
    raw = os.path.join(work, name + ".raw")
    (solid.astype(np.uint8) * 255).tofile(raw)
    nz, ny, nx = solid.shape
    path = os.path.join(work, name + ".mhd")
    with open(path, "w") as f:
        f.write(f"ObjectType = Image\nNDims = 3\nDimSize = {nx} {ny} {nz}\nElementSpacing = {dx} {dx} {dx}\n"
                f"Offset = {dx / 2} {dx / 2} {dx / 2}\nElementType = MET_UCHAR\nElementDataFile = {name}.raw\n")
    return path


def run(*args):
    res = subprocess.run([binary, *args], capture_output=True, text=True, timeout=900)
    if res.returncode != 0:
        raise SystemExit(f"{' '.join(args)} failed: {res.stderr}")
    return json.loads(res.stdout)


def foam(img):
    return run("foam", img, "--axis", "x", "-o", img.replace(".mhd", "_case"))


def lbm(img):
    return run("perm", img, "--axis", "x", "--bc", "pressure", "--collision", "trt", "--tau", "1.0", "--tol", "1e-8", "--quiet")


dx = 1e-4
errors = {}
for L in (8, 16):
    img = write_image(f"duct{L}", np.zeros((L, L, 4), bool), dx)
    exact = 0.0351443 * (L * dx) ** 2
    k = foam(img)["k"]
    errors[L] = k / exact - 1
    print(f"duct L = {L}: OpenFOAM k = {k:.6e}, analytic {exact:.6e}, error {errors[L]:+.3%}")
ratio = errors[8] / errors[16]
print(f"duct error ratio 8 -> 16 cells: {ratio:.2f} (second order: 4)")
if not (3 < ratio < 5) or not (0 < errors[16] < 0.02):
    failures.append(f"duct: errors {errors}, ratio {ratio:.2f}")

# a sphere in a box with no-slip sides
n = 20
z, y, x = np.mgrid[0:n, 0:n, 0:n] + 0.5
sphere = (x - n / 2) ** 2 + (y - n / 2) ** 2 + (z - n / 2) ** 2 <= 7.0 ** 2
cases = {"duct16": os.path.join(work, "duct16.mhd"), "sphere in a box": write_image("sphere", sphere, dx)}
# a DEM-like cell: the paper's PSD, 2 mm periodic packing, 0.05 mm voxels
pack = os.path.join(work, "pack.csv")
run("sample-packing", "--cell", "0,0,0,2e-3,2e-3,2e-3", "--porosity", "0.36", "--seed", "3", "-o", pack)
cases["DEM-like cell"] = os.path.join(work, "cell.mhd")
run("voxelize", pack, "--voxel", "5e-5", "--method", "raster", "-o", cases["DEM-like cell"])
for name, img in cases.items():
    a, b = lbm(img), foam(img)
    diff = a["k"] / b["k"] - 1
    print(f"{name}: LBM k = {a['k']:.6e} ({a['fluid_nodes']} nodes), OpenFOAM k = {b['k']:.6e} ({b['cells']} cells,"
          f" {b['iterations']} iterations), LBM/OpenFOAM - 1 = {diff:+.2%}")
    if not b["converged"] or abs(diff) > 0.05:
        failures.append(f"{name}: LBM and OpenFOAM differ by {diff:+.2%} (converged: {b['converged']})")
    # the mesh drops the pore voxels that only a voxel edge joins to the rest (the README's
    # `lbm_nodes − cells`): none in the duct and the box, a few per thousand in the DEM-like cell
    edge_only = (b["lbm_nodes"] - b["cells"]) / b["lbm_nodes"]
    print(f"{name}: lbm_nodes - cells = {b['lbm_nodes'] - b['cells']} ({edge_only:.3%} of the LBM's nodes)")
    if name != "DEM-like cell" and b["lbm_nodes"] != b["cells"]:
        failures.append(f"{name}: {b['lbm_nodes'] - b['cells']} edge-only voxels where there are none")
    if name == "DEM-like cell" and not 0.0015 <= edge_only < 0.0025:
        failures.append(f"{name}: lbm_nodes - cells is {edge_only:.3%} of the nodes, not the README's 0.2%")

# what goes wrong is one line: no OpenFOAM, nothing to simulate
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "cli"))
from cli_checks import one_line_failure  # noqa: E402

res = subprocess.run([binary, "foam", cases["duct16"], "-o", os.path.join(work, "nofoam")], capture_output=True, text=True,
                     env=dict(os.environ, SHEARPERM_OPENFOAM_BASHRC="/nonexistent/bashrc"))
failures += one_line_failure("OpenFOAM missing", res, "OpenFOAM not found", code=1)  # the environment, not the input
blocked = np.zeros((8, 8, 6), bool)
blocked[:, :, 3] = True
res = run("foam", write_image("blocked", blocked, dx), "--axis", "x", "-o", os.path.join(work, "blocked_case"))
if res["percolating"] or res["k"] != 0:
    failures.append(f"a blocked image gave {res}")
res = subprocess.run([binary, "foam", write_image("solid", np.ones((4, 4, 4), bool), dx), "-o", os.path.join(work, "s")],
                     capture_output=True, text=True)
failures += one_line_failure("all solid", res, "all solid")

if failures:
    print("\n".join(failures))
    sys.exit(1)
print("OpenFOAM matches the analytic duct (second order) and the LBM within 5%")
