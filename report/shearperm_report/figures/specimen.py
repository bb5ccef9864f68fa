"""The whole specimen, solved directly (specimen.json, specimen_speed_y.csv, specimen_speed_x.csv): the speed on
the x-y mid-plane of the two direct solves, and each direct k beside the FEM of the cell grid, its means and the
layer models. Beyond the paper, which upscales 4 mm cells and never solves the specimen itself."""
import matplotlib
import numpy as np

from ..common import DARCY, NotRun, num
from ..style import new_fig

SECTION, NUMBER, FILE, TITLE = "Permeability", None, "specimen.png", "The whole specimen against its upscaling"

MODELS = [  # (specimen.json row key, label, colour)
    ("k_fem", "FEM of the cell grid", "black"),
    ("k_arithmetic", "arithmetic mean", "tab:blue"),
    ("k_geometric", "geometric mean", "tab:green"),
    ("k_harmonic", "harmonic mean", "tab:orange"),
    ("k_layers_kc", "layers, Kozeny-Carman", "tab:purple"),
    ("k_rows", "cell rows", "tab:brown"),
]


def read_plane(path):
    meta, rows = {}, []
    for line in path.read_text(encoding="utf-8").splitlines():
        if line.startswith("#"):
            key, _, value = line[1:].partition(":")
            meta[key.strip()] = value.strip()
        elif line.strip():
            rows.append([float(v) for v in line.split(",")])
    return meta, np.array(rows)


def draw(c):
    spec = c.specimen
    if not isinstance(spec, dict):
        raise NotRun(f"{c.source('specimen.json')} is missing or unreadable")
    if not spec.get("on"):
        raise NotRun("the specimen stage is off ([campaign] specimen = false)")
    rows = {r.get("axis"): r for r in spec.get("rows", []) if isinstance(r, dict)}
    planes = {a: c.out / f"specimen_speed_{a}.csv" for a in ("y", "x")}
    axes = [a for a in ("y", "x") if a in rows and planes[a].is_file()]
    if not axes:
        raise NotRun("specimen.json has no direct solve with its mid-plane file")
    fig, ax = new_fig(1, len(axes) + 1, 4.2 * len(axes) + 5.2, 5.6, gridspec_kw={"width_ratios": [1] * len(axes) + [1.3]})
    for j, axis in enumerate(axes):
        meta, speed = read_plane(planes[axis])
        dx, (x0, y0) = float(meta["dx"]), (float(v) for v in meta["origin"].split())
        ny, nx = speed.shape
        mean = speed[speed > 0].mean() if (speed > 0).any() else 1.0
        cmap = matplotlib.colormaps["viridis"].with_extremes(bad="0.55")  # grey: solid, or pores without flow
        im = ax[0][j].imshow(np.ma.masked_equal(speed, 0.0) / mean, origin="lower", cmap=cmap, vmin=0, vmax=4,
                             extent=[1e3 * x0, 1e3 * (x0 + nx * dx), 1e3 * y0, 1e3 * (y0 + ny * dx)])
        cells = spec.get("cells", [0, 0, 0])
        for i in range(1, int(cells[0])):  # the grid of cells the FEM upscales, as the stage cuts it (whole voxels)
            ax[0][j].axvline(1e3 * (x0 + (nx * i // int(cells[0])) * dx), color="white", lw=0.6, alpha=0.8)
        for i in range(1, int(cells[1])):
            ax[0][j].axhline(1e3 * (y0 + (ny * i // int(cells[1])) * dx), color="white", lw=0.6, alpha=0.8)
        k = num(rows[axis].get("k_direct"))
        ax[0][j].set_title(f"flow along {axis}: k = {k / DARCY:,.0f} darcy" if k else f"flow along {axis}", fontsize=9)
        ax[0][j].set_xlabel("x (mm)")
        ax[0][j].set_ylabel("y (mm, platen to platen)")
        fig.colorbar(im, ax=ax[0][j], shrink=0.8, label="|u| / mean |u| in the pores")
    b = ax[0][len(axes)]
    width = 0.8 / len(axes)
    for j, axis in enumerate(axes):
        r, kd = rows[axis], num(rows[axis].get("k_direct"))
        ratios = [num(r.get(key)) / kd if kd and num(r.get(key)) is not None else np.nan for key, _, _ in MODELS]
        b.bar(np.arange(len(MODELS)) + (j - (len(axes) - 1) / 2) * width, ratios, width, label=f"k_{axis}",
              color=[colour for _, _, colour in MODELS], alpha=1.0 if j == 0 else 0.5, edgecolor="black")
    b.axhline(1.0, color="red", lw=1.2, label="direct LBM of the specimen")
    b.set_xticks(np.arange(len(MODELS)), [label for _, label, _ in MODELS], rotation=35, ha="right", fontsize=8)
    b.set_ylabel("k / k_direct (–)")
    b.set_title("the paper's method and the layer models\n(solid: k_y across the band; pale: k_x along it)", fontsize=9)
    lo = np.nanmin([num(rows[a].get(key)) / num(rows[a]["k_direct"]) for a in axes for key, _, _ in MODELS if num(rows[a].get(key))])
    b.set_ylim(min(0.8, lo - 0.03), 1.05)
    b.grid(alpha=0.3, axis="y")
    text = "; ".join(f"k_{a}: FEM {num(rows[a]['k_fem']) / num(rows[a]['k_direct']):.3f}, harmonic "
                     f"{num(rows[a]['k_harmonic']) / num(rows[a]['k_direct']):.3f}, arithmetic "
                     f"{num(rows[a]['k_arithmetic']) / num(rows[a]['k_direct']):.3f} of the direct k" for a in axes)
    cells = spec.get("cells", [])
    return fig, ("The whole specimen between the platens at the last strain "
                 f"({100 * num(spec.get('strain') or 0):.0f}%), voxel {1e3 * num(spec.get('voxel') or 0):.2f} mm, τ {spec.get('tau')}, solved directly "
                 "(specimen.json): the speed on the x-y mid-plane of the solve across the band (pressure faces at the platens, x and z wrapping) "
                 "and along it (a body force, z wrapping, the platens walls), over its mean in the pores (grey: solid, or pores without flow; "
                 "white lines: the grid of cells); right, what the paper's method makes "
                 f"of the same box: the FEM of the grid of {'×'.join(str(n) for n in cells)} cells, each solved as the campaign solves its cells, "
                 "their three means and the layer models (Kozeny-Carman through slabs one D50 thick, k0 fitted to the grid's cells, in series "
                 f"across, in parallel along; and the cell rows' mean k), each over the direct k. {text}.")
