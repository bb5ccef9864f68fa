#!/usr/bin/python3
"""Accuracy-versus-cost table and stability maps for the LBM (issue 3), through `shearperm perm`.

- accuracy_cost.csv: the embedded 4 mm DEM-like cell voxelized at 0.1, 0.05 and 0.025 mm; k, steps,
  wall time for TRT (pressure and periodic boundaries).
- stability_tau.csv: BGK and TRT over tau on the 0.1 mm image, twice: at a fixed gradient (the
  velocity grows as 1/ν: where runs fail) and at a gradient scaled with ν (the same Stokes velocity:
  how k itself depends on tau); k, converged, or the failure line.
- stability_gradient.csv: the driving gradient swept over five decades at tau = 1 (both collisions).
Usage: bench/lbm_maps.py BUILD_DIR OUT_DIR [PARTS]   (Debian's /usr/bin/python3); PARTS is a
comma list of accuracy,tau,gradient (default: all)."""
import csv
import json
import os
import subprocess
import sys

build, out = sys.argv[1], sys.argv[2]
parts = sys.argv[3].split(",") if len(sys.argv) > 3 else ["accuracy", "tau", "gradient"]
os.makedirs(out, exist_ok=True)
shearperm = os.path.join(build, "bin", "shearperm")
packing = os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "scenes", "example_packing.csv")


def run(*args):
    res = subprocess.run([shearperm, *args], capture_output=True, text=True)
    return (json.loads(res.stdout), "") if res.returncode == 0 else (None, res.stderr.strip())


images = {}
for dx in ("1e-4", "5e-5", "2.5e-5"):
    images[dx] = os.path.join(out, f"maps_cell_{dx}.mhd")
    if not os.path.exists(images[dx]):
        run("voxelize", packing, "--voxel", dx, "--method", "raster", "-o", images[dx])


def accuracy_cost():
    with open(os.path.join(out, "accuracy_cost.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["voxel_m", "bc", "k_m2", "k_dissipation_m2", "steps", "wall_s", "mflups", "converged"])
        for dx, img in images.items():
            for bc in ("pressure", "periodic"):
                r, err = run("perm", img, "--axis", "x", "--bc", bc, "--tau", "1.5", "--tol", "1e-6")
                w.writerow([dx, bc, r["k"], r["k_dissipation"], r["steps"], r["wall_s"], r["mflups"], r["converged"]] if r
                           else [dx, bc, "", "", "", "", "", err])
                f.flush()
                print(dx, bc, r["k"] if r else err, file=sys.stderr)


coarse = images["1e-4"]


def stability_tau():
    with open(os.path.join(out, "stability_tau.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["collision", "tau", "gradient_scaling", "gradient", "k_m2", "converged", "steps", "failure"])
        for scaling in ("fixed", "with_viscosity"):
            for collision in ("bgk", "trt"):
                for tau in ("0.505", "0.51", "0.55", "0.6", "0.8", "1.0", "1.5", "2.0", "3.0", "5.0", "10.0"):
                    g = 1e-5 if scaling == "fixed" else 1e-5 * (float(tau) - 0.5) / 0.5
                    r, err = run("perm", coarse, "--axis", "x", "--collision", collision, "--tau", tau, "--gradient", repr(g),
                                 "--max-steps", "60000")
                    w.writerow([collision, tau, scaling, g, r["k"], r["converged"], r["steps"], ""] if r
                               else [collision, tau, scaling, g, "", False, "", err])
                    f.flush()


def stability_gradient():
    with open(os.path.join(out, "stability_gradient.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["collision", "gradient", "k_m2", "max_mach", "reynolds", "converged", "failure"])
        for collision in ("bgk", "trt"):
            for g in ("1e-6", "1e-5", "1e-4", "1e-3", "3e-3", "1e-2", "3e-2"):
                r, err = run("perm", coarse, "--axis", "x", "--collision", collision, "--gradient", g, "--max-steps", "60000")
                w.writerow([collision, g, r["k"], r["max_mach"], r["reynolds"], r["converged"], ""] if r else [collision, g, "", "", "", False, err])
                f.flush()


for part, fn in (("accuracy", accuracy_cost), ("tau", stability_tau), ("gradient", stability_gradient)):
    if part in parts:
        fn()
print(f"written: {out}/ " + ", ".join(parts), file=sys.stderr)
