#!/usr/bin/python3
"""Euler numbers of `shearperm morph` equal scikit-image's skimage.measure.euler_number (Debian
python3-skimage; connectivity 1 = 6-connectivity, 3 = 26-connectivity; it pads with background as we
do) exactly, on images written by `shearperm voxelize`. Also checks porosity and the percolating
porosity against skimage.measure.label. Must run with Debian's /usr/bin/python3; exits 77 (ctest:
skipped) when scikit-image is not installed."""
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

try:
    from skimage.measure import euler_number, label
except ImportError as e:
    print(f"scikit-image not importable ({e}): skipping (scripts/install-deps.sh installs python3-skimage)")
    sys.exit(77)

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, os.pardir, "scripts"))
from metaimage import read_pore_mask  # noqa: E402

binary = sys.argv[1]
work = tempfile.mkdtemp(prefix="shearperm-skimage-")


def sh(*args):
    res = subprocess.run([binary, *args], capture_output=True, text=True, timeout=120)
    if res.returncode != 0:
        sys.exit(f"{args}: {res.stderr}")
    return json.loads(res.stdout)


cases = []
for seed, porosity in ((1, 0.37), (2, 0.45), (3, 0.6)):
    csv = os.path.join(work, f"p{seed}.csv")
    sh("sample-packing", "--cell", "0,0,0,2e-3,2e-3,2e-3", "--porosity", str(porosity), "--seed", str(seed), "-o", csv)
    for dx in ("1e-4", "5e-5"):
        cases.append((csv, dx))

# white noise at three pore fractions: every one of the 256 configurations occurs
rng = np.random.default_rng(5)
for p in (0.3, 0.5, 0.7):
    mhd = os.path.join(work, f"noise{p}.mhd")
    (np.where(rng.random((23, 19, 17)) < p, 0, 255).astype(np.uint8)).tofile(mhd.replace(".mhd", ".raw"))
    with open(mhd, "w") as f:
        f.write("ObjectType = Image\nNDims = 3\nDimSize = 17 19 23\nElementSpacing = 1e-5 1e-5 1e-5\n"
                f"ElementType = MET_UCHAR\nElementDataFile = {os.path.basename(mhd).replace('.mhd', '.raw')}\n")
    cases.append((None, mhd))

failures = 0
for csv, dx in cases:
    if csv is None:
        mhd = dx
    else:
        mhd = os.path.join(work, f"{os.path.basename(csv)}-{dx}.mhd")
        sh("voxelize", csv, "--voxel", dx, "--method", "raster", "-o", mhd)
    ours = sh("morph", mhd)
    pore = read_pore_mask(mhd)
    e6, e26 = euler_number(pore, connectivity=1), euler_number(pore, connectivity=3)
    labels = label(pore, connectivity=1)
    perc = {}
    for axis, name in ((2, "x"), (1, "y"), (0, "z")):  # numpy axes are z, y, x
        lo = set(np.unique(np.take(labels, 0, axis=axis))) - {0}
        hi = set(np.unique(np.take(labels, -1, axis=axis))) - {0}
        both = list(lo & hi)
        perc[name] = np.isin(labels, both).sum() / labels.size if both else 0.0
    ok = (ours["euler_6"] == e6 and ours["euler_26"] == e26 and abs(ours["porosity"] - pore.mean()) < 1e-12
          and all(abs(ours[f"percolating_porosity_{a}"] - perc[a]) < 1e-12 for a in "xyz")
          and ours["pore_clusters"] == labels.max())
    print(f"{os.path.basename(mhd)}: euler_6 {ours['euler_6']} vs {e6}, euler_26 {ours['euler_26']} vs {e26}, "
          f"clusters {ours['pore_clusters']} vs {labels.max()} {'ok' if ok else 'MISMATCH'}")
    failures += not ok
print(f"{len(cases) - failures} passed, {failures} failed")
sys.exit(1 if failures else 0)
