"""calibrate.json dem_rate: DEM shear rate."""
from .calib_dem_sweep import MARKERS, draw_sweep, who

SECTION, NUMBER, FILE, TITLE = "Speed against accuracy", None, "calib_dem_rate.png", "DEM shear rate"
STUDY = "dem_rate"


def draw(c):
    fig, rows, campaign = draw_sweep(c, STUDY, "inertial_number", "inertial number I = γ̇ d50 √(ρ/σ_yy) (–)", "inertial_number", log_x=True)
    rate = f" ({campaign:.3g})" if campaign is not None else ""
    return fig, (f"DEM shear rate: the same short shears{who(rows)} at each inertial number, at the campaign's "
                 "time-step safety: energy-balance error, peak and residual stress ratio, dilation and wall time. "
                 f"{MARKERS} Dashed purple: the campaign's inertial number{rate}.")
