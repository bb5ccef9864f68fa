"""Fig. 9: rose diagrams of contact-normal orientation (shear/fabric.csv) with band.json's major directions."""
import math

import numpy as np

from ..common import ZONE_COLOR, NotRun, num
from ..style import new_fig, unique_legend

SECTION, NUMBER, FILE, TITLE = "DEM simple shear", 9, "fig09_fabric_rose.png", "Contact fabric"


def draw(c):
    f = c.fabric
    f.need_rows()
    sets = [s for s in ("initial", "band", "host") if s in f.header]
    if not sets:
        raise NotRun("fabric.csv holds none of the columns initial, band, host")
    lo, hi = np.radians(f.column("angle_lo_deg")), np.radians(f.column("angle_hi_deg"))
    ok = np.isfinite(lo) & np.isfinite(hi)
    if not ok.any():
        raise NotRun("fabric.csv has no bin with finite angles")
    lo, hi = lo[ok], hi[ok]
    fig, ax = new_fig(1, len(sets), 4.2 * len(sets), 4.6, subplot_kw={"projection": "polar"})
    rmax = np.nanmax([np.nanmax(f.column(s)) for s in sets]) * 1.1
    fab = c.band.get("fabric") if isinstance(c.band.get("fabric"), dict) else {}
    for a, s in zip(ax[0], sets):
        v = np.nan_to_num(f.column(s))[ok]
        theta = np.concatenate([(lo + hi) / 2, (lo + hi) / 2 + np.pi])
        a.bar(theta, np.concatenate([v, v]), width=np.concatenate([hi - lo, hi - lo]), color=ZONE_COLOR.get(
            {"band": "shear band", "host": "host matrix"}.get(s, ""), "tab:grey"), alpha=0.7, edgecolor="k", lw=0.4)
        mark_directions(a, fab.get(s) if isinstance(fab.get(s), dict) else {}, rmax)
        a.set_ylim(0, rmax)
        a.set_title(rose_title(s, fab.get(s)), fontsize=9)
        a.tick_params(labelsize=7)
        a.set_rlabel_position(67.5)
    fig.supxlabel("contact-normal angle θ from the shear direction x (°); radius: fraction of contacts per bin (–)", fontsize=9)
    handles, labels = unique_legend(ax[0])
    fig.legend(handles, labels, loc="upper center", ncol=2, fontsize=8, bbox_to_anchor=(0.5, -0.01))
    strain = num(f.meta.get("strain"))
    when = f" at {100 * strain:.1f}% strain" if strain is not None else ""
    return fig, (f"Rose diagrams of contact-normal orientation in the x–y shear plane: the initial packing and the band "
                 f"and host contacts{when} (radius: fraction of contacts per bin, –; bins mirrored through 180°). "
                 "Lines: the fabric's and the stress's major directions from band.json. The paper gives the roses "
                 "only as pictures, no values to draw.")


def mark_directions(ax, fab, rmax):
    for key, style, label in (("fabric_major_direction_deg", "-", "fabric major direction"),
                              ("stress_major_direction_deg", "--", "stress major direction")):
        d = num(fab.get(key))
        if d is not None:
            t = math.radians(d)
            ax.plot([t, t + math.pi], [rmax, rmax], alpha=0)
            ax.plot([t, t], [0, rmax], style, color="black", lw=1.3, label=label)
            ax.plot([t + math.pi, t + math.pi], [0, rmax], style, color="black", lw=1.3)


def rose_title(name, fab):
    fab = fab if isinstance(fab, dict) else {}
    parts = [name]
    if num(fab.get("contacts")) is not None:
        parts.append(f"{int(fab['contacts'])} contacts")
    if num(fab.get("fabric_anisotropy")) is not None:
        parts.append(f"anisotropy {fab['fabric_anisotropy']:.3f}")
    return ", ".join(parts)
