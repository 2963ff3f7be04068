#!/usr/bin/env python3
"""IMU sample loss against the filter's sigma, offline: for each seed, `tadds simulate`, drop N % of
the SIMU rows at random (what a lossy best-effort link does to the aligner's input; with --mins-loss also of the MINS rows, as loss on the aligner host's ingress
does), `tadds align --offline`, and score the mounting error against the simulator's truth: the
share of states after convergence (the first state with CONVERGED; or after --from seconds) with
|zeta error| > 3 sigma on some axis, the same share per axis (the worst axis), the largest
|error|/sigma, and the final error and sigma. docs/lab.md quotes its table.

  scripts/loss-study.py [--tadds build/src/cli/tadds] [--seeds 1-10] [--loss 0,5,20] [--mins-loss]
                        [--out DIR]

With --live (root): each flight runs on the namespace lab instead (`scripts/lab.sh run` with
`--loss align:PCT`, best effort at 4x real time: UDP loss on the aligner host's ingress, so MINS,
SIMU and discovery traffic alike), about 30 s per run.
"""
import argparse
import bisect
import csv
import os
import random
import subprocess
import sys

ARCMIN = 60.0 * 180.0 / 3.141592653589793


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def drop(src, dst, pct, seed):
    rng = random.Random(seed)
    with open(src) as f, open(dst, "w") as o:
        for line in f:
            if line.startswith("#") or line.startswith("t_s") or rng.random() * 100.0 >= pct:
                o.write(line)


def zeta_true(row, axis):
    """What the filter estimates: the static mounting plus the flexure (not the fast vibration)."""
    return float(row[f"zeta_stat_{axis}_rad"]) + float(row[f"zeta_flex_{axis}_rad"])


def score(est_path, truth_path, t_from):
    est, tru = rows(est_path), rows(truth_path)
    tt = [float(r["t_s"]) for r in tru]
    n = beyond = 0
    per_axis = [0, 0, 0]
    worst = 0.0
    converged = False
    for r in est:
        t = float(r["t_s"])
        converged = converged or (int(float(r["health"])) & 1) == 1
        if (t_from is None and not converged) or (t_from is not None and t < t_from):
            continue
        i = min(bisect.bisect_left(tt, t - 1e-6), len(tt) - 1)
        q = [abs(float(r[f"zeta_{a}_rad"]) - zeta_true(tru[i], a)) / float(r[f"zeta_sigma_{a}_rad"]) for a in "xyz"]
        n += 1
        beyond += max(q) > 3.0
        for k in range(3):
            per_axis[k] += q[k] > 3.0
        worst = max(worst, max(q))
    last = est[-1]
    j = min(bisect.bisect_left(tt, float(last["t_s"]) - 1e-6), len(tt) - 1)  # the truth at its stamp
    err = max(abs(float(last[f"zeta_{a}_rad"]) - zeta_true(tru[j], a)) for a in "xyz") * ARCMIN
    sig = max(float(last[f"zeta_sigma_{a}_rad"]) for a in "xyz") * ARCMIN
    conv = int(float(last["health"])) & 1
    return n, beyond, per_axis, worst, err, sig, conv


def align_offline(a, d, seed, pct):
    """`tadds simulate` (once per seed), drop pct % of the SIMU (and with --mins-loss the MINS) rows,
    `tadds align --offline`; returns the state file."""
    if not os.path.exists(os.path.join(d, "simu_1_truth.csv")):
        subprocess.run([a.tadds, "simulate", "--seed", str(seed), "--out", d], check=True,
                       stdout=subprocess.DEVNULL)
    simu = os.path.join(d, f"simu_1_drop{pct:g}.csv")
    drop(os.path.join(d, "simu_1_imu.csv"), simu, pct, 1000 + seed)
    mins = os.path.join(d, "mins_nav.csv")
    tag = f"drop{pct:g}"
    if a.mins_loss:
        tag += "m"
        mins = os.path.join(d, f"mins_nav_drop{pct:g}.csv")
        drop(os.path.join(d, "mins_nav.csv"), mins, pct, 5000 + seed)
    out = os.path.join(d, f"align_{tag}.csv")
    subprocess.run([a.tadds, "align", "--offline", "--installation", os.path.join(d, "installation.yaml"),
                    "--mins", mins, "--simu", simu, "--out", out,
                    "--calibration", ""], check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--tadds", default=os.path.join(os.path.dirname(__file__), "..", "build", "src", "cli", "tadds"))
    ap.add_argument("--seeds", default="1-10")
    ap.add_argument("--loss", default="0,5,20")
    ap.add_argument("--from", dest="t_from", type=float, default=None, help="score from this time [s] "
                    "instead of from convergence")
    ap.add_argument("--mins-loss", action="store_true", help="drop the same share of the MINS rows")
    ap.add_argument("--live", action="store_true", help="run each flight on the lab (scripts/lab.sh)")
    ap.add_argument("--out", default="/tmp/tadds-loss-study")
    a = ap.parse_args()
    lo, _, hi = a.seeds.partition("-")
    seeds = range(int(lo), int(hi or lo) + 1)
    losses = [float(x) for x in a.loss.split(",")]
    os.makedirs(a.out, exist_ok=True)
    print("| loss % | runs | states > 3σ on some axis (all runs) | worst axis | worst run | max \\|err\\|/σ | "
          "final err (max axis, mean) ′ | final σ (mean) ′ | CONVERGED at end |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for pct in losses:
        tot_n = tot_b = 0
        tot_axis = [0, 0, 0]
        worst_share = worst_q = 0.0
        errs, sigs, convs = [], [], 0
        for seed in seeds:
            d = os.path.join(a.out, f"seed{seed}")
            if a.live:
                d = os.path.join(a.out, f"live_seed{seed}_loss{pct:g}")
                cmd = [os.path.join(os.path.dirname(__file__), "lab.sh"), "run", "lossst", "--out", d,
                       "--seed", str(seed)]
                if pct > 0:
                    cmd += ["--loss", f"align:{pct:g}"]
                if not os.path.exists(os.path.join(d, "align", "align_1.csv")):
                    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                   env=dict(os.environ, TADDS=os.path.abspath(a.tadds)))
                est, truth = os.path.join(d, "align", "align_1.csv"), os.path.join(d, "sim", "simu_1_truth.csv")
            else:
                est, truth = align_offline(a, d, seed, pct), os.path.join(d, "simu_1_truth.csv")
            n, b, pa, q, err, sig, conv = score(est, truth, a.t_from)
            tot_n += n
            tot_b += b
            tot_axis = [x + y for x, y in zip(tot_axis, pa)]
            worst_share = max(worst_share, b / max(n, 1))
            worst_q = max(worst_q, q)
            errs.append(err)
            sigs.append(sig)
            convs += conv
        print(f"| {pct:g} | {len(seeds)} | {100.0 * tot_b / max(tot_n, 1):.2f} % | "
              f"{100.0 * max(tot_axis) / max(tot_n, 1):.2f} % ({'xyz'[tot_axis.index(max(tot_axis))]}) | {100.0 * worst_share:.1f} % | "
              f"{worst_q:.2f} | {sum(errs) / len(errs):.2f} | {sum(sigs) / len(sigs):.2f} | {convs}/{len(seeds)} |")
        sys.stdout.flush()


if __name__ == "__main__":
    main()
