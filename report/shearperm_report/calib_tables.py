"""The tables under the calibrate.json charts: one per study, its constant columns said once below it."""
import json

from .common import esc, fmt, num
from .tables import table_html

DEM_SWEEP_COLUMNS = [("safety", "safety (–)", 1), ("inertial_number", "I (–)", 1), ("dt", "Δt (s)", 1), ("status", "status", None),
                     ("outcomes", "seeds' outcomes", None), ("energy_error", "energy error (%)", 100),
                     ("peak_ratio", "peak τ/σ (–)", 1), ("peak_ratio_std", "± seeds", 1), ("peak_strain", "peak strain (%)", 100),
                     ("residual_ratio", "residual τ/σ (–)", 1), ("residual_ratio_std", "± seeds", 1),
                     ("dilation", "dilation (%)", 100), ("dilation_std", "± seeds (%)", 100),
                     ("peak_ratio_change", "Δ peak (%)", 100), ("peak_ratio_bound", "± chance (%)", 100),
                     ("residual_ratio_change", "Δ residual (%)", 100), ("residual_ratio_bound", "± chance (%)", 100),
                     ("dilation_change", "Δ dilation (%)", 100), ("dilation_bound", "± chance (%)", 100),
                     ("within_scatter", "within chance", None), ("reference", "reference", None),
                     ("servo_error", "servo error (%)", 100), ("steps", "steps", 1), ("wall_s", "wall (s)", 1),
                     ("reason", "reason", None)]
CALIB_COLUMNS = {  # study -> [(key, header, scale: None for text)]; keys not named follow, CALIB_HIDDEN left out
    "voxel_measures": [("voxel", "voxel (mm)", 1e3), ("porosity", "φ (–)", 1), ("porosity_error", "φ change (%)", 100),
                       ("euler_26", "χ 26-conn. (–)", 1), ("euler_error", "χ change (%)", 100),
                       ("surface_to_pore_volume", "S/V (1/mm)", 1e-3), ("sv_error", "S/V change (%)", 100),
                       ("porosity_exact_error", "φ vs exact spheres (%)", 100), ("sv_exact_error", "S/V vs exact spheres (%)", 100)],
    "lbm_voxel": [("voxel", "voxel (mm)", 1e3), ("k", "k (m²)", 1), ("k_change", "k change (%)", 100),
                  ("status", "status", None), ("steps", "steps", 1), ("wall_s", "wall (s)", 1),
                  ("max_mach", "max Mach (–)", 1), ("collision", "collision", None), ("tau", "τ (–)", 1),
                  ("gradient", "gradient (–)", 1), ("cube_edge", "cube edge (mm)", 1e3), ("percolating", "percolating", None)],
    "lbm_stability": [("sweep", "sweep", None), ("collision", "collision", None), ("tau", "τ (–)", 1),
                      ("gradient", "gradient (–)", 1), ("status", "status", None), ("k", "k (m²)", 1),
                      ("k_error", "k error (%)", 100), ("steps", "steps", 1), ("wall_s", "wall (s)", 1),
                      ("max_mach", "max Mach (–)", 1), ("reason", "reason", None), ("voxel", "voxel (mm)", 1e3),
                      ("percolating", "percolating", None)],
    "dem_timestep": DEM_SWEEP_COLUMNS,
    "dem_rate": DEM_SWEEP_COLUMNS,
    "dem_stability": [("safety", "safety (–)", 1), ("inertial_number", "I (–)", 1), ("status", "status", None),
                      ("outcomes", "seeds' outcomes", None)],
}
CALIB_HIDDEN = {"voxels", "fluid_nodes", "grains", "runs", "seeds", "largest_change", "peak_ratio_scatter", "residual_ratio_scatter",
                "dilation_scatter"}  # the scatters: in the choice text and the error bars  # sizes of the run, said in the captions or of no use here
CALIB_STATUS = {"converged": "ok", "stable": "ok", "diverged": "bad", "blow-up": "bad", "servo did not settle": "bad"}


def calib_cell(v, scale):
    """A table cell of a calibrate.json value: 4 significant digits, integers as written, status coloured."""
    if isinstance(v, str) and v in CALIB_STATUS:
        return (esc(v), CALIB_STATUS[v])
    if scale is None or isinstance(v, (bool, str)) or num(v) is None:
        return fmt(v)
    if isinstance(v, int) and scale == 1:
        return str(v)
    return f"{num(v) * scale:.4g}"


def plain(cell):
    """The text of a table cell (drops the css class of a (text, class) pair)."""
    return cell[0] if isinstance(cell, tuple) else cell


def calib_table(key, rows):
    """The study's rows as a table: the columns of CALIB_COLUMNS, then any other key; a column with one value in
    every row (of several rows) is written once below the table instead."""
    spec = list(CALIB_COLUMNS.get(key, []))
    named = {k for k, _, _ in spec}
    for r in rows:
        for k, v in r.items():
            if k not in named and k not in CALIB_HIDDEN:
                spec.append((k, k, 1 if num(v) is not None else None))
                named.add(k)
    spec = [s for s in spec if any(s[0] in r for r in rows)]
    constant = []
    if len(rows) > 1:
        for s in spec[1:]:
            values = {json.dumps(r.get(s[0])) for r in rows}
            if len(values) == 1 and s[0] not in ("status", "sweep", "collision"):
                constant.append(s)
    shown = [s for s in spec if s not in constant]
    body = [[calib_cell(r.get(k), scale) if k in r else "–" for k, _, scale in shown] for r in rows]
    numeric = {i for i, (_, _, scale) in enumerate(shown) if scale is not None}
    text = table_html([h for _, h, _ in shown], body, numeric)
    if constant:
        same = "; ".join(f"{esc(h)} {plain(calib_cell(rows[0].get(k), scale))}" for k, h, scale in constant)
        text += f"<p class=\"sub\">In every row: {same}.</p>"
    return text
