"""OUT/'s files: which campaign stage writes each, the columns each CSV must hold, and the loader.

Every file the report reads is named in FILES (file -> the stage that writes it) and every CSV's required
columns in COLUMNS: both are declared here only. stages.json's "graph" (layout 2) names each stage's outputs
and, where present, overrides FILES."""
import fnmatch
import json
from pathlib import Path

import numpy as np

from .common import InputProblem, NotRun, num
from .tracking import record, tracked_json

STAGE_ORDER = ["shear", "band", "voxelize", "morph", "perm", "cells", "upscale", "kc", "rev", "block",
               "specimen_cells", "specimen", "crosschecks", "calibrate", "results", "report"]
REQUIRED = {  # file under OUT/ -> the stage that writes it (stages.json: written by the campaign itself)
    "shear/history.csv": "shear", "shear/profiles.csv": "shear", "shear/fabric.csv": "shear",
    "shear/summary.json": "shear", "shear/band.json": "shear", "cells.csv": "cells",
    "upscale.csv": "upscale", "anisotropy.csv": "upscale", "kc.json": "kc", "rev.csv": "rev",
    "block.csv": "block", "crosschecks.json": "crosschecks", "results.json": "results", "stages.json": None,
}
OPTIONAL = {"cells.json": "band", "shear/scene.json": "shear", "shear/compaction.json": "shear", "shear/profile_history.csv": "shear",
            "provenance.json": None, "calibrate.json": "calibrate", "fields/*.vti": "rev", "specimen.json": "specimen",
            "specimen_speed_*.csv": "specimen"}
FILES = {**REQUIRED, **OPTIONAL}
COLUMNS = {  # CSV -> the columns the report reads (a file without one of them is refused, exit 2)
    "shear/history.csv": ["strain", "stress_ratio", "friction_angle_deg", "mean_stress", "porosity",
                          "volumetric_strain", "coordination", "sliding_fraction"],
    "shear/profiles.csv": ["y"],  # and every other column, each drawn as a profile
    "shear/fabric.csv": ["angle_lo_deg", "angle_hi_deg", "initial", "band", "host"],
    "cells.csv": ["cell", "zone", "strain", "axis", "size", "porosity", "euler_26", "euler_6",
                  "surface_to_pore_volume", "k", "k_darcy", "converged", "percolating", "lbm_wall_s"],
    "upscale.csv": ["strain", "axis", "k_fem", "k_arithmetic", "k_geometric", "k_harmonic"],
    "anisotropy.csv": ["strain", "zone", "anisotropy_mean"],
    "block.csv": ["strain", "axis", "k_block"],  # header only when the campaign's block = false
    "rev.csv": ["cell", "zone", "strain", "axis", "edge_voxels", "edge_m", "edge_fraction", "normalized_dissipation"],
    # optional (the shear writes it with run.profile_every), checked when present
    "shear/profile_history.csv": ["step", "time", "strain", "platen_sigma_yy", "slab", "y", "sigma_yy"],
}
JSON_FILES = ["stages.json", "results.json", "kc.json", "crosschecks.json", "shear/summary.json", "shear/band.json"]


class Table:
    """Rows of a CSV file (Records of float, str or None) with its '# key: value' metadata lines."""

    def __init__(self, name, header, rows, meta):
        self.name, self.header, self.rows, self.meta = name, header, rows, meta

    def need_rows(self):
        if not self.rows:
            raise NotRun(f"{self.name} has no rows")

    def column(self, name, rows=None):
        return np.array([np.nan if num(r.get(name)) is None else num(r.get(name)) for r in (self.rows if rows is None else rows)])

    def where(self, **equal):
        return [r for r in self.rows if all(r.get(k) == v for k, v in equal.items())]

    def values(self, name):
        """The distinct values of a column, in order of appearance."""
        seen = []
        for r in self.rows:
            if r.get(name) not in seen:
                seen.append(r.get(name))
        return seen


def parse_field(text):
    if text == "":
        return None
    try:
        return float(text)
    except ValueError:
        return text


def read_table(path, name):
    header, rows, meta = [], [], {}
    with open(path, encoding="utf-8") as f:
        for line in f:
            s = line.strip()
            if not s:
                continue
            if s.startswith("#"):
                key, _, value = s[1:].partition(":")
                meta[key.strip()] = parse_field(value.strip())
            elif not header:
                header = [h.strip() for h in s.split(",")]
            else:
                values = {h: parse_field(v.strip()) for h, v in zip(header, s.split(","))}
                rows.append(record(values, name, row=len(rows) + 1))
    return Table(name, header, rows, meta)


class Campaign:
    """Everything the report reads from OUT/ (attributes named after the files' stems)."""

    def __init__(self, out):
        self.out = out
        self.notes = []  # observations on the inputs, listed in the report
        self.graph_outputs = {}  # file pattern -> stage, from stages.json's graph

    def stage_of(self, rel):
        """The stage that writes `rel` (stages.json's graph first, then FILES), or None."""
        for pattern, stage in self.graph_outputs.items():
            if fnmatch.fnmatch(rel, pattern):
                return stage
        for pattern, stage in FILES.items():
            if fnmatch.fnmatch(rel, pattern):
                return stage
        return None

    def source(self, rel):
        """'cells.csv (written by the cells stage)': what a note says of a file."""
        stage = self.stage_of(rel)
        return f"{rel} (written by the {stage} stage)" if stage else f"{rel} (written by the campaign)"


def stage_hint(out, stage, scene):
    where = f" --from {stage}" if stage else ""
    return f"run `shearperm reproduce {scene} -o {out}{where}`"


def guess_scene(out):
    try:
        return json.loads((out / "shear/summary.json").read_text()).get("scene") or "SCENE"
    except (OSError, ValueError, AttributeError):
        return "SCENE"


def check_required(out):
    missing = [rel for rel in REQUIRED if not (out / rel).is_file()]
    if not missing:
        return
    order = {s: i for i, s in enumerate(STAGE_ORDER)}
    first = min(missing, key=lambda rel: order.get(REQUIRED[rel], -1))
    raise InputProblem(f"{out / first}: missing; {stage_hint(out, REQUIRED[first], guess_scene(out))}")


def load_json(out, rel, optional=False):
    path = out / rel
    if optional and not path.is_file():
        return None
    try:
        return tracked_json(json.loads(path.read_text(encoding="utf-8")), rel)
    except (OSError, ValueError) as e:
        if optional:
            return {"unreadable": str(e)}
        raise InputProblem(f"{path}: unreadable ({e}); {stage_hint(out, REQUIRED.get(rel), guess_scene(out))}")


def load_csv(out, rel, stage):
    try:
        t = read_table(out / rel, rel)
    except (OSError, UnicodeDecodeError) as e:
        raise InputProblem(f"{out / rel}: unreadable ({e}); {stage_hint(out, stage, guess_scene(out))}")
    missing = [col for col in COLUMNS.get(rel, []) if col not in t.header]
    if missing:
        s = "s" if len(missing) > 1 else ""
        raise InputProblem(f"{out / rel}: no column{s} {', '.join(missing)} (the report reads it; the header has "
                           f"{len(t.header)} columns); {stage_hint(out, stage, guess_scene(out))}")
    return t


def graph_outputs(stages):
    """file pattern -> stage from stages.json's graph (layout 2), {} for the old layout."""
    out = {}
    for node in stages.get("graph") or [] if isinstance(stages.get("graph"), list) else []:
        if isinstance(node, dict) and isinstance(node.get("name"), str):
            for rel in node.get("outputs") or []:
                if isinstance(rel, str):
                    out[rel.rstrip("/")] = node["name"]
    return out


def load_campaign(out):
    check_required(out)
    c = Campaign(out)
    for rel in JSON_FILES:
        setattr(c, Path(rel).stem, load_json(out, rel))
    for rel in JSON_FILES:
        if not isinstance(getattr(c, Path(rel).stem), dict):
            raise InputProblem(f"{out / rel}: not a JSON object; {stage_hint(out, REQUIRED[rel], guess_scene(out))}")
    c.graph_outputs = graph_outputs(c.stages)
    table = c.stages.get("stages") if isinstance(c.stages.get("stages"), dict) else {}
    if not c.graph_outputs and "cells" not in table and "perm" in table:
        c.graph_outputs["cells.csv"] = "perm"  # an older campaign: its perm stage wrote cells.csv
    for rel in COLUMNS:
        if rel in REQUIRED:
            setattr(c, Path(rel).stem, load_csv(out, rel, c.stage_of(rel)))
    waves = "shear/profile_history.csv"
    c.profile_history = load_csv(out, waves, c.stage_of(waves)) if (out / waves).is_file() else None
    c.cells_json = load_json(out, "cells.json", optional=True)
    c.scene = load_json(out, "shear/scene.json", optional=True)
    c.provenance = load_json(out, "provenance.json", optional=True)
    c.calibrate = load_json(out, "calibrate.json", optional=True)
    c.specimen = load_json(out, "specimen.json", optional=True)  # a campaign before the specimen stage has none
    c.fields = sorted((out / "fields").glob("*.vti")) if (out / "fields").is_dir() else []
    return c
