"""Drawing helpers shared by the figures: figure frames, the paper's values, zone statistics, legends."""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .common import PAPER, ZONE_COLOR, ZONES, num, skey  # noqa: E402


def new_fig(nrows, ncols, width, height, **kw):
    fig, axes = plt.subplots(nrows, ncols, figsize=(width, height), constrained_layout=True, squeeze=False, **kw)
    return fig, axes


def strain_axis(ax, label="shear strain γ (%)"):
    ax.set_xlabel(label)
    ax.grid(alpha=0.3)


def paper_level(ax, entry, scale=1.0, label="paper", transform=None):
    """The paper's value as a dashed horizontal line with its tolerance band shaded."""
    if not entry or num(entry.get("paper")) is None:
        return
    f = transform or (lambda v: v * scale)
    ax.axhline(f(num(entry["paper"])), ls="--", lw=1.2, label=label, **PAPER)
    lo, hi = num(entry.get("low")), num(entry.get("high"))
    if lo is not None and hi is not None:
        ax.axhspan(f(lo), f(hi), color="black", alpha=0.07, lw=0)


def paper_point(ax, x, entry, label="paper", scale=1.0, xerr=None, transform=None, marker="*", tag=None):
    """The paper's value at strain x (%) with its tolerance as a y error bar (`tag`: a word written beside it)."""
    if not entry or num(entry.get("paper")) is None:
        return
    f = transform or (lambda v: v * scale)
    y = f(num(entry["paper"]))
    lo, hi = num(entry.get("low")), num(entry.get("high"))
    yerr = None if lo is None or hi is None else [[max(y - f(lo), 0)], [max(f(hi) - y, 0)]]
    ax.errorbar([x], [y], yerr=yerr, xerr=xerr, fmt=marker, ms=12 if marker == "*" else 8, capsize=4, label=label, **PAPER)
    if tag:
        ax.annotate(tag, (x, y), xytext=(-8, 0), textcoords="offset points", ha="right", va="center", fontsize=8,
                    bbox=dict(facecolor="white", alpha=0.75, lw=0, pad=1))


def finite_xy(x, y):
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    ok = np.isfinite(x) & np.isfinite(y)
    return x[ok], y[ok]


def zone_stats(table, rows, quantity, strains):
    """Per zone: (strains %, mean, min, max) of a quantity over the zone's cells at each strain."""
    out = {}
    for zone in ZONES:
        means, lows, highs, xs = [], [], [], []
        for s in strains:
            v = table.column(quantity, [r for r in rows if r.get("zone") == zone and skey(r["strain"]) == s])
            v = v[np.isfinite(v)]
            if v.size:
                xs.append(s * 100), means.append(v.mean()), lows.append(v.min()), highs.append(v.max())
        if xs:
            out[zone] = tuple(np.array(a) for a in (xs, means, lows, highs))
    return out


def draw_zone_stats(ax, stats, scale=1.0, step=0.0):
    """Mean per zone with min/max whiskers, zones offset by `step` % of strain so whiskers do not overlap."""
    for i, (zone, (x, m, lo, hi)) in enumerate(stats.items()):
        dx = (i - 1.5) * step
        ax.errorbar(x + dx, m * scale, yerr=[(m - lo) * scale, (hi - m) * scale], fmt="o-", ms=4, capsize=3,
                    color=ZONE_COLOR.get(zone), label=zone)


def zone_step(strains):
    """The strain offset (%) between zones' markers: a small fraction of the strain range."""
    return 0.06 * max(1.0, 100 * (strains[-1] - strains[0]) / 4) if strains else 0.0


def unique_legend(axes, skip=()):
    handles, labels = [], []
    for a in axes:
        for h, lab in zip(*a.get_legend_handles_labels()):
            if lab not in labels and lab not in skip:
                handles.append(h), labels.append(lab)
    return handles, labels


def bottom_legend(fig, handles, ncol=6):
    labels = [h.get_label() for h in handles]
    fig.legend(handles, labels, loc="upper center", ncol=min(ncol, len(labels)), fontsize=8, bbox_to_anchor=(0.5, -0.01))
