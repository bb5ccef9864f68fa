"""Attribution of the campaign's misses: one row per headline number, one column per cause, each
cell the change of the seed mean when that cause alone is changed, with its seed scatter.

Each cause is a pair of seed ensembles (`shearperm reproduce SCENE --seeds 1-5 -o ENS`) that differ
in that cause only: the campaign's reference (its defaults) and the alternative. For each headline
row the change is mean(alternative) - mean(reference), its standard error
sqrt(s_a^2/n_a + s_r^2/n_r) (the two ensembles' seeds are independent packings), and Welch's t test
says whether the change stands out of the seed scatter (p < 0.05: marked *). A cause that does not
touch a row (e.g. the voxel for the compaction's porosity) gives the same value seed by seed when the
two ensembles share that stage; it is shown as a dash.

Usage: /usr/bin/python3 bench/attribution.py REFERENCE_ENS --cause "gradation: log-normal=ENS"
       [--same-shears "voxel: 0.05 mm=ENS" ...] [--json REFERENCE_ENS/attribution.json] [--overlap]
A cause run on the reference's own shears (bench/same_shears.sh: the same seeds' sheared grains,
another campaign setting) is given as --same-shears "LABEL=ENS": its changes are paired over the
seeds both hold (it may hold a subset of the reference's): the mean of the seeds' differences, its
standard error sd(d)/sqrt(n) and the paired t test; a row it does not reach (the reference's values
on those seeds) is a dash. The columns: the --cause ensembles, then the --same-shears ones, each in
the order given.
REFERENCE_ENS and each ENS are ensemble directories holding ensemble.json. Prints the Markdown table
of docs/validation.md ("Attribution of the misses"); each row also says whether the reference
ensemble's 95% interval holds the paper's value. --json REFERENCE_ENS/attribution.json puts the table
in the ensemble's report too (`shearperm ensemble REFERENCE_ENS --seeds ...` or report/ensemble.py).
Each cause's entry in the JSON also says whether each ensemble's mean lies in the other's 95%
interval (`means_within_each_others_ci95`, the test of "the same statistics" for a change that
should not move them, such as another contact kernel); --overlap marks those cells ≈ in the table.
"""
import argparse
import json
import math
import pathlib
import sys

from scipy import stats

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from ensemble_table import load, num as fmt  # noqa: E402  one reader and one number format for both tables


def rows_of(ens):
    """The ensemble's rows by name, each with its values by seed ("by_seed")."""
    e = load(ens)
    seeds = e.get("seeds") or list(range(1, 1 + max((len(r["values"]) for r in e["rows"]), default=0)))
    rows = {r["name"]: r for r in e["rows"]}
    for r in rows.values():
        r["by_seed"] = dict(zip(seeds, r["values"]))
    return rows


def paired_values(ref, alt):
    """[(ref, alt)] of the seeds both rows hold a value for."""
    return [(ref["by_seed"][s], v) for s, v in alt["by_seed"].items() if v is not None and ref["by_seed"].get(s) is not None]


def change(ref, alt, paired=False):
    """(delta, standard error, p) of alt's mean minus ref's (Welch), or of the seeds' differences
    when `paired`; None where either lacks it."""
    if ref is None or alt is None or ref.get("mean") is None or alt.get("mean") is None:
        return None
    if paired:
        d = [a - r for r, a in paired_values(ref, alt)]
        if not d:
            return None
        if all(x == 0 for x in d):
            return 0.0, 0.0, 1.0  # the same values seed by seed: the cause does not reach this row
        n = len(d)
        mean = sum(d) / n
        sd = math.sqrt(sum((x - mean) ** 2 for x in d) / (n - 1)) if n > 1 else float("nan")
        p = stats.ttest_1samp(d, 0.0).pvalue if n > 1 and sd > 0 else float("nan")
        return mean, sd / math.sqrt(n), p
    delta = alt["mean"] - ref["mean"]
    na, nr = alt["n"], ref["n"]
    sa, sr = alt.get("std") or 0.0, ref.get("std") or 0.0
    se = math.sqrt(sa * sa / na + sr * sr / nr) if na > 0 and nr > 0 else float("nan")
    pairs = paired_values(ref, alt)
    if alt["values"] == ref["values"] or (pairs and len(pairs) == len([v for v in alt["values"] if v is not None]) and all(a == r for r, a in pairs)):
        return 0.0, 0.0, 1.0  # the same values seed by seed: the cause does not reach this row (e.g. the compaction, for a shear setting)
    a = [v for v in alt["values"] if v is not None]
    r = [v for v in ref["values"] if v is not None]
    p = stats.ttest_ind(a, r, equal_var=False).pvalue if len(a) > 1 and len(r) > 1 else float("nan")
    return delta, se, p


def within_each_others_ci95(ref, alt):
    """Whether alt's mean lies in ref's 95% interval and ref's in alt's (None where one lacks it)."""
    if ref is None or alt is None or not ref.get("ci95") or not alt.get("ci95") or ref.get("mean") is None or alt.get("mean") is None:
        return None
    return ref["ci95"][0] <= alt["mean"] <= ref["ci95"][1] and alt["ci95"][0] <= ref["mean"] <= alt["ci95"][1]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("reference")
    ap.add_argument("--cause", action="append", default=[], help='"LABEL=ENS": an ensemble that differs from the reference in that cause alone')
    ap.add_argument("--same-shears", action="append", default=[],
                    help='"LABEL=ENS": a cause run on the reference\'s own shears (bench/same_shears.sh), paired seed by seed')
    ap.add_argument("--json")
    ap.add_argument("--overlap", action="store_true", help="mark ≈ where each mean lies in the other's 95%% interval")
    args = ap.parse_args()
    ref = rows_of(args.reference)
    causes, given = [], []
    for c, paired in [(c, False) for c in args.cause] + [(c, True) for c in args.same_shears]:
        label, sep, ens = c.rpartition("=")
        if not sep or not label:
            sys.exit(f"{'--same-shears' if paired else '--cause'} {c!r}: expected LABEL=ENSEMBLE_DIR")
        causes.append((label, rows_of(ens), paired))
        given.append(c)
    header = "| quantity | paper | reference: mean ± sd (n) | paper in its 95% interval | " + " | ".join(label for label, _, _ in causes) + " |"
    lines = [header, "|" + "---|" * (4 + len(causes))]
    out = []
    for name, r in ref.items():
        if r.get("mean") is None:
            continue
        cells, row = [], {"name": name, "what": r.get("what"), "paper": r.get("paper"), "mean": r["mean"], "std": r.get("std"), "n": r["n"],
                          "paper_in_ci95": r.get("paper_in_ci95"), "causes": {}}
        for label, alt, paired in causes:
            ch = change(r, alt.get(name), paired)
            if ch is None:
                cells.append("n/a")
                continue
            delta, se, p = ch
            overlap = within_each_others_ci95(r, alt.get(name))
            row["causes"][label] = {"delta": delta, "se": se, "p": p, "paired": paired, "means_within_each_others_ci95": overlap}
            mark = " ≈" if args.overlap and overlap else ""
            cells.append("—" if delta == 0 and se == 0 else f"{fmt(delta)} ± {fmt(se)}{' *' if p < 0.05 else ''}{mark}")
        inside = {True: "yes", False: "no"}.get(r.get("paper_in_ci95"), "–")
        paper = fmt(r["paper"]) if r.get("paper") is not None else "–"
        lines.append(f"| {r.get('what') or name} | {paper} | {fmt(r['mean'])} ± {fmt(r.get('std') or 0)} ({r['n']}) | {inside} | " + " | ".join(cells) + " |")
        out.append(row)
    print("\n".join(lines))
    if args.json:
        pathlib.Path(args.json).write_text(json.dumps({"reference": args.reference, "causes": [label for label, _, _ in causes],
                                                       "ensembles": {label: c.rpartition("=")[2] for (label, _, _), c in zip(causes, given)},
                                                       "rows": out}, indent=1) + "\n")


if __name__ == "__main__":
    main()
