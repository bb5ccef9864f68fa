"""Fig. 15: upscaled permeability of the 3x3 band block (upscale.csv, block.csv, kc.json) against strain."""
import numpy as np

from ..common import DARCY, NotRun, num, pct, skey
from ..data import block_cell_ids, kc_factor, morph_rows, strains_of
from ..tracking import note_missing
from ..style import finite_xy, new_fig, strain_axis

SECTION, NUMBER, FILE, TITLE = "Permeability", 15, "fig15_upscaling.png", "Upscaling of the band block"

UPSCALE_LINES = [  # (column, label, style)
    ("k_fem", "FEM of the 3×3 block", dict(color="black", lw=2.2, marker="o")),
    ("k_arithmetic", "arithmetic mean", dict(color="tab:blue", ls="--", marker="^")),
    ("k_geometric", "geometric mean", dict(color="tab:green", ls="--", marker="s")),
    ("k_harmonic", "harmonic mean", dict(color="tab:orange", ls="--", marker="v")),
]


def draw(c):
    u = c.upscale
    u.need_rows()
    axes = [a for a in u.values("axis") if isinstance(a, str)]
    if not axes:
        raise NotRun("upscale.csv has no rows")
    fig, ax = new_fig(2, len(axes), 6.2 * len(axes), 7.4, sharex=True, gridspec_kw={"height_ratios": [3, 2]})
    for j, axis in enumerate(axes):
        lines = upscale_lines(c, axis)
        fem = dict(zip(*lines["FEM of the 3×3 block"][:2])) if "FEM of the 3×3 block" in lines else {}
        for label, (x, k, style) in lines.items():
            ax[0][j].plot(x, k / DARCY, label=label, ms=5, **style)
            ratio = [kk / fem[xx] if fem.get(xx) else np.nan for xx, kk in zip(x, k)]
            ax[1][j].plot(x, ratio, ms=5, **style)
        ax[0][j].set_title(f"flow along {axis}", fontsize=10)
        ax[0][j].set_ylabel(f"k_{axis} (darcy)")
        ax[1][j].set_ylabel("k / k_FEM (–)")
        ax[1][j].axhline(1.0, color="grey", lw=0.8)
        strain_axis(ax[1][j])
        ax[0][j].grid(alpha=0.3)
    ax[0][0].legend(fontsize=7)
    note_closest(fig, c)
    block = ("the direct LBM solve of the whole block (block.csv)" if c.block.rows else
             "no direct LBM solve of the block (block.csv is empty: block = false)")
    return fig, ("Upscaled permeability of the 3×3 band block against strain: FEM of the cells' k (upscale.csv) beside "
                 f"the arithmetic, geometric and harmonic means, {block} and Kozeny-Carman at the mean porosity of the block's cells (kc.json's k0 of that axis). "
                 f"Bottom: each over the FEM. {paper_closest(c)}; the counts of this run are written below the panels.")


def paper_closest(c):
    e = c.results.get("closest_average_to_fem")
    p = dict.get(e, "paper") if isinstance(e, dict) else None
    if not isinstance(p, str) or not p:
        note_missing("results.json", "closest_average_to_fem has no paper value")
        return "results.json gives no paper value for the average closest to the FEM"
    return f"The paper finds the FEM closest to the {p} average (results.json closest_average_to_fem)"


def upscale_lines(c, axis):
    """label -> (strains %, k m², style) for the lines of Fig. 15 along one axis."""
    u, lines = c.upscale, {}
    rows = sorted(u.where(axis=axis), key=lambda r: num(r["strain"]) or 0)
    for col, label, style in UPSCALE_LINES:
        if col in u.header:
            lines[label] = (*finite_xy(pct(u.column("strain", rows)), u.column(col, rows)), style)
    b = c.block
    if b.where(axis=axis):
        br = sorted(b.where(axis=axis), key=lambda r: num(r["strain"]) or 0)
        lines["direct LBM of the block"] = (*finite_xy(pct(b.column("strain", br)), b.column("k_block", br)),
                                            dict(color="tab:red", lw=1.5, marker="D"))
    kc = kc_block_line(c, axis)
    if kc:
        lines["Kozeny-Carman at the block's mean φ"] = (*kc, dict(color="tab:purple", ls=":", marker="x"))
    return {k: v for k, v in lines.items() if len(v[0])}


def kc_block_line(c, axis):
    fit = c.kc.get(axis) if isinstance(c.kc.get(axis), dict) else {}
    k0 = num(fit.get("k0"))
    if k0 is None:
        return None
    ids, xs, ks = block_cell_ids(c), [], []
    for s in strains_of(c):
        phi = c.cells.column("porosity", [r for r in morph_rows(c) if skey(r["strain"]) == s and num(r["cell"]) in ids])
        phi = phi[np.isfinite(phi)]
        if phi.size:
            xs.append(100 * s), ks.append(k0 * float(kc_factor(phi.mean())))
    return np.array(xs), np.array(ks)


def note_closest(fig, c):
    lines = []
    for key, what in (("closest_average_to_fem", "FEM"), ("closest_average_to_block", "block LBM")):
        e = c.results.get(key)
        if isinstance(e, dict) and isinstance(e.get("counts"), dict):
            counts = ", ".join(f"{k[:4]}. {v}" for k, v in e["counts"].items())
            lines.append(f"closest to {what}: {counts} (paper: {e.get('paper', '–')})")
    if lines:
        fig.text(0.5, -0.01, "   |   ".join(lines), ha="center", va="top", fontsize=8)
