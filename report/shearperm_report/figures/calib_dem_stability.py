"""calibrate.json dem_stability: DEM stability."""
from ..common import fnan
from ..style import new_fig
from .calib_common import DEM_STATUS, DEM_STATUS_COLOR, calib_rows, campaign_settings, mark_campaign, study_rows

SECTION, NUMBER, FILE, TITLE = "Speed against accuracy", None, "calib_dem_stability.png", "DEM stability"
STUDY = "dem_stability"


def draw(c):
    rows, cal = study_rows(c, STUDY), c.calibrate
    camp = campaign_settings(c, cal)
    rows = calib_rows(rows, "safety")
    statuses = DEM_STATUS + sorted({str(r.get("status")) for r in rows} - set(DEM_STATUS))
    fig, ax = new_fig(1, 1, 8, 2.6)
    a = ax[0][0]
    for st in statuses:
        xs = [fnan(r.get("safety")) for r in rows if str(r.get("status")) == st]
        if xs:
            a.plot(xs, [statuses.index(st)] * len(xs), "x" if st == "blow-up" else "o", ms=9, mew=2,
                   color=DEM_STATUS_COLOR.get(st, "tab:grey"), ls="none")
    a.set_yticks(range(len(statuses)), statuses)
    a.set_ylim(-0.5, len(statuses) - 0.5)
    mark_campaign(a, camp["safety"])
    a.set_xlabel("time-step safety Δt / Δt_crit (–)")
    a.set_ylabel("outcome")
    a.grid(alpha=0.3)
    return fig, ("DEM stability: the outcome of the shear at each time-step safety factor (stable, energy drift: "
                 "energy-balance error over 1%, blow-up: the run stopped). Dashed purple: the "
                 "campaign's safety.")
