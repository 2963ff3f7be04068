#!/usr/bin/env python3
"""Plots of a tadds Monte Carlo study (written and run by `tadds montecarlo`)."""
import csv, os, sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

d = sys.argv[1]
variants = sys.argv[2].split(",")

def load(path):
    with open(path) as f:
        rows = [r for r in f if not r.startswith("#")]
    rd = csv.reader(rows)
    head = next(rd)
    cols = {h: [] for h in head}
    for r in rd:
        for h, v in zip(head, r):
            cols[h].append(float(v))
    return cols

data = {v: load(os.path.join(d, "series_%s.csv" % v)) for v in variants}
axes_n = ["north", "east", "down"]
axes_b = ["x", "y", "z"]
colors = ["C0", "C1", "C2", "C3", "C4", "C5"]

def figure(quantity, labels, unit, title, fname, ylog=True, extra=None):
    fig, ax = plt.subplots(3, 1, figsize=(9, 9), sharex=True)
    for i, a in enumerate(["x", "y", "z"]):
        for j, v in enumerate(variants):
            c = data[v]
            ax[i].plot(c["t_s"], c["%s_rms_%s_%s" % (quantity, a, unit)], color=colors[j], label="%s RMS error" % v)
            ax[i].plot(c["t_s"], c["%s_sigma_%s_%s" % (quantity, a, unit)], color=colors[j], ls="--",
                       label="%s filter 1-sigma" % v)
        ax[i].set_ylabel("%s [%s]" % (labels[i], unit.replace("dph", "deg/h")))
        if ylog:
            ax[i].set_yscale("log")
        ax[i].grid(True, which="both", alpha=0.3)
    ax[0].legend(fontsize=8, ncol=2)
    ax[0].set_title(title)
    ax[2].set_xlabel("time [s]")
    fig.tight_layout()
    fig.savefig(os.path.join(d, fname), dpi=110)
    plt.close(fig)

figure("phi", ["phi " + a for a in axes_n], "arcmin",
       "SIMU attitude error: RMS over the runs and filter 1-sigma (paper Fig. 5)", "fig5_attitude_error.png")
figure("gyro", ["gyro drift " + a for a in axes_b], "dph",
       "Gyro drift estimation error: RMS over the runs and filter 1-sigma (paper Fig. 6)", "fig6_gyro_drift.png")
figure("zeta", ["zeta " + a for a in axes_b], "arcmin",
       "Mounting misalignment (static + flexure): RMS error and filter 1-sigma", "mounting_error.png")

fig, ax = plt.subplots(3, 1, figsize=(9, 9), sharex=True)
for i, a in enumerate(["x", "y", "z"]):
    for j, v in enumerate(variants):
        c = data[v]
        ax[i].plot(c["t_s"], c["phi_run0_%s_arcmin" % a], color=colors[j], label=v)
    ax[i].set_ylabel("phi %s [arcmin]" % axes_n[i])
    ax[i].grid(True, alpha=0.3)
ax[0].legend(fontsize=8)
ax[0].set_title("SIMU attitude error of one run (seed of run 0)")
ax[2].set_xlabel("time [s]")
fig.tight_layout()
fig.savefig(os.path.join(d, "attitude_error_run0.png"), dpi=110)
plt.close(fig)

fig, ax = plt.subplots(len(variants), 1, figsize=(9, 2.6 * len(variants)), sharex=True, squeeze=False)
for j, v in enumerate(variants):
    c = data[v]
    a = ax[j][0]
    a.plot(c["t_s"], c["nees_mean"], color=colors[j], label="%s mean NEES (%d dof)" % (v, c["nees_dof"][0]))
    a.fill_between(c["t_s"], c["nees_lo"], c["nees_hi"], color="0.8", label="95% band")
    a.grid(True, alpha=0.3)
    a.legend(fontsize=8)
ax[-1][0].set_xlabel("time [s]")
ax[0][0].set_title("Mean NEES over the runs")
fig.tight_layout()
fig.savefig(os.path.join(d, "nees.png"), dpi=110)
plt.close(fig)
print("plots written to", d)
