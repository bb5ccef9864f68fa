"""Questions asked of a loaded campaign: its strains, axes and cells, the paper's values of results.json."""
import numpy as np

from .common import fmt, num, skey
from .tracking import note_missing


def paper(c, name, quiet=False):
    """The results.json headline entry `name` as {value, paper, low, high, within}, or None. While a figure
    draws, an entry without a paper value is noted (quiet: not)."""
    for e in c.results.get("headline", []) or []:
        if isinstance(e, dict) and dict.get(e, "name") == name:
            if num(dict.get(e, "paper")) is None and not quiet:
                note_missing("results.json", f"headline {name} has no paper value")
            return dict(e)  # a plain copy: its nulls are said once, above, not again by the tracking
    if not quiet:
        note_missing("results.json", f"no headline entry {name}")
    return None


def paper_value(c, name):
    e = paper(c, name)
    return num(dict.get(e, "paper")) if e else None


def paper_range(c, name, scale=1.0, unit="", digits=3):
    """The paper's value of `name` as caption text: '33.6°' (unit '°'), or a statement that results.json has none."""
    v = paper_value(c, name)
    if v is None:
        return f"(no paper value for {name} in results.json)"
    return f"{v * scale:.{digits}g}{unit}"


def paper_bounds_text(c, name, scale=1.0, unit="", sep="–"):
    """'2–2.5' from the entry's low and high (the paper's range), or a statement that results.json has none."""
    e = paper(c, name)
    lo, hi = (num(dict.get(e, k)) for k in ("low", "high")) if e else (None, None)
    if lo is None or hi is None:
        return f"(no paper range for {name} in results.json)"
    return f"{lo * scale:g}{sep}{hi * scale:g}{unit}"


def summary_paper(c, section, key):
    """The shear/summary.json `section`.paper.`key` value (e.g. compaction, mean_stress), noted when absent."""
    s = c.summary.get(section)
    p = dict.get(s, "paper") if isinstance(s, dict) else None
    v = num(dict.get(p, key)) if isinstance(p, dict) else None
    if v is None:
        note_missing("shear/summary.json", f"{section}.paper.{key} is absent")
    return v


def d50_of(c):
    b = c.band
    t, td = num(b.get("thickness")), num(b.get("thickness_d50"))
    if t and td:
        return t / td
    try:
        return num(c.scene["packing"]["d50"])
    except (TypeError, KeyError):
        return None


def strains_of(c):
    return sorted({skey(r["strain"]) for r in c.cells.rows if num(r.get("strain")) is not None})


def axes_of(c):
    return [a for a in c.cells.values("axis") if isinstance(a, str)]


def morph_rows(c):
    """One cells.csv row per cell and strain (the morphology does not depend on the axis)."""
    axes = axes_of(c)
    return c.cells.where(axis=axes[0]) if axes else c.cells.rows


def block_cell_ids(c):
    """The cells of the 3 x 3 band block: from cells.json, else every cell outside the host matrix."""
    cells = c.cells_json.get("cells") if isinstance(c.cells_json, dict) else None
    if isinstance(cells, list):
        ids = {num(e.get("id")) for e in cells if isinstance(e, dict) and list(e.get("block", [-1]))[:1] != [-1]}
        ids.discard(None)
        if ids:
            return ids
    return {num(r["cell"]) for r in c.cells.rows if r.get("zone") != "host matrix"}


def kc_factor(phi):
    phi = np.asarray(phi, dtype=float)
    return phi ** 3 / (1.0 - phi) ** 2


def rev_voxel(c):
    """The campaign's voxel edge (m) as rev.csv's edge_m / edge_voxels, else None."""
    vox = c.rev.column("edge_m") / c.rev.column("edge_voxels")
    vox = vox[np.isfinite(vox) & (vox > 0)]
    return float(np.median(vox)) if vox.size else None


def cell_at(c, centre):
    """(id text, zone) of the cells.json cell centred at `centre` (m), else (None, None)."""
    cells = c.cells_json.get("cells") if isinstance(c.cells_json, dict) else None
    for e in cells if isinstance(cells, list) else []:
        ce = e.get("centre") if isinstance(e, dict) else None
        size = num(e.get("size")) if isinstance(e, dict) else None
        if isinstance(ce, list) and len(ce) == 3 and size and all(
                num(a) is not None and abs(num(a) - b) < 1e-3 * size for a, b in zip(ce, centre)):
            return fmt(e.get("id")), str(e.get("zone", "zone unknown"))
    return None, None
