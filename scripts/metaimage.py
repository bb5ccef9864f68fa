"""Reads shearperm's MetaImage files (.mhd header + .raw uint8, x fastest) for the Python helpers."""
import os

import numpy as np


def read_pore_mask(mhd):
    """Boolean array indexed [z, y, x], True where the voxel is pore (value 0)."""
    header = dict(l.split(" = ", 1) for l in open(mhd).read().splitlines() if " = " in l)
    nx, ny, nz = map(int, header["DimSize"].split())
    data = np.fromfile(os.path.join(os.path.dirname(mhd), header["ElementDataFile"]), dtype=np.uint8)
    return data.reshape(nz, ny, nx) == 0
