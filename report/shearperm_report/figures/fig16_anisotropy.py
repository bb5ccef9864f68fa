"""Fig. 16: permeability anisotropy k_y/k_x per zone against strain (anisotropy.csv, cells.csv)."""
import numpy as np

from ..common import ZONE_COLOR, ZONES, num, pct, skey
from ..data import axes_of, paper, paper_bounds_text, paper_range, strains_of
from ..style import finite_xy, new_fig, paper_level, strain_axis, zone_step

SECTION, NUMBER, FILE, TITLE = "Permeability", 16, "fig16_anisotropy.png", "Anisotropy"
NAME = "mean_anisotropy_ky_over_kx"  # its results.json headline entry


def draw(c):
    an = c.anisotropy
    an.need_rows()
    fig, ax = new_fig(1, 1, 7, 4.4)
    a = ax[0][0]
    ranges, step = per_cell_anisotropy(c), zone_step(strains_of(c))
    for i, zone in enumerate(ZONES):
        rows = sorted(an.where(zone=zone), key=lambda r: num(r["strain"]) or 0)
        if not rows:
            continue
        x, y = finite_xy(pct(an.column("strain", rows)), an.column("anisotropy_mean", rows))
        a.plot(x + (i - 1.5) * step, y, "o-", color=ZONE_COLOR[zone], label=zone)
        if zone in ranges:
            rx, lo, hi = ranges[zone]
            a.vlines(rx + (i - 1.5) * step, lo, hi, color=ZONE_COLOR[zone], alpha=0.45, lw=3)
    a.axhline(1.0, color="grey", lw=0.8, ls="--", label="isotropic")
    entry = paper(c, NAME)
    paper_level(a, entry, label="paper, mean k_y/k_x (±tolerance)")
    a.set_ylabel("anisotropy k_y / k_x (–)")
    strain_axis(a)
    a.legend(fontsize=8)
    return fig, ("Permeability anisotropy k_y/k_x (flow normal to the band over flow along it) per zone against "
                 "strain: the zone's mean (anisotropy.csv) with the range over its cells (cells.csv). "
                 + (f"Black dashed: the paper's mean k_y/k_x of the cells, {paper_range(c, NAME)} (shaded: "
                    f"{paper_bounds_text(c, NAME)}, results.json {NAME})." if entry and num(entry.get("paper")) is not None
                    else f"No paper value is drawn: results.json gives none for {NAME}."))


def per_cell_anisotropy(c):
    t, out = c.cells, {}
    if not {"x", "y"} <= set(axes_of(c)):
        return out
    ky = {(r["cell"], skey(r["strain"])): num(r.get("k")) for r in t.where(axis="y")}
    kx = {(r["cell"], skey(r["strain"])): num(r.get("k")) for r in t.where(axis="x")}
    zone = {r["cell"]: r.get("zone") for r in t.rows}
    for z in ZONES:
        xs, lo, hi = [], [], []
        for s in strains_of(c):
            v = [ky[k] / kx[k] for k in ky if k[1] == s and zone.get(k[0]) == z and ky[k] and kx.get(k)]
            if v:
                xs.append(100 * s), lo.append(min(v)), hi.append(max(v))
        if xs:
            out[z] = (np.array(xs), np.array(lo), np.array(hi))
    return out
