"""Fig. 14: Kozeny-Carman, LBM k of every cell against its porosity (cells.csv) with the fits of kc.json."""
import numpy as np

from ..common import PAPER, ZONE_COLOR, ZONES, NotRun, fmt, num
from ..data import axes_of, kc_factor, paper, paper_bounds_text, paper_range
from ..style import new_fig

SECTION, NUMBER, FILE, TITLE = "Permeability", 14, "fig14_kozeny_carman.png", "Kozeny-Carman"


def draw(c):
    t = c.cells
    t.need_rows()
    axes = [a for a in axes_of(c) if isinstance(c.kc.get(a), dict)]
    if not axes:
        raise NotRun("kc.json holds no fit for the axes of cells.csv")
    fig, ax = new_fig(1, len(axes), 6 * len(axes), 4.6, sharey=True)
    for a, axis in zip(ax[0], axes):
        draw_kc_axis(a, c, axis)
    ax[0][0].set_ylabel("k (darcy; 1 D = 9.87e-13 m²)")
    return fig, ("Kozeny-Carman: LBM permeability of every cell and strain against its porosity, per flow axis, "
                 "with the least-squares k = k0 φ³/(1−φ)² and its 95% band (kc.json); crosses: cells whose LBM solve "
                 f"did not converge. Black dashed: the paper's fit along y, k0 = {paper_range(c, 'kc_k0_darcy', unit=' D', digits=6)} "
                 f"(95% {paper_bounds_text(c, 'kc_k0_darcy', unit=' D')}), R² {paper_range(c, 'kc_r2')}, "
                 f"d = √(180 k0) = {paper_range(c, 'kc_d_mm', unit=' mm')}.")


def draw_kc_axis(a, c, axis):
    t, fit = c.cells, c.kc[axis]
    rows = t.where(axis=axis)
    phi_all = t.column("porosity", rows)
    for zone in ZONES:
        zr = [r for r in rows if r.get("zone") == zone]
        conv = t.column("converged", zr)
        x, y = t.column("porosity", zr), t.column("k_darcy", zr)
        a.plot(x[conv != 0], y[conv != 0], "o", ms=5, color=ZONE_COLOR[zone], label=zone)
        if (conv == 0).any():
            a.plot(x[conv == 0], y[conv == 0], "x", ms=7, color=ZONE_COLOR[zone])
    phi_ok = phi_all[np.isfinite(phi_all)]
    if not phi_ok.size:
        return
    grid = np.linspace(max(0.01, phi_ok.min() - 0.015), min(0.99, phi_ok.max() + 0.015), 100)
    f = kc_factor(grid)
    k0 = num(fit.get("k0_darcy"))
    ci = fit.get("ci95_darcy") if isinstance(fit.get("ci95_darcy"), list) else [None, None]
    if k0 is not None:
        a.plot(grid, k0 * f, "-", color="tab:purple", label=f"fit k0 = {k0:.0f} D, R² {fmt(fit.get('r2'), 3)}, "
                                                            f"d = {1e3 * (num(fit.get('d')) or float('nan')):.3f} mm")
    if len(ci) == 2 and num(ci[0]) is not None and num(ci[1]) is not None:
        a.fill_between(grid, ci[0] * f, ci[1] * f, color="tab:purple", alpha=0.2, lw=0, label="fit 95% band")
    if axis == "y":
        draw_paper_kc(a, c, grid, f)
    a.set_xlabel("porosity φ (–)")
    a.set_title(f"flow along {axis}", fontsize=10)
    a.grid(alpha=0.3)
    a.legend(fontsize=7)


def draw_paper_kc(a, c, grid, f):
    e = paper(c, "kc_k0_darcy")
    if not e or num(e.get("paper")) is None:
        return
    a.plot(grid, e["paper"] * f, "--", lw=1.2, label=f"paper k0 = {e['paper']:g} D", **PAPER)
    if num(e.get("low")) is not None and num(e.get("high")) is not None:
        a.fill_between(grid, e["low"] * f, e["high"] * f, color="black", alpha=0.1, lw=0, label="paper 95% band")
