#!/usr/bin/env python3
"""The plot of `tadds evaluate --plot`: per axis, each run's mounting error (zeta, total) and
attitude error (phi) over time with the filter's +-3 sigma. Arguments: the series CSV
(`tadds evaluate --series`) and the PNG to write."""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

series, png = sys.argv[1], sys.argv[2]
data = {}  # (quantity, run) -> columns
with open(series) as f:
    for r in csv.DictReader(f):
        key = (r["quantity"], int(r["run"]))
        d = data.setdefault(key, {"unit": r["unit"], "t": [], "e": ([], [], []), "s": ([], [], [])})
        d["t"].append(float(r["t_s"]))
        for i, a in enumerate("xyz"):
            d["e"][i].append(float(r[f"err_{a}"]))
            d["s"][i].append(float(r[f"sigma_{a}"]))

quantities = [q for q in ("zeta", "phi") if any(k[0] == q for k in data)]
fig, axes = plt.subplots(3, len(quantities), figsize=(7 * len(quantities), 9), sharex=True, squeeze=False)
for c, q in enumerate(quantities):
    runs = sorted(k[1] for k in data if k[0] == q)
    for i, a in enumerate("xyz"):
        ax = axes[i][c]
        for j, run in enumerate(runs):
            d = data[(q, run)]
            color = "C%d" % (j % 10)
            ax.plot(d["t"], d["e"][i], color=color, lw=0.8, label="run %d" % run if i == 0 and len(runs) <= 10 else None)
            ax.plot(d["t"], [3 * s for s in d["s"][i]], color=color, lw=0.5, ls="--")
            ax.plot(d["t"], [-3 * s for s in d["s"][i]], color=color, lw=0.5, ls="--")
        # linear within the final 3 sigma, logarithmic beyond: the converged part stays readable
        final = max(3 * data[(q, run)]["s"][i][-1] for run in runs)
        if final > 0:
            ax.set_yscale("symlog", linthresh=final)
        ax.set_ylabel("%s %s error [%s]" % (q, a, data[(q, runs[0])]["unit"]))
        ax.grid(True, alpha=0.3)
    axes[0][c].set_title("%s: truth - estimate, dashed: +-3 sigma" % q)
    axes[-1][c].set_xlabel("t [s]")
    if len(runs) <= 10:
        axes[0][c].legend(fontsize=7)
fig.tight_layout()
fig.savefig(png, dpi=90)
