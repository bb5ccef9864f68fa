"""Fig. 12: morphology and LBM permeability of the unit cells per zone against strain (cells.csv)."""
import math

import numpy as np

from ..common import PAPER_LAST_STRAIN, ZONE_COLOR, num, skey
from ..data import axes_of, morph_rows, paper, paper_bounds_text, paper_range, strains_of
from ..style import draw_zone_stats, new_fig, paper_point, strain_axis, unique_legend, zone_stats, zone_step

SECTION, NUMBER, FILE, TITLE = "Unit cells", 12, "fig12_cell_measures.png", "Morphology and permeability per zone"

MORPH_PANELS = [  # (column, y label, scale)
    ("porosity", "porosity φ (–)", 1.0),
    ("euler_26", "Euler number χ of the pores, 26-connected (–)", 1.0),
    ("euler_6", "Euler number χ of the pores, 6-connected (–)", 1.0),
    ("surface_to_pore_volume", "surface / pore volume S/V_p (1/mm)", 1e-3),
]
# the paper's range over all cells and strains of a column: results.json's headline entries NAME_min, NAME_max
PAPER_RANGES = {"euler_26": ("euler_26_min", "euler_26_max"),
                "surface_to_pore_volume": ("surface_to_pore_volume_min", "surface_to_pore_volume_max")}


# the exact-geometry counterpart of an image measure (the spheres stage), drawn beside it
EXACT = {"porosity": "exact_porosity", "surface_to_pore_volume": "exact_surface_to_pore_volume"}


def draw_exact(ax, stats, scale):
    """Each zone's mean of the spheres' exact measure, dashed in the zone's colour (absent in a
    campaign from before the spheres stage: its cells.csv has no such column)."""
    for zone, (x, m, _, _) in stats.items():
        ax.plot(x, m * scale, "--", lw=1.2, color=ZONE_COLOR.get(zone), label=f"{zone}, exact (spheres)")


def paper_span(c, col):
    """(low, high) of the paper's values over all cells for a Fig. 12 column, None where results.json has none."""
    lo_name, hi_name = PAPER_RANGES[col]
    lo, hi = paper(c, lo_name), paper(c, hi_name)
    lo, hi = (num(e.get("paper")) if e else None for e in (lo, hi))
    return None if lo is None or hi is None else (lo, hi)


def paper_morphology(ax, c, col, scale):
    """The paper's range of the column over all cells as a grey band (drawn in the panel's units)."""
    if col not in PAPER_RANGES:
        return
    span = paper_span(c, col)
    if span is None:
        return
    lo, hi = span
    unit = " mm⁻¹" if col == "surface_to_pore_volume" else ""
    ax.axhspan(lo * scale, hi * scale, color="black", alpha=0.08, lw=0, zorder=0,
               label=f"paper: {col.replace('_', ' ')} from {lo * scale:g} to {hi * scale:g}{unit}".replace("-", "−"))


def draw(c):
    t = c.cells
    t.need_rows()
    strains, axes = strains_of(c), axes_of(c)
    morph = MORPH_PANELS
    n = len(morph) + len(axes) + 1
    ncols = 4
    fig, ax = new_fig(math.ceil(n / ncols), ncols, 16, 3.9 * math.ceil(n / ncols))
    panels = list(ax.flat)
    step = zone_step(strains)
    last = 100 * PAPER_LAST_STRAIN
    for a, (col, label, scale) in zip(panels, morph):
        draw_zone_stats(a, zone_stats(t, morph_rows(c), col, strains), scale, step)
        if col in EXACT:
            draw_exact(a, zone_stats(t, morph_rows(c), EXACT[col], strains), scale)
        paper_morphology(a, c, col, scale)
        a.set_ylabel(label)
        if col == "porosity":
            for name, zone, marker in (("porosity_band_cells", "band", "*"), ("porosity_host_cells", "host", "D")):
                paper_point(a, last, paper(c, name), label=f"paper {zone} cells, {last:g}%", marker=marker,
                            tag=f"paper {zone}")
    for a, axis in zip(panels[len(morph):], axes):
        draw_zone_stats(a, zone_stats(t, t.where(axis=axis), "k_darcy", strains), 1.0, step)
        a.set_ylabel(f"k_{axis} (darcy; 1 D = 9.87e-13 m²)")
    draw_band_over_host(panels[len(morph) + len(axes)], c, strains)
    right = 100 * max(strains[-1] if strains else 0.0, PAPER_LAST_STRAIN) + 0.6
    for a in panels[:n]:
        strain_axis(a)
        a.set_xlim(-0.6, right)
    for a in panels[n:]:
        a.set_visible(False)
    handles, labels = unique_legend(panels[:n])
    fig.legend(handles, labels, loc="lower center", ncol=min(6, len(labels)), fontsize=8, bbox_to_anchor=(0.5, -0.06))
    return fig, caption(c, last)


def range_text(c, col, scale, unit):
    span = paper_span(c, col)
    lo_name, hi_name = PAPER_RANGES[col]
    if span is None:
        return f"results.json gives no paper value for {lo_name} and {hi_name}, so none is drawn"
    return (f"the paper's values over all cells, {span[0] * scale:g} to {span[1] * scale:g}{unit} "
            f"(results.json {lo_name}, {hi_name})").replace("-", "−")


def caption(c, last):
    return ("Morphology and LBM permeability of the unit cells against shear strain, grouped by zone: the mean "
            "of the zone's cells with min/max whiskers (zones offset slightly in strain for legibility). Last "
            f"panel: mean k_y of the band cells over the host cells'. Black markers: the paper's band porosity "
            f"≈{paper_range(c, 'porosity_band_cells')}, host ≈{paper_range(c, 'porosity_host_cells')} and k band/host "
            f"along y of {paper_bounds_text(c, 'k_band_over_host_y')}, all at {last:g}% strain. Grey band, "
            f"26-connected Euler panel: {range_text(c, 'euler_26', 1.0, '')} (the paper does not say which "
            f"connectivity). Grey band, S/V panel: {range_text(c, 'surface_to_pore_volume', 1e-3, ' mm⁻¹')}. "
            "Dashed, porosity and S/V panels: the zone's mean of the same measure taken exactly from the cells' "
            "spheres (cells.csv exact_porosity, exact_surface_to_pore_volume); the image's S/V lies below it "
            "by the surface lost where voxels bridge the gaps near contacts, about 1.3 voxel / D50.")


def draw_band_over_host(ax, c, strains):
    t = c.cells
    axis = "y" if "y" in axes_of(c) else (axes_of(c) or ["?"])[0]
    xs, ratio = [], []
    for s in strains:
        rows = [r for r in t.where(axis=axis) if skey(r["strain"]) == s]
        band = t.column("k", [r for r in rows if r.get("zone") == "shear band"])
        host = t.column("k", [r for r in rows if r.get("zone") == "host matrix"])
        band, host = band[np.isfinite(band)], host[np.isfinite(host)]
        if band.size and host.size and host.mean() > 0:
            xs.append(100 * s), ratio.append(band.mean() / host.mean())
    ax.plot(xs, ratio, "o-", color="tab:purple", label=f"this run, k_{axis} band / host")
    ax.axhline(1.0, color="grey", lw=0.8)
    if axis == "y":
        paper_point(ax, 100 * PAPER_LAST_STRAIN, paper(c, "k_band_over_host_y"),
                    label=f"paper k_y band/host, {100 * PAPER_LAST_STRAIN:g}%", marker="s")
    ax.set_ylabel(f"k_{axis} band / k_{axis} host (–)")
