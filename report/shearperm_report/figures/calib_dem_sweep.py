"""What the two DEM studies of calibrate.json draw alike (dem_timestep over the safety, dem_rate over the inertial
number): each setting's mean over the seeds, with the seeds' scatter as error bars."""
import matplotlib.lines
import matplotlib.ticker
import numpy as np

from ..common import fmt, fnan, num
from ..style import bottom_legend, finite_xy, new_fig
from .calib_common import DEM_STATUS, DEM_STATUS_COLOR, bottom_strip, calib_rows, campaign_handle, campaign_settings, mark_campaign, plot_failed, study_rows


def draw_sweep(c, study, xkey, xlabel, campaign, log_x=False):
    """The study's four panels over the setting `xkey`; returns the figure, the rows drawn and the campaign's setting."""
    rows, cal = study_rows(c, study), c.calibrate
    camp = campaign_settings(c, cal)
    rows = calib_rows(rows, xkey)
    fig, ax = new_fig(1, 4, 17, 4.0)
    s = [fnan(r.get(xkey)) for r in rows]
    status = [str(r.get("status")) for r in rows]
    failed = [x for x, st, r in zip(s, status, rows) if r.get("peak_ratio") is None]  # stopped on every seed
    panels = ((("energy_error", "energy balance", 100.0),), "energy-balance error (%)"), \
             ((("peak_ratio", "peak", 1.0), ("residual_ratio", "residual", 1.0)), "stress ratio τ_xy / σ_yy (–)"), \
             ((("dilation", "dilation", 100.0),), "dilation, volumetric strain ε_v (%)"), \
             ((("wall_s", "wall time", 1.0),), "DEM wall time (s)")
    for a, (series, ylabel) in zip(ax[0], panels):
        for (key, label, scale), line in zip(series, ("-", "--")):
            y = [fnan(r.get(key)) * scale for r in rows]
            a.plot(*finite_xy(s, y), line, color="0.45", lw=1, label=f"{label}" if len(series) > 1 else None)
            if any(key + "_std" in r for r in rows):  # the seeds' scatter, after the mean's line (the report tests read that first)
                spread = [fnan(r.get(key + "_std")) * scale for r in rows]
                keep = [i for i in range(len(rows)) if np.isfinite(s[i]) and np.isfinite(y[i]) and np.isfinite(spread[i])]
                a.errorbar([s[i] for i in keep], [y[i] for i in keep], yerr=[spread[i] for i in keep], fmt="none", ecolor="0.6",
                           elinewidth=1, capsize=3)
            for st in DEM_STATUS + sorted(set(status) - set(DEM_STATUS)):
                xs, ys = finite_xy([x for x, t in zip(s, status) if t == st], [v for v, t in zip(y, status) if t == st])
                if xs.size:
                    a.plot(xs, ys, "o" if line == "-" else "s", ms=6, color=DEM_STATUS_COLOR.get(st, "tab:grey"),
                           mfc=None if line == "-" else "none", mew=1.5, ls="none")
        plot_failed(a, failed, color=DEM_STATUS_COLOR["blow-up"])
        mark_campaign(a, camp.get(campaign))
        if log_x:  # ticks at the settings run, written plainly (the minor log labels overlap)
            a.set_xscale("log")
            a.set_xticks([x for x in s if np.isfinite(x)])
            a.xaxis.set_major_formatter(matplotlib.ticker.FormatStrFormatter("%g"))
            a.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        a.set_xlabel(xlabel)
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
    return fig, rows, camp.get(campaign)


def who(rows):
    """' of N grains, S seeds' for the caption."""
    grains = {fmt(r.get("grains")) for r in rows if num(r.get("grains")) is not None}
    seeds = {fmt(r.get("seeds")) for r in rows if num(r.get("seeds")) is not None}
    text = f" of {', '.join(sorted(grains))} grains" if grains else ""
    return text + (f", {', '.join(sorted(seeds))} seeds of one packing each" if seeds else "")


MARKERS = ("Marker colour: the worst outcome over the seeds; crosses at the bottom: runs stopped on every seed (no "
           "values); error bars: the seeds' standard deviation.")
