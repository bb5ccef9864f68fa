"""Numbers, table cells, constants and the two exceptions every module uses."""
import html
import math

import numpy as np

DARCY = 9.869233e-13  # m² per darcy
# The strain at which the paper states its band/host values (12%). No campaign file holds it: it is the one
# paper number the report itself knows, named here only.
PAPER_LAST_STRAIN = 0.12
ZONES = ["shear band", "upper transition", "lower transition", "host matrix"]
ZONE_COLOR = {"shear band": "tab:red", "upper transition": "tab:orange", "lower transition": "tab:blue",
              "host matrix": "tab:green"}
PAPER = dict(color="black", zorder=5)
DPI = 110


class InputProblem(Exception):
    """A required input is missing or unreadable: the one line printed before exit 2."""


class NotRun(Exception):
    """A figure or table cannot be drawn from these inputs; the reason goes into the report."""


def num(v):
    """v as a finite float, else None (None, NaN, inf, text, lists)."""
    if isinstance(v, bool) or v is None:
        return None
    try:
        f = float(v)
    except (TypeError, ValueError):
        return None
    return f if math.isfinite(f) else None


def fnan(v):
    """v as a finite float, else NaN (for plotting: matplotlib leaves NaN points out)."""
    f = num(v)
    return np.nan if f is None else f


def esc(v):
    return html.escape(str(v))


def fmt(v, digits=4):
    """A table cell: finite numbers with `digits` significant digits, '–' for anything else."""
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, str):
        return html.escape(v) if v else "–"
    f = num(v)
    if f is None:
        return "–"
    if f == int(f) and abs(f) < 1e6 and isinstance(v, int):
        return str(int(f))
    if f != 0 and (abs(f) >= 1e5 or abs(f) < 1e-3):
        return f"{f:.{digits - 1}e}"
    return f"{f:.{digits}g}"


def skey(strain):
    """A strain rounded for grouping rows of different files."""
    return round(float(strain), 6)


def pct(values):
    return np.asarray(values, dtype=float) * 100.0
