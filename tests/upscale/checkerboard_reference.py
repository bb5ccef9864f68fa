"""Independent reference for DarcyFem.CheckerboardConvergesToTheGeometricMean (tests/upscale/test_darcy_fem.cpp):
a numpy/scipy bilinear (Q1) finite-element solve of the 4 x 4 checkerboard, written from the equations,
not from src/upscale.

Problem (as the C++ test sets it): unit cells of 4 mm, 4 x 4 in the plane, k1 = 1e-12 m^2 where i + j is
even, k2 = 1e-11 m^2 where it is odd; -div(k grad p) = 0, p = 1 at x = 0, p = 0 at x = 16 mm, no flow
through y = 0 and y = 16 mm. The C++ field is 3-D with one cell and one element through z and no flow
through the z faces: its Q1 solution does not depend on z, and the trilinear element matrix applied to
z-constant nodal values is the bilinear one times the thickness, so the 2-D bilinear solve below is the
same discrete problem and k_eff = Q L / (A dp) agrees to the solvers' tolerance.

Discretization (e.g. Hughes 2000, "The Finite Element Method", ch. 3): square elements of side h = 4 mm / r,
bilinear shape functions N_a(xi, eta) = (1 +- xi)(1 +- eta)/4, element matrix K_ab = k int grad N_a . grad N_b
by 2 x 2 Gauss quadrature (exact for these integrands), Dirichlet nodes eliminated, the inlet flux Q taken
as the reaction sum_inlet (K p)_i of the full assembled system (the discretely conservative flux, Hughes,
Engel, Mazzei & Larson 2000). Per unit thickness and for dp = 1, mu = 1, L = W: k_eff = Q.

The exact k_eff is sqrt(k1 k2) (Keller 1964, J. Math. Phys. 5:548; Dykhne 1971). The script prints, at
4, 8, 16, 32 and 64 elements per cell edge, k_fem / sqrt(k1 k2) - 1 to eleven significant digits and the
observed order log2(e_h / e_{h/2}).

Usage: /usr/bin/python3 tests/upscale/checkerboard_reference.py [SHEARPERM_BINARY]
With the binary (as ctest runs it, test upscale.checkerboard_reference), it also runs
`shearperm upscale FIELD --axis x --refine r,r,1` on the same field at each level and fails unless the
two agree to 1e-10 relative (measured: -6.7e-15 at 4 to -3.8e-12 at 32, -2.3e-11 at 64, where `upscale` solves by
CG + incomplete Cholesky to a relative residual of 1e-10), and unless the reference itself converges towards
sqrt(k1 k2) at an order in [0.7, 0.9] (measured 0.79-0.82)."""
import json
import math
import os
import subprocess
import sys
import tempfile

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

CELLS = 4
CELL = 4e-3
K1, K2 = 1e-12, 1e-11
LEVELS = (4, 8, 16, 32, 64)


def element_matrix():
    """int_{[-1,1]^2} grad N_a . grad N_b (the physical element is a square: the factor (2/h)^2 of the
    gradients and (h/2)^2 of the area cancel in 2-D, so the matrix does not depend on h)."""
    corners = [(-1, -1), (1, -1), (1, 1), (-1, 1)]  # counter-clockwise, node a at (xi_a, eta_a)
    g = 1 / math.sqrt(3)
    ke = np.zeros((4, 4))
    for xi in (-g, g):
        for eta in (-g, g):
            grad = np.array([[xa * (1 + eta * ea) / 4, ea * (1 + xi * xa) / 4] for xa, ea in corners])
            ke += grad @ grad.T  # Gauss weights are 1
    return ke


def k_eff(r):
    m = CELLS * r                      # elements per side
    nodes = (m + 1) * (m + 1)
    node = lambda i, j: i + (m + 1) * j  # noqa: E731 - i along x (the flow), j along y
    ke = element_matrix()
    rows, cols, vals = [], [], []
    for j in range(m):
        for i in range(m):
            ci, cj = i // r, j // r
            k = K2 if (ci + cj) % 2 else K1
            conn = [node(i, j), node(i + 1, j), node(i + 1, j + 1), node(i, j + 1)]
            for a in range(4):
                for b in range(4):
                    rows.append(conn[a]), cols.append(conn[b]), vals.append(k * ke[a, b])
    A = sp.csr_matrix((vals, (rows, cols)), shape=(nodes, nodes))
    i_of = np.arange(nodes) % (m + 1)
    inlet, outlet = i_of == 0, i_of == m
    free = ~(inlet | outlet)
    p = np.zeros(nodes)
    p[inlet] = 1.0
    p[free] = spla.spsolve(A[free][:, free].tocsc(), -A[free][:, inlet] @ p[inlet])
    reaction = A @ p
    q_in, q_out = reaction[inlet].sum(), reaction[outlet].sum()
    assert abs(q_in + q_out) <= 1e-9 * abs(q_in), (q_in, q_out)
    return q_in  # k_eff = Q L / (W dp) with L = W, dp = 1, per unit thickness


def shearperm_k(binary, work, r):
    field = os.path.join(work, "checkerboard.json")
    k = [K2 if (i + j) % 2 else K1 for j in range(CELLS) for i in range(CELLS)]  # x fastest
    with open(field, "w") as f:
        json.dump({"cells": [CELLS, CELLS, 1], "cell_size": [CELL] * 3, "k": k}, f)
    res = subprocess.run([binary, "upscale", field, "--axis", "x", "--refine", f"{r},{r},1"], capture_output=True, text=True, timeout=300)
    if res.returncode != 0:
        raise SystemExit(f"shearperm upscale --refine {r},{r},1 failed (exit {res.returncode}): {res.stderr.strip()}")
    return float(json.loads(res.stdout)["k_fem"])


def main():
    binary = sys.argv[1] if len(sys.argv) > 1 else None
    exact = math.sqrt(K1 * K2)
    failures = []
    work = tempfile.mkdtemp(prefix="shearperm-checkerboard-")
    errors = []
    print("refine  k_ref/sqrt(k1 k2) - 1   order" + ("   k_shearperm/k_ref - 1" if binary else ""))
    for r in LEVELS:
        k = k_eff(r)
        e = k / exact - 1
        order = f"{math.log2(errors[-1] / e):.3f}" if errors else "     "
        errors.append(e)
        line = f"{r:6d}  {e:+.10e}   {order}"
        if binary:
            d = shearperm_k(binary, work, r) / k - 1
            line += f"   {d:+.1e}"
            if not abs(d) < 1e-10:
                failures.append(f"refine {r}: shearperm upscale differs from the reference by {d:+.2e} (tolerance 1e-10)")
        print(line)
    orders = [math.log2(a / b) for a, b in zip(errors, errors[1:])]
    if not all(e > 0 for e in errors) or not all(0.7 <= o <= 0.9 for o in orders):
        failures.append(f"the reference does not converge to sqrt(k1 k2) from above at order 0.7-0.9: errors {errors}, orders {orders}")
    if failures:
        print("\n".join(failures))
        sys.exit(1)


if __name__ == "__main__":
    main()
