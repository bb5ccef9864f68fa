"""The sample's compression waves: Eq. 3 σ_yy per slab against time (shear/profile_history.csv)."""
import numpy as np

from ..common import NotRun, num
from ..style import new_fig

SECTION, NUMBER, FILE, TITLE = "DEM simple shear", None, "shear_waves.png", "Compression waves between the platens"


def grid(t):
    """The records of profile_history.csv as (time s, strain, y m, σ_yy Pa) arrays, records x slabs."""
    slab = t.column("slab")
    slabs = int(np.nanmax(slab)) + 1
    records = len(slab) // slabs
    shape = (records, slabs)
    cols = [t.column(k)[: records * slabs].reshape(shape) for k in ("time", "strain", "y", "sigma_yy")]
    return cols[0][:, 0], cols[1][:, 0], cols[2][0], cols[3]


def draw(c):
    t = c.profile_history
    if t is None:
        raise NotRun("shear/profile_history.csv is absent: the shear ran with run.profile_every = 0")
    t.need_rows()
    time, strain, y, sigma = grid(t)
    target = num(c.history.meta.get("vertical_stress")) or float(np.nanmean(sigma))
    lo = 0.5 * float(np.nanmax(strain))  # the second half of the shear: past the peak
    w = strain >= lo
    if w.sum() < 2:
        raise NotRun("shear/profile_history.csv holds fewer than two records past half the final strain")
    fig, ax = new_fig(1, 2, 12, 4.2, gridspec_kw={"width_ratios": [2.2, 1]})
    a, b = ax[0]
    m = a.pcolormesh(1e3 * time[w], 1e3 * y, (sigma[w] / target - 1).T, cmap="RdBu_r", vmin=-0.5, vmax=0.5, shading="nearest")
    fig.colorbar(m, ax=a, label="slab σ_yy / σ* − 1")
    a.set_xlabel("time (ms)")
    a.set_ylabel("height above the bottom platen's face y (mm)")
    amplitude = np.nanstd(sigma[w], axis=0) / target
    mean = np.nanmean(sigma[w], axis=0) / target - 1
    b.plot(amplitude, 1e3 * y, "o-", label="std of the slab's σ_yy / σ*")
    b.plot(mean, 1e3 * y, "s-", label="time-mean σ_yy / σ* − 1")
    b.axvline(0, color="grey", lw=0.5)
    b.set_xlabel("fraction of σ*")
    b.legend(fontsize=8)
    sample = np.nanmean(sigma[w], axis=1)
    ring = float(np.std(sample) / np.mean(sample))
    return fig, (f"Eq. 3 σ_yy of each {1e3 * (y[1] - y[0]) if len(y) > 1 else 0:.1f} mm slab against time from {100 * lo:.0f}% strain "
                 f"to the end (left), and per slab its standard deviation and time mean over that window (right). The "
                 f"slabs' mean σ_yy varies by {100 * ring:.1f}% (std over mean); its amplitude is "
                 f"{100 * amplitude[-1]:.1f}% of σ* under the top platen and {100 * amplitude[0]:.1f}% above the bottom one "
                 "(a standing wave has its node at a stress-held platen). From shear/profile_history.csv (run.profile_every).")
