#!/usr/bin/env python3
# Plots of a `tadds run`: per SIMU, the mounting misalignment error (truth - estimate) and the
# filter's 1-sigma, per axis. Usage: plot_run.py RUN_DIR SENSOR_ID[,SENSOR_ID...]
import sys, os
import numpy as np
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

def load(path):
    # The first lines are '#' comments (what wrote the file), then the header row.
    with open(path) as f:
        return np.genfromtxt([l for l in f if not l.startswith("#")], delimiter=",", names=True)

d, ids = sys.argv[1], sys.argv[2].split(",")
AM = 180.0 * 60.0 / np.pi
for sid in ids:
    est = load(os.path.join(d, "align_%s.csv" % sid))
    tru = load(os.path.join(d, "truth_%s.csv" % sid))
    fig, ax = plt.subplots(3, 1, figsize=(9, 8), sharex=True)
    for i, a in enumerate("xyz"):
        z = np.interp(est["t_s"], tru["t_s"], tru["zeta_%s_rad" % a])
        err = (z - est["zeta_%s_rad" % a]) * AM
        sig = est["zeta_sigma_%s_rad" % a] * AM
        ax[i].plot(est["t_s"], err, label="error (truth - estimate)")
        ax[i].plot(est["t_s"], sig, "k--", lw=0.8, label="filter 1 sigma")
        ax[i].plot(est["t_s"], -sig, "k--", lw=0.8)
        ax[i].set_ylabel("zeta_%s [arcmin]" % a)
        ax[i].set_ylim(-max(5.0, 3 * np.nanmedian(sig)), max(5.0, 3 * np.nanmedian(sig)))
        ax[i].grid(True, alpha=0.3)
    ax[0].legend(loc="upper right")
    ax[0].set_title("tadds run: mounting misalignment of SIMU %s over DDS" % sid)
    ax[2].set_xlabel("time [s]")
    fig.tight_layout()
    out = os.path.join(d, "alignment_%s.png" % sid)
    fig.savefig(out, dpi=90)
    print(out)
