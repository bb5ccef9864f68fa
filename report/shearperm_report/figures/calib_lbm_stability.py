"""calibrate.json lbm_stability: LBM stability: collision, τ and pressure gradient."""
import matplotlib.lines

from ..common import fnan, num
from ..style import bottom_legend, finite_xy, new_fig
from .calib_common import COLLISION_COLOR, LBM_STATUS, calib_cell_text, calib_rows, campaign_handle, campaign_settings, lbm_marker, lbm_setting, mark_campaign, pad_y, percent_symlog, plot_failed, study_rows

SECTION, NUMBER, FILE, TITLE = "Speed against accuracy", None, "calib_lbm_stability.png", "LBM stability: collision, τ and pressure gradient"
STUDY = "lbm_stability"


def draw(c):
    rows, cal = study_rows(c, STUDY), c.calibrate
    camp = campaign_settings(c, cal)
    fig, ax = new_fig(1, 2, 12, 4.3, sharey=True)
    panels = (("tau", "tau", "τ sweep: relaxation time τ (lattice units, –)", False),
              ("gradient", "gradient", "gradient sweep: pressure gradient (lattice units, –)", True))
    collisions = sorted({str(r.get("collision")).lower() for r in rows})
    for a, (sweep, x, xlabel, logx) in zip(ax[0], panels):
        sub = [r for r in rows if str(r.get("sweep")) == sweep]
        for col in collisions:
            color = COLLISION_COLOR.get(col, "tab:grey")
            cr = calib_rows([r for r in sub if str(r.get("collision")).lower() == col], x)
            ok = [r for r in cr if str(r.get("status")) != "diverged"]
            a.plot(*finite_xy([fnan(r.get(x)) for r in ok], [100 * fnan(r.get("k_error")) for r in ok]), "-", color=color,
                   lw=1, alpha=0.6)
            for status in ("converged", "not converged"):
                sr = [r for r in ok if str(r.get("status")) == status]
                if sr:
                    a.plot(*finite_xy([fnan(r.get(x)) for r in sr], [100 * fnan(r.get("k_error")) for r in sr]),
                           **lbm_marker(status, color))
            plot_failed(a, [fnan(r.get(x)) for r in cr if str(r.get("status")) == "diverged"], color=color)
        if not sub:
            a.text(0.5, 0.5, f"no {sweep} sweep in calibrate.json", transform=a.transAxes, ha="center", color="grey")
        if logx and any((num(r.get(x)) or 0) > 0 for r in sub):
            a.set_xscale("log")
        a.axhline(0, color="grey", lw=0.8)
        mark_campaign(a, camp["tau"] if sweep == "tau" else camp["gradient"])
        a.set_xlabel(xlabel)
        a.grid(alpha=0.3, which="both" if not logx else "major")
    percent_symlog(ax[0][0])
    ax[0][0].set_ylabel("k error against the campaign's solve (%; log beyond ±1%)")
    failed = any(getattr(a, "failed_crosses", False) for a in ax[0])  # the panels share y
    pad_y(ax[0][0], below=0.05 + (0.1 if failed else 0.0), above=0.05)  # symlog autoscaling leaves no margin
    handles = [matplotlib.lines.Line2D([], [], color=COLLISION_COLOR.get(col, "tab:grey"), marker="o", label=col.upper())
               for col in collisions]
    handles += [matplotlib.lines.Line2D([], [], label=f"{s}{' (at the bottom)' if s == 'diverged' else ''}",
                                        **lbm_marker(s, "0.3")) for s in LBM_STATUS]
    bottom_legend(fig, handles + [campaign_handle()], ncol=7)
    camp_text = f" Dashed purple: the campaign's setting ({lbm_setting(camp)})." if camp["tau"] is not None or camp["gradient"] is not None else ""
    return fig, (f"LBM stability on {calib_cell_text(c, cal)}: error of k against the campaign's own solve of the "
                 "same cube, BGK and TRT, sweeping the relaxation time τ (left) and the pressure gradient (right, log "
                 "scale). Filled circles: converged; open: not converged within the step limit; crosses at the bottom: "
                 f"diverged (no k). The y axis is linear within ±1% and logarithmic beyond.{camp_text}")
