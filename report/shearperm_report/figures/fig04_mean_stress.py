"""Fig. 4: mean stress and the normal stresses against shear strain (shear/history.csv)."""
from ..common import PAPER, num, pct
from ..data import summary_paper
from ..style import new_fig, strain_axis

SECTION, NUMBER, FILE, TITLE = "DEM simple shear", 4, "fig04_mean_stress.png", "Mean stress"


def draw(c):
    h = c.history
    h.need_rows()
    g = pct(h.column("strain"))
    fig, ax = new_fig(1, 1, 7, 4.2)
    a = ax[0][0]
    a.plot(g, h.column("mean_stress") / 1e3, color="tab:blue", lw=2, label="mean stress p")
    for col, style in (("sigma_xx", ":"), ("sigma_yy", "--"), ("sigma_zz", "-.")):
        if col in h.header:  # optional: drawn when the history holds them
            a.plot(g, h.column(col) / 1e3, ls=style, lw=1, color="grey", label=col.replace("sigma_", "σ_"))
    target = num(h.meta.get("vertical_stress"))
    if target is not None:
        a.axhline(target / 1e3, color="tab:purple", lw=1, ls="--", label=f"servo σ_yy target {target / 1e3:.0f} kPa")
    pm = summary_paper(c, "compaction", "mean_stress")
    if pm is not None:
        a.plot([0], [pm / 1e3], "*", ms=12, label=f"paper: isotropic compaction {pm / 1e3:.0f} kPa", **PAPER)
    a.set_ylabel("stress (kPa)")
    strain_axis(a)
    a.legend(fontsize=8)
    paper_text = f"the paper's compaction stress {pm / 1e3:.0f} kPa (star at 0%)" if pm is not None else \
        "no paper compaction stress (shear/summary.json compaction.paper.mean_stress is absent)"
    return fig, ("Mean stress p = (σ_xx + σ_yy + σ_zz)/3 (thick) and the normal stresses against shear strain, with the "
                 f"vertical stress the servo holds and {paper_text}.")
