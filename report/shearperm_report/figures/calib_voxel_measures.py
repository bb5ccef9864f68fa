"""calibrate.json voxel_measures: Voxel size: pore measures."""
import numpy as np

from ..common import fnan, pct
from ..style import finite_xy, new_fig
from .calib_common import calib_cell_text, calib_rows, campaign_settings, mark_campaign, study_rows

SECTION, NUMBER, FILE, TITLE = "Speed against accuracy", None, "calib_voxel_measures.png", "Voxel size: pore measures"
STUDY = "voxel_measures"


def draw(c):
    rows, cal = study_rows(c, STUDY), c.calibrate
    camp = campaign_settings(c, cal)
    rows = calib_rows(rows, "voxel")
    fig, ax = new_fig(1, 1, 7.5, 4.0)
    a = ax[0][0]
    v = np.array([fnan(r.get("voxel")) for r in rows]) * 1e3
    for key, label, marker in (("porosity_error", "porosity φ", "o"), ("euler_error", "Euler number χ (26-connected)", "s"),
                               ("sv_error", "surface / pore volume S/V", "^")):
        a.plot(*finite_xy(v, pct([fnan(r.get(key)) for r in rows])), marker=marker, ls="-", label=label)
    a.axhline(0, color="grey", lw=0.8)
    mark_campaign(a, 1e3 * camp["voxel"] if camp["voxel"] else None)
    finest = np.nanmin(v) if np.isfinite(v).any() else None
    a.set_xlabel("voxel edge (mm)")
    a.set_ylabel(f"change against the finest voxel{f' ({finest:g} mm)' if finest else ''} (%)")
    a.grid(alpha=0.3)
    a.legend(fontsize=8, loc="best")
    return fig, (f"Pore measures of {calib_cell_text(c, cal, flow=False, whole_cell=True)}: relative change "
                 "of the porosity, the Euler number (26-connected) and the surface to pore volume ratio against the "
                 "finest voxel, at each voxel edge. Dashed purple: the campaign's voxel.")
