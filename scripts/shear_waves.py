#!/usr/bin/python3
"""The shear's compression waves, measured from a run directory of `shearperm shear`.

Reads RUN/history.csv (interval means) and RUN/profile_history.csv (instantaneous slab profiles,
written when the scene sets run.profile_every) and prints one JSON object:

  history   - over the strain window: mean, standard deviation and range of Eq. 3's sigma_yy and of
              the platen's sigma_yy; the dominant period of Eq. 3's sigma_yy (FFT of the rows);
              the same of |sigma_xy| and the stress ratio, and how much of sigma_yy's swing follows
              the shear stress's (their correlation; the part that does not follow);
  profiles  - over the same window: the dominant period of the slab-mean sigma_yy, its amplitude
              per slab (the mode shape: near zero at a stress-held platen, largest at the fixed
              one for a quarter-wave mode), the time-mean profile, its spread, linear trend and
              scatter over the slabs inside the margins, what one instant shows (the bottom
              third's sigma_yy minus the top third's), the kinetic energy density of v_y per slab;
  waves     - the servo's P-wave speed c_p (median), the free height H, the one-way transit H/c_p,
              the round trip 2H/c_p and the quarter-wave period 4H/c_p of a column fixed at one end
              and stress-held at the other (Kolsky, Stress waves in solids, 1963, ch. 4).

  --figure F.png draws the space-time map of sigma_yy / sigma* - 1 and the mode shape.

Usage: /usr/bin/python3 scripts/shear_waves.py RUN [--from 0.10] [--to 0.20] [--figure F.png]
"""
import argparse
import json
import math
import pathlib
import sys

import numpy as np


def read_csv(path):
    lines = [l for l in path.read_text().splitlines() if l and not l.startswith("#")]
    names = lines[0].split(",")
    data = np.array([[float(v) for v in l.split(",")] for l in lines[1:]])
    return {n: data[:, k] for k, n in enumerate(names)}


def meta(path, key):
    for line in path.read_text().splitlines():
        if line.startswith("# " + key + ":"):
            return float(line.split(":", 1)[1])
    return math.nan


def dominant_period(t, x):
    """The period of the largest non-zero FFT peak of x(t) (uniform t), linear trend removed."""
    if len(x) < 8:
        return math.nan
    x = x - np.polyval(np.polyfit(t, x, 1), t)
    spectrum = np.abs(np.fft.rfft(x * np.hanning(len(x))))
    freq = np.fft.rfftfreq(len(x), d=(t[-1] - t[0]) / (len(t) - 1))
    k = 1 + int(np.argmax(spectrum[1:]))
    return 1.0 / freq[k]


def stats(x):
    return {"mean": float(np.mean(x)), "std": float(np.std(x)), "std_over_mean": float(np.std(x) / np.mean(x)),
            "min": float(np.min(x)), "max": float(np.max(x))}


def history_part(h, lo, hi):
    w = (h["strain"] >= lo) & (h["strain"] <= hi)
    out = {"rows": int(w.sum()), "sigma_yy": stats(h["sigma_yy"][w]), "platen_sigma_yy": stats(h["platen_sigma_yy"][w])}
    out["sigma_yy_period_s"] = dominant_period(h["time"][w], h["sigma_yy"][w])
    out.update(stick_slip(h["sigma_yy"][w], np.abs(h["sigma_xy"][w]), h["stress_ratio"][w]))
    return out


def stick_slip(syy, abs_sxy, ratio):
    """How much of sigma_yy's swing follows the shear stress's: a velocity-driven band loads and
    slips, |sigma_xy| rises and drops, and the dilatancy it carries pushes sigma_yy with it. The part
    of sigma_yy's relative std that does not follow is std * sqrt(1 - r^2), r their correlation
    (the residual of the least-squares line of sigma_yy on |sigma_xy|)."""
    r = float(np.corrcoef(syy, abs_sxy)[0, 1])
    return {"abs_sigma_xy": stats(abs_sxy), "stress_ratio": stats(ratio),
            "sigma_yy_follows_sigma_xy": {"correlation": r,
                                          "unexplained_std_over_mean": float(np.std(syy) / np.mean(syy) * math.sqrt(max(0.0, 1 - r * r)))}}


def profile_part(p, lo, hi, host_margin):
    slabs = int(p["slab"].max()) + 1
    records = len(p["slab"]) // slabs
    shape = (records, slabs)
    grid = {k: v[: records * slabs].reshape(shape) for k, v in p.items()}
    strain = grid["strain"][:, 0]
    w = (strain >= lo) & (strain <= hi)
    t = grid["time"][w, 0]
    s = grid["sigma_yy"][w]
    y = grid["y"][0]
    mean_profile = s.mean(axis=0)
    host = slice(host_margin, slabs - host_margin)
    sample = s.mean(axis=1)
    # the time-mean profile's linear trend over the slabs inside the margins (top minus bottom, over
    # its mean) and the slabs' scatter about it; and what one instant shows: the bottom third's mean
    # minus the top third's, over sigma_yy's mean, its standard deviation over the window
    yh, mh = y[host], mean_profile[host]
    slope, icpt = np.polyfit(yh, mh, 1)
    third = max(1, slabs // 3)
    instant = (s[:, :third].mean(axis=1) - s[:, -third:].mean(axis=1)) / sample.mean()
    return {
        "records": int(w.sum()), "slabs": slabs, "y": y.tolist(),
        "sample_sigma_yy": stats(sample),
        "sample_sigma_yy_period_s": dominant_period(t, sample),
        "platen_sigma_yy": stats(grid["platen_sigma_yy"][w, 0]),
        "slab_sigma_yy_std": s.std(axis=0).tolist(),
        "slab_velocity_y_std": grid["velocity_y"][w].std(axis=0).tolist(),
        "mean_profile": mean_profile.tolist(),
        "mean_profile_spread_host": float((mean_profile[host].max() - mean_profile[host].min()) / mean_profile[host].mean()),
        "mean_profile_trend_host": float(slope * (yh[-1] - yh[0]) / mh.mean()),
        "mean_profile_scatter_host": float(np.std(mh - np.polyval([slope, icpt], yh)) / mh.mean()),
        "instant_bottom_minus_top_std": float(instant.std()),
        "instant_bottom_minus_top_max": float(np.abs(instant).max()),
        "kinetic_y_mean": grid["kinetic_y"][w].mean(axis=0).tolist(),
        "wave_speed": float(np.median(grid["wave_speed"][w, 0])),
        "_grid": grid, "_window": w,
    }


def figure(path, prof, sigma_star):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    g, w = prof["_grid"], prof["_window"]
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.2), gridspec_kw={"width_ratios": [2.2, 1]})
    t_ms = g["time"][w, 0] * 1e3
    y_mm = g["y"][0] * 1e3
    m = a.pcolormesh(t_ms, y_mm, (g["sigma_yy"][w] / sigma_star - 1).T, cmap="RdBu_r", vmin=-0.5, vmax=0.5, shading="nearest")
    fig.colorbar(m, ax=a, label="slab σ_yy / σ* − 1")
    a.set_xlabel("time (ms)")
    a.set_ylabel("height y (mm)")
    a.set_title("Eq. 3 σ_yy per slab against time")
    b.plot(np.array(prof["slab_sigma_yy_std"]) / sigma_star, y_mm, "o-", label="std of slab σ_yy / σ*")
    b.plot(np.array(prof["mean_profile"]) / sigma_star - 1, y_mm, "s-", label="time-mean σ_yy / σ* − 1")
    b.axvline(0, color="grey", lw=0.5)
    b.set_xlabel("fraction of σ*")
    b.set_title("mode shape and mean profile")
    b.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run", type=pathlib.Path)
    ap.add_argument("--from", dest="lo", type=float, default=0.10)
    ap.add_argument("--to", dest="hi", type=float, default=0.20)
    ap.add_argument("--host-margin", type=int, default=2, help="slabs left out at each platen for the host spread")
    ap.add_argument("--figure", type=pathlib.Path)
    a = ap.parse_args()
    hist_path = a.run / "history.csv"
    if not hist_path.is_file():
        print(f"{hist_path}:0: no history.csv; give the directory of a `shearperm shear` run", file=sys.stderr)
        return 2
    h = read_csv(hist_path)
    sigma_star = meta(hist_path, "vertical_stress")
    out = {"run": str(a.run), "window": [a.lo, a.hi], "vertical_stress": sigma_star, "history": history_part(h, a.lo, a.hi)}
    summary = a.run / "summary.json"
    height = json.loads(summary.read_text())["initial_height"] if summary.is_file() else float(h["height"][0])
    prof_path = a.run / "profile_history.csv"
    if prof_path.is_file():
        prof = profile_part(read_csv(prof_path), a.lo, a.hi, a.host_margin)
        c = prof["wave_speed"]
        out["profiles"] = {k: v for k, v in prof.items() if not k.startswith("_")}
        out["waves"] = {"wave_speed": c, "height": height, "transit_s": height / c, "round_trip_s": 2 * height / c,
                        "quarter_wave_period_s": 4 * height / c}
        if a.figure:
            figure(a.figure, prof, sigma_star)
    json.dump(out, sys.stdout, indent=1)
    print()
    return 0


if __name__ == "__main__":
    sys.exit(main())
