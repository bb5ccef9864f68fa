"""calibrate.json dem_stability: DEM stability map."""
import matplotlib.lines
import matplotlib.ticker

from ..common import fnan, num
from ..style import bottom_legend, new_fig
from .calib_common import DEM_STATUS, DEM_STATUS_COLOR, calib_rows, campaign_handle, campaign_settings, mark_campaign, study_rows

SECTION, NUMBER, FILE, TITLE = "Speed against accuracy", None, "calib_dem_stability.png", "DEM stability"
STUDY = "dem_stability"


def draw(c):
    rows, cal = study_rows(c, STUDY), c.calibrate
    camp = campaign_settings(c, cal)
    rows = calib_rows(rows, "safety")
    statuses = DEM_STATUS + sorted({str(r.get("status")) for r in rows} - set(DEM_STATUS))
    fig, ax = new_fig(1, 1, 9, 3.6)
    a = ax[0][0]
    for st in statuses:
        pts = [(fnan(r.get("safety")), fnan(r.get("inertial_number"))) for r in rows if str(r.get("status")) == st]
        if pts:
            a.plot([p[0] for p in pts], [p[1] for p in pts], "x" if st == "blow-up" else "o", ms=9, mew=2,
                   color=DEM_STATUS_COLOR.get(st, "tab:grey"), ls="none")
    for r in rows:
        a.annotate(str(r.get("outcomes", "")), (fnan(r.get("safety")), fnan(r.get("inertial_number"))), xytext=(6, 4),
                   textcoords="offset points", fontsize=7, color="0.3")
    a.set_yscale("log")
    a.margins(x=0.12, y=0.15)
    levels = sorted({num(r.get("inertial_number")) for r in rows} - {None})
    a.set_yticks(levels)  # the inertial numbers run, written plainly (a log axis labels only its decades)
    a.yaxis.set_major_formatter(matplotlib.ticker.FormatStrFormatter("%g"))
    a.yaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    mark_campaign(a, camp["safety"])
    if camp.get("inertial_number") is not None:
        a.axhline(camp["inertial_number"], color="tab:purple", ls="--", lw=1.3, zorder=4)
    a.set_xlabel("time-step safety Δt / Δt_crit (–)")
    a.set_ylabel("inertial number I (–)")
    a.grid(alpha=0.3)
    handles = [matplotlib.lines.Line2D([], [], color=DEM_STATUS_COLOR[st], marker="x" if st == "blow-up" else "o", mew=2, ls="none", label=st)
               for st in DEM_STATUS]
    bottom_legend(fig, handles + [campaign_handle()])
    return fig, ("DEM stability map: the worst outcome over the seeds of every (time-step safety, inertial number) "
                 "the two DEM studies ran, each point labelled with its seeds' outcomes: stable, energy drift "
                 "(energy-balance error over 1%), servo did not settle (the platen's σ_yy never held within the "
                 "tolerance), blow-up (the run stopped). Dashed purple: the campaign's safety and inertial number.")
