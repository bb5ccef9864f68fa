"""HTML tables: the run (provenance.json), the headline numbers (results.json), cross-checks, stages."""
import datetime

import numpy as np

from .common import DARCY, PAPER_LAST_STRAIN, esc, fmt, num
from .data import axes_of, d50_of, paper, rev_voxel, strains_of
from .loading import STAGE_ORDER

def table_html(header, rows, numeric=None):
    """rows: lists of already-escaped cell strings, or (text, css class) pairs."""
    numeric = numeric or set()
    out = ["<table><tr>" + "".join(f"<th>{esc(h)}</th>" for h in header) + "</tr>"]
    for row in rows:
        cells = []
        for i, cell in enumerate(row):
            text, cls = cell if isinstance(cell, tuple) else (cell, "n" if i in numeric else "")
            cells.append(f"<td class=\"{cls}\">{text}</td>" if cls else f"<td>{text}</td>")
        out.append("<tr>" + "".join(cells) + "</tr>")
    return "\n".join(out + ["</table>"])


def within_cell(w):
    if w is True:
        return ("within", "ok")
    if w is False:
        return ("outside", "bad")
    return "–"


def not_run(reason):
    return f"<p class=\"notrun\">not run: {esc(reason)}</p>"


def provenance_rows(c):
    p = c.provenance if isinstance(c.provenance, dict) else {}
    s = c.summary
    libs = p.get("libraries")
    if isinstance(libs, dict):
        libs = ", ".join(f"{k} {v}" for k, v in libs.items())
    rows = [("scene", s.get("scene") or p.get("scene")), ("grains", s.get("grains") or p.get("grains")),
            ("commit", p.get("commit")), ("compiler", p.get("compiler")), ("libraries", libs),
            ("machine", machine_text(p.get("machine"))), ("threads", threads_text(p.get("threads"), s.get("threads"))),
            ("date", p.get("date") or results_date(c))]
    rows += [(k, nested_text(v)) for k, v in p.items() if k not in {r[0] for r in rows} | {"libraries", "unreadable"}]
    rows += campaign_facts(c)
    return [(esc(k), fmt(v) if v not in (None, "") else "unknown") for k, v in rows]


def nested_text(v):
    """A provenance value as text: objects as 'key value, …', lists joined, numbers and text as they are."""
    if isinstance(v, dict):
        return ", ".join(f"{k} {nested_text(x)}" for k, x in v.items() if x not in (None, "")) or None
    if isinstance(v, list):
        return ", ".join(str(nested_text(x)) for x in v) or None
    return v


def machine_text(m):
    """provenance.json machine {cpu, cores, system} as 'AMD EPYC 7B13, 16 cores, Linux 6.1.0' (or as written)."""
    if not isinstance(m, dict):
        return m
    parts = [str(m["cpu"]) if m.get("cpu") else None, f"{fmt(m['cores'])} cores" if num(m.get("cores")) else None,
             str(m["system"]) if m.get("system") else None]
    rest = nested_text({k: v for k, v in m.items() if k not in ("cpu", "cores", "system")})
    return ", ".join(x for x in parts + [rest] if x) or None


def threads_text(t, summary_threads):
    """provenance.json threads {shear, workers} as 'shear 2, workers 16'; else the shear run's own count."""
    if isinstance(t, dict):
        return nested_text({k: fmt(v) if num(v) is not None else v for k, v in t.items()})
    return t if t not in (None, "") else summary_threads


def results_date(c):
    try:
        t = (c.out / "results.json").stat().st_mtime
    except OSError:
        return None
    return datetime.datetime.fromtimestamp(t).strftime("%Y-%m-%d %H:%M (results.json written)")


def campaign_facts(c):
    strains = strains_of(c)
    facts = [("strains", ", ".join(f"{100 * s:g}%" for s in strains) or None),
             ("unit cells", len({r["cell"] for r in c.cells.rows}) or None),
             ("flow axes", ", ".join(axes_of(c)) or None)]
    sizes = c.cells.column("size")
    if np.isfinite(sizes).any():
        facts.append(("cell edge", f"{1e3 * np.nanmedian(sizes):g} mm"))
    vox = rev_voxel(c)
    if vox:
        facts.append(("voxel edge (from rev.csv)", f"{1e3 * vox:.3g} mm"))
    d50 = d50_of(c)
    if d50:
        facts.append(("D50", f"{1e3 * d50:.3g} mm"))
    return facts


def headline_html(c):
    rows = []
    for e in c.results.get("headline", []) or []:
        if not isinstance(e, dict):
            continue
        tol = tolerance_text(e.get("low"), e.get("high"))
        rows.append([esc(e.get("name", "?")), esc(e.get("what", "")) or "–", fmt(e.get("value")), fmt(e.get("paper")),
                     tol, within_cell(e.get("within"))])
    text = table_html(["quantity", "what", "this run", "paper", "tolerance low – high", "verdict"], rows, {2, 3, 4})
    n_in = sum(1 for e in c.results.get("headline", []) if isinstance(e, dict) and e.get("within") is True)
    n_out = sum(1 for e in c.results.get("headline", []) if isinstance(e, dict) and e.get("within") is False)
    text = f"<p>{n_in} within the paper's tolerance, {n_out} outside; rows without a paper value are listed for reference.</p>" + text
    return text + closest_html(c) + tolerance_note(c)


def tolerance_text(lo, hi):
    lo, hi = num(lo), num(hi)
    if lo is not None and hi is not None:
        return f"{fmt(lo)} – {fmt(hi)}"
    if lo is not None:
        return f"≥ {fmt(lo)}"
    return f"≤ {fmt(hi)}" if hi is not None else "–"


def closest_html(c):
    rows = []
    for key, what in (("closest_average_to_fem", "FEM upscaling"), ("closest_average_to_block", "direct LBM of the block")):
        e = c.results.get(key)
        if not isinstance(e, dict):
            rows.append([esc(what), "–", "–", "–", "not run"])
            continue
        counts = e.get("counts") if isinstance(e.get("counts"), dict) else {}
        rows.append([esc(what), ", ".join(f"{esc(k)} {fmt(v)}" for k, v in counts.items()) or "–",
                     fmt(e.get("most_often")), fmt(e.get("paper")), within_cell(e.get("within"))])
    return "<h3>Which average is closest</h3>" + table_html(
        ["against", "times each average was closest", "most often", "paper", "verdict"], rows)


def tolerance_note(c):
    t = c.results.get("tolerances")
    last = num(c.results.get("last_strain"))
    parts = []
    if last is not None:
        parts.append(f"Band/host numbers are taken at this run's last strain, {100 * last:g}%"
                     + (f" (the paper's are at {100 * PAPER_LAST_STRAIN:g}%)." if abs(last - PAPER_LAST_STRAIN) > 1e-9 else "."))
    if t:
        parts.append(f"Tolerances: {esc(t)}.")
    return f"<p class=\"sub\">{' '.join(parts)}</p>" if parts else ""


def crosscheck_html(c):
    x = c.crosschecks
    parts = []
    for key, title, render in (("openvdb", "OpenVDB voxelizer against the seed fill", openvdb_table),
                               ("cgal", "CGAL surface area against the Crofton estimate", cgal_table),
                               ("openfoam", "OpenFOAM against the LBM", openfoam_table)):
        parts.append(f"<h3>{esc(title)}</h3>")
        e = x.get(key)
        if e is None:
            parts.append(not_run("not requested in the campaign's crosschecks list"))
        elif isinstance(e, dict) and "skipped" in e:
            parts.append(not_run(e["skipped"]))
        else:
            parts.append(render(e, c) if render is openfoam_table else render(e))
    return "\n".join(parts)


SPECIMEN_COLUMNS = [("k_fem", "FEM of the cell grid"), ("k_arithmetic", "arithmetic"), ("k_geometric", "geometric"),
                    ("k_harmonic", "harmonic"), ("k_layers_kc", "layers, Kozeny-Carman"), ("k_rows", "cell rows")]


def specimen_html(c):
    """specimen.json's table: each direct k in darcy beside what the paper's method and the layer models make of
    the same box, each with its ratio to the direct k."""
    spec = c.specimen
    if not isinstance(spec, dict):
        return not_run(f"{c.source('specimen.json')} is missing (a campaign before the specimen stage)")
    if not spec.get("on"):
        return not_run("the specimen stage is off ([campaign] specimen = false)")
    rows = []
    for r in spec.get("rows", []):
        kd = num(r.get("k_direct"))
        if not kd:
            continue
        cells = [f"{esc(r.get('axis'))} ({'across' if r.get('axis') == 'y' else 'along'} the band)",
                 f"{kd / DARCY:,.0f}" + ("" if r.get("direct_converged") else " (not converged)")]
        for key, _ in SPECIMEN_COLUMNS:
            v = num(r.get(key))
            cells.append("–" if v is None else f"{v / DARCY:,.0f} ({v / kd:.3f})")
        rows.append(cells)
    layers = "; the layer model in series across the band, in parallel along it"
    return (f"<p>The whole specimen between the platens at {100 * (num(spec.get('strain')) or 0):.0f}% strain, voxel "
            f"{1e3 * (num(spec.get('voxel')) or 0):.2f} mm, τ {esc(spec.get('tau'))}, porosity {fmt(num(spec.get('porosity')))}, "
            f"a grid of {esc('×'.join(str(n) for n in spec.get('cells', [])))} cells (specimen.json). k in darcy; in parentheses, over the "
            f"direct LBM{layers}.</p>"
            + table_html(["flow", "direct LBM"] + [label for _, label in SPECIMEN_COLUMNS], rows, numeric=set(range(1, 8))))


def openvdb_table(rows):
    rows = rows if isinstance(rows, list) else []
    out = []
    for r in rows:
        v, d = num(r.get("voxels")), num(r.get("voxels_differing"))
        out.append([fmt(r.get("cell")), f"{100 * num(r['strain']):g}%" if num(r.get("strain")) is not None else "–",
                    fmt(r.get("voxels")), fmt(r.get("voxels_differing")), fmt(d / v if v and d is not None else None)])
    return table_html(["cell", "strain", "voxels", "voxels differing", "fraction differing"], out, {2, 3, 4})


def cgal_table(rows):
    rows = rows if isinstance(rows, list) else []
    out = [[fmt(r.get("cell")), fmt(r.get("zone")), strain_text(r.get("strain")), fmt(r.get("area_cgal")),
            fmt(r.get("area_crofton")), fmt(r.get("crofton_over_cgal"))] for r in rows]
    return table_html(["cell", "zone", "strain", "area CGAL (m²)", "area Crofton (m²)", "Crofton / CGAL"], out, {3, 4, 5})


def openfoam_table(e, c):
    e = e if isinstance(e, dict) else {}
    p = paper(c, "k_band_over_host_y", quiet=True)
    paper_ratio = tolerance_text(p.get("low"), p.get("high")) if p else "– (results.json has no k_band_over_host_y)"
    cells = e.get("cells") if isinstance(e.get("cells"), list) else []
    out = [[fmt(r.get("cell")), fmt(r.get("zone")), strain_text(r.get("strain")), fmt(r.get("axis")),
            fmt(r.get("k_lbm")), fmt(r.get("k_openfoam")), fmt(r.get("lbm_over_openfoam")),
            fmt(r.get("converged")), fmt(r.get("wall_s"))] for r in cells]
    text = table_html(["cell", "zone", "strain", "axis", "k LBM (m²)", "k OpenFOAM (m²)", "LBM / OpenFOAM",
                       "OpenFOAM converged", "OpenFOAM wall (s)"], out, {4, 5, 6, 8})
    bh = e.get("band_over_host") if isinstance(e.get("band_over_host"), dict) else {}
    text += table_html(["k band / host", "LBM", "OpenFOAM", "paper (LBM, along y)"],
                       [["ratio", fmt(bh.get("lbm")), fmt(bh.get("openfoam")), paper_ratio]], {1, 2})
    return text


def strain_text(v):
    return f"{100 * num(v):g}%" if num(v) is not None else "–"


def stage_names(stages, graph=None):
    """The stages of the table in the graph's order (else the campaign's), unknown ones last."""
    order = [n.get("name") for n in graph if isinstance(n, dict)] if isinstance(graph, list) and graph else STAGE_ORDER
    return [s for s in order if s in stages] + [s for s in stages if s not in order]


def stages_html(c):
    stages = c.stages.get("stages") if isinstance(c.stages.get("stages"), dict) else {}
    if not stages:
        return not_run("stages.json lists no stage")
    rows, total = [], 0.0
    for name in stage_names(stages, c.stages.get("graph")):
        e = stages[name] if isinstance(stages[name], dict) else {}
        w = num(e.get("wall_s"))
        total += w or 0.0
        rows.append([esc(name), fmt(e.get("status")), fmt(e.get("done")), fmt(w), hms(w), fmt(e.get("jobs_run")),
                     fmt(e.get("jobs_reused")), fmt(e.get("fingerprint")), fmt(e.get("why"))])
    rows.append([("<b>total</b>", ""), "", "", (f"<b>{fmt(total)}</b>", "n"), (f"<b>{hms(total)}</b>", "n"), "", "", "", ""])
    lbm = c.cells.column("lbm_wall_s")
    notes = []
    if np.isfinite(lbm).any():
        notes.append(f"Summed single-core wall time of the cells' LBM solves (cells.csv lbm_wall_s): {fmt(np.nansum(lbm))} s.")
    if num(c.summary.get("wall_s")) is not None:
        notes.append(f"The shear run's own wall time (shear/summary.json): {fmt(c.summary['wall_s'])} s "
                     f"({hms(c.summary['wall_s'])}).")
    note = f"<p class=\"sub\">{' '.join(notes)}</p>" if notes else ""
    return table_html(["stage", "status (last invocation)", "done", "wall (s)", "h:mm:ss", "jobs run", "jobs reused",
                       "fingerprint", "why it ran"], rows, {3, 4, 5, 6}) + note


def hms(seconds):
    s = num(seconds)
    if s is None:
        return "–"
    s = int(round(s))
    return f"{s // 3600}:{s % 3600 // 60:02d}:{s % 60:02d}"
