"""calibrate.json lbm_voxel: Voxel size: LBM permeability."""
import numpy as np

from ..common import fnan, num
from ..style import bottom_legend, finite_xy, new_fig, unique_legend
from .calib_common import LBM_STATUS, bottom_strip, calib_cell_text, calib_rows, campaign_settings, lbm_marker, mark_campaign, plot_failed, study_rows

SECTION, NUMBER, FILE, TITLE = "Speed against accuracy", None, "calib_lbm_voxel.png", "Voxel size: LBM permeability"
STUDY = "lbm_voxel"


def draw(c):
    rows, cal = study_rows(c, STUDY), c.calibrate
    camp = campaign_settings(c, cal)
    rows = calib_rows(rows, "voxel")
    fig, ax = new_fig(1, 2, 11, 4.0)
    a1, a2 = ax[0]
    v = [1e3 * fnan(r.get("voxel")) for r in rows]
    for a, values in ((a1, [100 * fnan(r.get("k_change")) for r in rows]), (a2, [fnan(r.get("wall_s")) for r in rows])):
        a.plot(*finite_xy(v, values), "-", color="tab:blue", lw=1, alpha=0.6)
        for status in LBM_STATUS:
            sub = [(x, y) for x, y, r in zip(v, values, rows) if str(r.get("status")) == status]
            if sub and status != "diverged":
                a.plot(*finite_xy(*zip(*sub)), **lbm_marker(status, "tab:blue"), label=status)
        plot_failed(a, [x for x, r in zip(v, rows) if str(r.get("status")) == "diverged"], color="tab:blue", label="diverged")
        a.set_xlabel("voxel edge (mm)")
        a.grid(alpha=0.3)
        mark_campaign(a, 1e3 * camp["voxel"] if camp["voxel"] else None)
    a1.axhline(0, color="grey", lw=0.8)
    finest = min((x for x in v if np.isfinite(x)), default=None)
    a1.set_ylabel(f"k change against the finest voxel{f' ({finest:g} mm)' if finest else ''} (%)")
    a2.set_ylabel("LBM wall time (s)")
    if any((num(r.get("wall_s")) or 0) > 0 for r in rows):
        a2.set_yscale("log")
    for a in (a1, a2):
        bottom_strip(a)
    handles, _ = unique_legend([a1, a2])
    bottom_legend(fig, handles)
    return fig, (f"LBM permeability of {calib_cell_text(c, cal)}, solved at each voxel edge: the change of k against "
                 "the finest voxel (left) and the solve's wall time (right, log scale). Open circles: solves that did "
                 "not converge; crosses at the bottom: diverged. Dashed purple: the campaign's voxel.")
