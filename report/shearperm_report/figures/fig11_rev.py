"""Fig. 11: REV curves, normalized dissipation of growing centred sub-cubes (rev.csv)."""
import matplotlib.pyplot as plt
import numpy as np

from ..common import NotRun, skey
from ..style import finite_xy, new_fig

SECTION, NUMBER, FILE, TITLE = "Unit cells", 11, "fig11_rev.png", "Representative volume"


def draw(c):
    r = c.rev
    groups = []
    for row in r.rows:
        g = (row["cell"], row["zone"], row.get("axis", ""))
        if g not in groups:
            groups.append(g)
    if not groups:
        raise NotRun("rev.csv has no rows")
    fig, ax = new_fig(1, len(groups), 5.2 * len(groups), 4.2, sharey=True)
    for a, (cell, zone, axis) in zip(ax[0], groups):
        rows = [x for x in r.rows if (x["cell"], x["zone"], x.get("axis", "")) == (cell, zone, axis)]
        strains = sorted({skey(x["strain"]) for x in rows})
        cmap = plt.get_cmap("viridis")
        for i, s in enumerate(strains):
            sub = [x for x in rows if skey(x["strain"]) == s]
            xs, ys = finite_xy(r.column("edge_m", sub) * 1e3, r.column("normalized_dissipation", sub))
            a.plot(xs, ys, "o-", ms=4, color=cmap(i / max(1, len(strains) - 1)), label=f"γ = {100 * s:g}%")
        a.axhline(1.0, color="grey", lw=0.8, ls="--")
        a.set_title(f"cell {int(cell)} ({zone}), flow along {axis}", fontsize=9)
        a.set_xlabel("sub-cube edge (mm)")
        a.grid(alpha=0.3)
        a.legend(fontsize=8)
        add_edge_fraction_axis(a, r, rows)
    ax[0][0].set_ylabel("normalized dissipation ⟨2ε:ε⟩_sub / ⟨2ε:ε⟩_cell (–)")
    return fig, ("REV test: mean viscous dissipation of growing centred sub-cubes over the whole cell's, per cell and "
                 "strain (top axis: edge as a fraction of the cell edge). A representative volume shows the curve "
                 "settling near 1 before the full edge. The paper shows the same curves without tabulated values.")


def add_edge_fraction_axis(ax, r, rows):
    e, fr = finite_xy(r.column("edge_m", rows), r.column("edge_fraction", rows))
    ok = fr > 0
    if not ok.any():
        return
    cell_mm = float(np.median(e[ok] / fr[ok])) * 1e3
    top = ax.secondary_xaxis("top", functions=(lambda x: x / cell_mm, lambda f: f * cell_mm))
    top.set_xlabel("edge / cell edge (–)", fontsize=8)
