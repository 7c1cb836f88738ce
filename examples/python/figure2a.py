"""The paper's Figure 2a map from Python: the mean velocity of the default
robot over length ratio and drive frequency, with its reversal curve.

    pip install ./python matplotlib
    python examples/python/figure2a.py [out.png]
"""

import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import twotail

ratios = np.linspace(1.0, 2.0, 101)
freqs = np.linspace(1.0, 20.0, 191)
sweep = twotail.sweep(ratios, freqs)  # the CSV's columns, and their grid
velocity = sweep.grid("velocity_um_s")  # (ratio, frequency)
reversal = twotail.reversal(ratios, freqs)  # NaN where there is none

fig, ax = plt.subplots(figsize=(6.4, 4.4), dpi=150)
limit = np.abs(velocity).max()
mesh = ax.pcolormesh(
    sweep.ratio, sweep.freq, velocity.T, cmap="RdBu_r", vmin=-limit, vmax=limit, shading="nearest"
)
ax.plot(reversal["ratio"], reversal["reversal_hz"], "k.", markersize=3, label="reversal")
ax.set_xlabel("length ratio $l_{long}/l_{short}$")
ax.set_ylabel("drive frequency (Hz)")
ax.set_title("Mean velocity of the Figure 2a robot (twotail, steady model)")
fig.colorbar(mesh, ax=ax, label="mean velocity (µm/s)")
ax.legend(loc="upper right")
fig.tight_layout()
out = sys.argv[1] if len(sys.argv) > 1 else "figure2a_python.png"
fig.savefig(out)
print(f"wrote {out}")
