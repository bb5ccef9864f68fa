"""calibrate.json dem_timestep: DEM time step."""
from .calib_dem_sweep import MARKERS, draw_sweep, who

SECTION, NUMBER, FILE, TITLE = "Speed against accuracy", None, "calib_dem_timestep.png", "DEM time step"
STUDY = "dem_timestep"


def draw(c):
    fig, rows, campaign = draw_sweep(c, STUDY, "safety", "time-step safety Δt / Δt_crit (–)", "safety")
    safety = f" ({campaign:.3g})" if campaign is not None else ""
    return fig, (f"DEM time step: the same short shears{who(rows)} at each time-step safety factor (Δt over the critical "
                 "step), at the campaign's inertial number: energy-balance error, peak and residual stress ratio, "
                 f"dilation and wall time. {MARKERS} Dashed purple: the campaign's safety{safety}.")
