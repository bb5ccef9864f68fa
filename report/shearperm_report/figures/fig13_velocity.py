"""Fig. 13: LBM velocity magnitude on the middle z-slice of the fields/*.vti velocity fields."""
import re

import matplotlib.pyplot as plt
import numpy as np

from ..common import NotRun, num
from ..style import new_fig
from ..vti import read_vti

SECTION, NUMBER, FILE, TITLE = "Unit cells", 13, "fig13_velocity.png", "Velocity field"


def draw(c):
    if not c.fields:
        raise NotRun(f"no OUT/fields/*.vti velocity fields: {c.source('fields/*.vti')} writes them, for its percolating "
                     "cells at its last strain")
    files = c.fields[:4]
    fig, ax = new_fig(1, len(files), 4.8 * len(files), 4.8)
    names, images = [], []
    for a, path in zip(ax[0], files):
        who = field_name(c, path)
        images.append(draw_velocity_slice(a, path, who))
        names.append(f"{path.name}: {who}")
    top = max((float(im.get_array().max()) for im in images if im.get_array().count()), default=1.0)
    for im in images:
        im.set_clim(0.0, top)
    fig.colorbar(images[0], ax=list(ax[0]), shrink=0.85, label="|u| μ/|∇p| (m²), one scale for all panels")
    more = f" (the first 4 of {len(c.fields)} files)" if len(c.fields) > 4 else ""
    return fig, (f"LBM velocity magnitude on the middle z-slice of the velocity fields in OUT/fields/{more}: "
                 f"{'; '.join(names)}. Velocity per unit driving gradient, |u| μ/|∇p| (m²), on the cell's own "
                 "x–y coordinates, one colour scale; grey: solid. The paper's Fig. 13 shows such slices without values to draw.")


def field_name(c, path):
    """'cell 1 (shear band), γ = 4%, flow along y' from a field's name cCC_sSTRAIN_AXIS (the perm job key)."""
    m = re.fullmatch(r"c(\d+)_s([0-9.]+)_(\w+)", path.stem)
    if not m:
        return path.stem
    cell, strain, axis = int(m.group(1)), float(m.group(2)), m.group(3)
    zone = next((r.get("zone") for r in c.cells.rows if num(r.get("cell")) == cell), None)
    cells = c.cells_json.get("cells") if isinstance(c.cells_json, dict) else None
    for e in cells if isinstance(cells, list) else []:
        if isinstance(e, dict) and num(e.get("id")) == cell and isinstance(e.get("zone"), str):
            zone = e["zone"]
    return f"cell {cell} ({zone or 'zone unknown'}), γ = {100 * strain:g}%, flow along {axis}"


def draw_velocity_slice(ax, path, title):
    cells, spacing, origin, arrays = read_vti(path)
    vel = arrays.get("velocity")
    if vel is None:
        vel = next((v for v in arrays.values() if v.shape[-1] == 3), None)
    if vel is None:
        raise NotRun(f"{path.name} holds no 3-component array")
    k = vel.shape[0] // 2
    mag = np.sqrt((vel[k].astype(float) ** 2).sum(axis=-1))
    fluid = arrays["fluid"][k, :, :, 0] > 0 if "fluid" in arrays else mag > 0
    img = np.ma.masked_where(~fluid, mag)
    ny, nx = mag.shape
    extent = [origin[0] * 1e3, (origin[0] + nx * spacing[0]) * 1e3, origin[1] * 1e3, (origin[1] + ny * spacing[1]) * 1e3]
    cmap = plt.get_cmap("magma").copy()
    cmap.set_bad("0.75")
    im = ax.imshow(img, origin="lower", extent=extent, cmap=cmap, interpolation="nearest")
    z = (origin[2] + (k + 0.5) * spacing[2]) * 1e3
    ax.set_title(f"{title}\nmiddle slice {k + 1} of {vel.shape[0]}, z = {z:.2f} mm", fontsize=9)
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    return im
