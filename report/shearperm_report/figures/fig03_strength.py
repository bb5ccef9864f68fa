"""Fig. 3: stress ratio and mobilised friction angle against shear strain (shear/history.csv)."""
import math

from ..common import num, pct
from ..data import paper, paper_range
from ..style import new_fig, paper_level, paper_point, strain_axis

SECTION, NUMBER, FILE, TITLE = "DEM simple shear", 3, "fig03_stress_ratio.png", "Stress ratio and friction angle"


def draw(c):
    h = c.history
    h.need_rows()
    g = pct(h.column("strain"))
    fig, ax = new_fig(1, 2, 11, 4.2)
    a1, a2 = ax[0]
    a1.plot(g, h.column("stress_ratio"), color="tab:blue", label="this run")
    a2.plot(g, h.column("friction_angle_deg"), color="tab:blue", label="this run")
    peak, ps, res = paper(c, "peak_friction_angle_deg"), paper(c, "peak_strain"), paper(c, "residual_friction_angle_deg")
    tan = (lambda v: math.tan(math.radians(v)))
    x_peak = 100 * num(ps["paper"]) if ps and num(ps.get("paper")) is not None else None
    xerr = None
    if x_peak is not None and num(ps.get("low")) is not None and num(ps.get("high")) is not None:
        xerr = [[x_peak - 100 * ps["low"]], [100 * ps["high"] - x_peak]]
    if x_peak is not None:
        paper_point(a2, x_peak, peak, label="paper peak (±tolerance)", xerr=xerr)
        paper_point(a1, x_peak, peak, label="paper peak, tan φ", xerr=xerr, transform=tan)
    paper_level(a2, res, label="paper residual")
    paper_level(a1, res, label="paper residual, tan φ", transform=tan)
    mark_run_peak(c, a1, a2)
    a1.set_ylabel("stress ratio τ_xy / σ_yy (–)")
    a2.set_ylabel("mobilised friction angle φ (°)")
    for a in (a1, a2):
        strain_axis(a)
        a.legend(fontsize=8, loc="lower right")
    return fig, ("Stress ratio (left) and mobilised friction angle φ = atan(τ/σ) (right) against shear strain. "
                 f"Stars: the paper's peak, {paper_range(c, 'peak_friction_angle_deg', unit='°')} at "
                 f"{paper_range(c, 'peak_strain', scale=100, unit='%')}, with the tolerance box of results.json; "
                 f"dashed: the paper's residual angle {paper_range(c, 'residual_friction_angle_deg', unit='°')} with its "
                 "tolerance band (on the left as tan φ). Open circle: this run's peak.")


def mark_run_peak(c, a1, a2):
    s = c.summary.get("strength") if isinstance(c.summary.get("strength"), dict) else {}
    x, ang = num(s.get("peak_strain")), num(s.get("peak_friction_angle_deg"))
    if x is None or ang is None:
        return
    a2.plot([100 * x], [ang], "o", mfc="none", mec="tab:red", ms=10, label="this run's peak")
    a1.plot([100 * x], [math.tan(math.radians(ang))], "o", mfc="none", mec="tab:red", ms=10, label="this run's peak")
