"""calibrate.json dem_timestep: DEM time step."""
import matplotlib.lines

from ..common import fmt, fnan, num
from ..style import bottom_legend, finite_xy, new_fig
from .calib_common import DEM_STATUS, DEM_STATUS_COLOR, bottom_strip, calib_rows, campaign_handle, campaign_settings, mark_campaign, plot_failed, study_rows

SECTION, NUMBER, FILE, TITLE = "Speed against accuracy", None, "calib_dem_timestep.png", "DEM time step"
STUDY = "dem_timestep"


def draw(c):
    rows, cal = study_rows(c, STUDY), c.calibrate
    camp = campaign_settings(c, cal)
    rows = calib_rows(rows, "safety")
    fig, ax = new_fig(1, 4, 17, 4.0)
    s = [fnan(r.get("safety")) for r in rows]
    status = [str(r.get("status")) for r in rows]
    failed = [x for x, st in zip(s, status) if st == "blow-up"]
    panels = ((("energy_error", "energy balance", 100.0),), "energy-balance error (%)"), \
             ((("peak_ratio", "peak", 1.0), ("residual_ratio", "residual", 1.0)), "stress ratio τ_xy / σ_yy (–)"), \
             ((("dilation", "dilation", 100.0),), "dilation, volumetric strain ε_v (%)"), \
             ((("wall_s", "wall time", 1.0),), "DEM wall time (s)")
    for a, (series, ylabel) in zip(ax[0], panels):
        for (key, label, scale), line in zip(series, ("-", "--")):
            y = [fnan(r.get(key)) * scale for r in rows]
            a.plot(*finite_xy(s, y), line, color="0.45", lw=1, label=f"{label}" if len(series) > 1 else None)
            for st in DEM_STATUS[:2] + sorted(set(status) - set(DEM_STATUS)):
                xs, ys = finite_xy([x for x, t in zip(s, status) if t == st], [v for v, t in zip(y, status) if t == st])
                if xs.size:
                    a.plot(xs, ys, "o" if line == "-" else "s", ms=6, color=DEM_STATUS_COLOR.get(st, "tab:grey"),
                           mfc=None if line == "-" else "none", mew=1.5, ls="none")
        plot_failed(a, failed, color=DEM_STATUS_COLOR["blow-up"])
        mark_campaign(a, camp["safety"])
        a.set_xlabel("time-step safety Δt / Δt_crit (–)")
        a.set_ylabel(ylabel)
        a.grid(alpha=0.3)
    wall = [num(r.get("wall_s")) for r in rows if num(r.get("wall_s")) is not None]
    if wall and max(wall) > 0:
        ax[0][3].set_ylim(0, 1.08 * max(wall))  # from zero: the cost ratio reads off the heights
    for a in ax[0]:
        bottom_strip(a)
    ax[0][1].legend(handles=[matplotlib.lines.Line2D([], [], color="0.45", marker=m, mfc=f, ls=ls, label=lab)
                             for m, f, ls, lab in (("o", "0.45", "-", "peak"), ("s", "none", "--", "residual"))],
                    fontsize=8, loc="best")
    handles = [matplotlib.lines.Line2D([], [], color=DEM_STATUS_COLOR[st], marker="x" if st == "blow-up" else "o",
                                       mew=2 if st == "blow-up" else 1, ls="none",
                                       label=st + (" (at the bottom)" if st == "blow-up" else "")) for st in DEM_STATUS]
    bottom_legend(fig, handles + [campaign_handle()])
    grains = {fmt(r.get("grains")) for r in rows if num(r.get("grains")) is not None}
    who = f" of {', '.join(sorted(grains))} grains" if grains else ""
    safety = f" ({camp['safety']:.3g})" if camp["safety"] is not None else ""
    return fig, (f"DEM time step: the same short shear{who} at each time-step safety factor (Δt over the critical "
                 "step): energy-balance error, peak and residual stress ratio, dilation and wall time. Marker colour: "
                 "the run's outcome; crosses at the bottom: blow-ups (no values). Dashed purple: the campaign's "
                 f"safety{safety}.")
