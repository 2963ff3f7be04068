#!/usr/bin/env python3
"""The wavelet regime map: V&ATT against V&ATT + wavelet over vibration kind (motion of the SIMU, or
a disturbance of its outputs that is not motion), amplitude (multiples of the default), band
(inside or above the cascade's stage-1 edges) and wing (flexing, rigid). Each cell is one
`tadds montecarlo` (30 runs by default) on a scenario this script writes from the cell; the
filter's installation is the same in every cell (paper_pylon.yaml or paper_pylon_rigid.yaml), so
the filter never learns the cell. docs/results.md quotes its output.

  scripts/regime-map.py [--tadds build/src/cli/tadds] [--runs 30] [--amplitudes 1,2,5,10,20]
                        [--variants vatt,vatt-wavelet,vatt+denoise=on,vatt+denoise=auto] [--out DIR]
                        [--declare --wings rigid --kinds motion]   (the installation states the cell's modes)

The variant `best` stands, in each cell, for the setting that is consistent on that structure
(docs/results.md, "The map with the vibration's source stated"): on the rigid wing
vatt30+match_noise=measured+vibration_states=measured+att_rate_hz=100 (the mode as states, matched
on every MINS solution so that the attitude match samples it 12 times a cycle), on the flexing wing
vatt30+match_noise=measured+att_match=auto (the point match at 20 Hz, or on every MINS solution
where the data's vibration folds about 20 Hz), each with the cell's kind stated as
+vibration_source=motion|sensor (what an integrator who knows whether the SIMU's resonance is its
own states; the filter still learns nothing else of the cell). `best+KEY=VALUE` adds to it, e.g.
best+denoise=on.

Writes DIR/map.csv (every cell, variant, quantity, time and axis: RMS error, RMS of the filter's
sigma), DIR/map.md (the tables docs/results.md shows) and DIR/cells/<cell>/ (scenario and the
montecarlo output).

The cells, per unit amplitude A = 1 (the default scenario's vibration, docs/simulation.md):
  motion, inside: angular mode 8 Hz (damping 0.1, 0.2 arcmin), linear mode 4 Hz (0.1, 20 mg)
  motion, above:  angular mode 20 Hz (0.05, 0.1 arcmin), linear mode 25 Hz (0.05, 20 mg)
  sensor, inside: the same rms on the outputs as band noise, gyro 6.4-9.6 Hz, accel 3.2-4.8 Hz
  sensor, above:  gyro 16-24 Hz, accel 20-30 Hz
The cascade's stage-1 edges at 200 Hz are 12.5 Hz (gyros) and 6.25 Hz (accelerometers). The rate
rms of an angular mode is 2 pi f sigma (exact for the damped resonance), which is what the sensor
kind puts on the gyros; the accelerometers get the linear mode's rms. The sensor kind has no
motion vibration; the flexing wing keeps its flexure in both kinds, the rigid wing has none.
"""
import argparse
import csv
import math
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
ARCMIN_TO_RAD = math.pi / (180.0 * 60.0)
RAD_TO_DEG = 180.0 / math.pi

# (angular mode: f_hz, damping, sigma_arcmin), (linear mode: f_hz, damping, sigma_mg),
# sensor bands: gyro (lo, hi), accel (lo, hi)
BANDS = {
    "inside": {"ang": (8.0, 0.1, 0.2), "lin": (4.0, 0.1, 20.0), "gyro": (6.4, 9.6), "accel": (3.2, 4.8)},
    "above": {"ang": (20.0, 0.05, 0.1), "lin": (25.0, 0.05, 20.0), "gyro": (16.0, 24.0), "accel": (20.0, 30.0)},
}
WINGS = {
    "flexing": ("paper_pylon.yaml",
                "model: flexible, angular_flexure_sigma_arcmin: 3, angular_flexure_tau_s: 0.5, "
                "linear_flexure_sigma_m: [0.005, 0.005, 0.01], linear_flexure_tau_s: 1.0"),
    "rigid": ("paper_pylon_rigid.yaml", "model: rigid"),
}
QUANTITIES = {0: "phi", 1: "zeta", 2: "zeta_stat"}


def motion_modes(band, amp):
    b = BANDS[band]
    fa, da, sa = b["ang"]
    fl, dl, sl = b["lin"]
    return (f"{{angular: [{{frequency_hz: {fa}, damping: {da}, sigma_arcmin: {sa * amp:g}}}], "
            f"linear: [{{frequency_hz: {fl}, damping: {dl}, sigma_mg: {sl * amp:g}}}]}}")


def declared_installation(band, amp, wing, path):
    """The wing's installation with the cell's motion modes stated (--declare): what an integrator
    who measured the pylon's modes (a ground vibration test) would write."""
    with open(os.path.join(ROOT, "examples", "aircraft", WINGS[wing][0])) as f:
        text = f.read()
    old = "      model: rigid\n"
    if old not in text:
        sys.exit(f"regime-map: --declare: no '{old.strip()}' line in {WINGS[wing][0]}")
    with open(path, "w") as f:
        f.write(text.replace(old, old + f"      vibration: {motion_modes(band, amp)}\n"))


def scenario_text(kind, band, amp, wing, inst_path=None, mins_att_noise_arcsec=0.0):
    inst, structure = WINGS[wing]
    b = BANDS[band]
    fa, da, sa = b["ang"]
    fl, dl, sl = b["lin"]
    lines = [
        f"# regime map cell: {kind} vibration, {band} the stage-1 edges, {amp}x, {wing} wing",
        f"name: map_{kind}_{band}_{amp}x_{wing}",
        f"installation: {inst_path or os.path.join(ROOT, 'examples', 'aircraft', inst)}",
        "truth:",
        "  - sensor_id: 1",
        "    misalignment_deg: [0.5, 1.0, 1.0]",
    ]
    if kind == "motion":
        lines.append(f"    structure: {{{structure}, vibration: {motion_modes(band, amp)}}}")
    else:
        lines.append(f"    structure: {{{structure}, vibration: {{angular: [], linear: []}}}}")
        rate_dps = 2.0 * math.pi * fa * sa * ARCMIN_TO_RAD * RAD_TO_DEG * amp
        acc_mps2 = sl * 1e-3 * 9.80665 * amp
        g, a = b["gyro"], b["accel"]
        lines += [
            "    sensor_disturbance:",
            f"      gyro: {{bands: [{{lo_hz: {g[0]}, hi_hz: {g[1]}, rms_dps: [{rate_dps:.6g}, {rate_dps:.6g}, {rate_dps:.6g}]}}]}}",
            f"      accel: {{bands: [{{lo_hz: {a[0]}, hi_hz: {a[1]}, rms_mps2: [{acc_mps2:.6g}, {acc_mps2:.6g}, {acc_mps2:.6g}]}}]}}",
        ]
    if mins_att_noise_arcsec > 0.0:
        lines += ["mins:", f"  errors: {{attitude_noise_deg: {mins_att_noise_arcsec / 3600.0:.9g}}}"]
    return "\n".join(lines) + "\n"


def best_variant(kind, wing):
    """What `best` means in a cell (see the module comment)."""
    v = ("vatt30+match_noise=measured+vibration_states=measured+att_rate_hz=100" if wing == "rigid"
         else "vatt30+match_noise=measured+att_match=auto")
    return v + f"+vibration_source={kind}"


def read_table5(path, variants):
    """{(variant, quantity, t_s): (rms[3], sigma[3])}"""
    out = {}
    with open(path) as f:
        for r in csv.DictReader(line for line in f if not line.startswith("#")):
            key = (variants[int(r["variant"])], QUANTITIES[int(r["quantity"])], float(r["t_s"]))
            out[key] = ([float(r[f"rms_{a}_arcmin"]) for a in "xyz"], [float(r[f"sigma_{a}_arcmin"]) for a in "xyz"])
    return out


def norm(v):
    return math.sqrt(sum(x * x for x in v))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--tadds", default=os.path.join(ROOT, "build", "src", "cli", "tadds"))
    ap.add_argument("--runs", type=int, default=30)
    ap.add_argument("--variants", default="vatt,vatt-wavelet,vatt+denoise=on,vatt+denoise=auto",
                    help="comma-separated, vatt first; `best`: the consistent setting of each cell's structure")
    ap.add_argument("--table5", default="sensor_above_5x_flexing",
                    help="cell whose full Table 5 (phi per axis at every instant) map.md ends with")
    ap.add_argument("--amplitudes", default="1,2,5,10,20")
    ap.add_argument("--kinds", default="motion,sensor")
    ap.add_argument("--bands", default="inside,above")
    ap.add_argument("--wings", default="flexing,rigid")
    ap.add_argument("--out", default="regime-map")
    ap.add_argument("--mins-attitude-noise-arcsec", type=float, default=0.0,
                    help="white noise on the simulated MINS attitude, 1 sigma per sample (default 0: a perfect MINS "
                         "attitude; the installations' attitude match assumes 2 arcsec)")
    ap.add_argument("--extra", default="", help="extra arguments for tadds montecarlo (one string)")
    ap.add_argument("--declare", action="store_true",
                    help="the installation states each cell's motion modes (rigid wing, motion kind only): the "
                         "filter then knows the cell's vibration, as after a ground vibration test")
    ap.add_argument("--report-only", action="store_true",
                    help="write map.csv and map.md from the cells' results already in DIR (same variants), run nothing")
    a = ap.parse_args()
    if a.declare and (a.wings != "rigid" or a.kinds != "motion"):
        sys.exit("regime-map: --declare needs --wings rigid --kinds motion (a stated mode of motion)")
    variants = a.variants.split(",")
    if len(variants) < 2 or variants[0] != "vatt":
        sys.exit("regime-map: --variants must start with vatt (the reference of the ratios)")
    amps = [int(x) for x in a.amplitudes.split(",")]
    cells = [(k, b, m, w) for w in a.wings.split(",") for k in a.kinds.split(",") for b in a.bands.split(",")
             for m in amps]
    for k, b, _, w in cells:
        if k not in ("motion", "sensor") or b not in BANDS or w not in WINGS:
            sys.exit(f"regime-map: unknown cell {k}/{b}/{w}")
    os.makedirs(os.path.join(a.out, "cells"), exist_ok=True)
    t0 = time.monotonic()
    results = {}
    for k, b, m, w in cells:
        name = f"{k}_{b}_{m}x_{w}"
        d = os.path.join(a.out, "cells", name)
        os.makedirs(d, exist_ok=True)
        sc = os.path.join(d, "scenario.yaml")
        inst_path = None
        if a.declare:
            inst_path = os.path.join(d, "installation.yaml")
            declared_installation(b, m, w, inst_path)
        with open(sc, "w") as f:
            f.write(scenario_text(k, b, m, w, inst_path, a.mins_attitude_noise_arcsec))
        run_as = ",".join(best_variant(k, w) + v[4:] if v.split("+")[0] == "best" else v for v in variants)
        cmd = [a.tadds, "--log-level", "warn", "montecarlo", "--scenario", sc, "--runs", str(a.runs), "--variants",
               run_as, "--no-plots", "--out", os.path.join(d, "mc")] + a.extra.split()
        table = os.path.join(d, "mc", "table5.csv")
        if a.report_only:
            with open(table) as f:
                ran = [line.split(" = ", 1)[1].strip() for line in f if line.startswith("# variant ")]
            if ran != run_as.split(","):
                sys.exit(f"regime-map: {table} has the variants {','.join(ran)}, not {run_as}")
        else:
            r = subprocess.run(cmd, capture_output=True, text=True)
            if r.returncode != 0:
                sys.exit(f"regime-map: cell {name} failed ({' '.join(cmd)}):\n{r.stderr}")
        results[(k, b, m, w)] = read_table5(os.path.join(d, "mc", "table5.csv"), variants)
        print(f"regime-map: {name} done ({time.monotonic() - t0:.0f} s)", file=sys.stderr)

    with open(os.path.join(a.out, "map.csv"), "w") as f:
        f.write(f"# tadds regime map, {a.runs} runs per cell, variants {a.variants}; arcmin; "
                "sigma = RMS over the runs of the filter's own 1 sigma\n")
        f.write("kind,band,amplitude,wing,variant,quantity,t_s,rms_x,rms_y,rms_z,sigma_x,sigma_y,sigma_z\n")
        for (k, b, m, w), res in results.items():
            for (v, q, t), (rms, sig) in sorted(res.items()):
                f.write(f"{k},{b},{m},{w},{v},{q},{t:g}," + ",".join(f"{x:.4f}" for x in rms + sig) + "\n")

    md = [f"{a.runs} runs per cell (seeds 1-{a.runs}), `scripts/regime-map.py --runs {a.runs}` "
          f"({time.monotonic() - t0:.0f} s). |e|: the root-sum-square over the axes of the per-axis RMS "
          "error [arcmin]; ratio: V&ATT + wavelet / V&ATT (the paper's 40 % is 0.6); RMS/σ: the worst "
          "axis's RMS error over the RMS of the filter's σ (range over the variants)."]
    ref = variants[0]
    for w in a.wings.split(","):
        md += ["", f"**{w} wing**", ""]
        head = "| kind | band | A | " + " | ".join(
            f"{q} {int(t)} s: |e| {ref} → ratio{'s' if len(variants) > 2 else ''}" for q in ("phi", "zeta_stat", "zeta")
            for t in (30.0, 90.0)) + " | RMS/σ 90 s (φ, ζ_stat, ζ) |"
        md.append(head)
        md.append("|" + " --- |" * (4 + 6 + 0))
        for k in a.kinds.split(","):
            for b in a.bands.split(","):
                for m in amps:
                    res = results[(k, b, m, w)]
                    cols = []
                    for q in ("phi", "zeta_stat", "zeta"):
                        for t in (30.0, 90.0):
                            e0 = norm(res[(ref, q, t)][0])
                            rs = "/".join(f"{norm(res[(v, q, t)][0]) / e0:.2f}" for v in variants[1:])
                            cols.append(f"{e0:.2f} → {rs}")
                    cons = []
                    for q in ("phi", "zeta_stat", "zeta"):
                        qs = [max(r / s for r, s in zip(*res[(v, q, 90.0)])) for v in variants]
                        cons.append(f"{min(qs):.1f}–{max(qs):.1f}" if len(qs) > 1 else f"{qs[0]:.1f}")
                    md.append(f"| {k} | {b} | {m}× | " + " | ".join(cols) + " | " + ", ".join(cons) + " |")
    md += ["", "Consistency at 90 s: |e| (RMS/σ of the best – worst axis) per variant, ζ_stat then φ", ""]
    md.append("| wing | kind | band | A | " + " | ".join(f"ζ_stat {v}" for v in variants) + " | " +
              " | ".join(f"φ {v}" for v in variants) + " |")
    md.append("|" + " --- |" * (4 + 2 * len(variants)))
    for w in a.wings.split(","):
        for k in a.kinds.split(","):
            for b in a.bands.split(","):
                for m in amps:
                    res = results[(k, b, m, w)]
                    cols = []
                    for q in ("zeta_stat", "phi"):
                        for v in variants:
                            rms, sig = res[(v, q, 90.0)]
                            qs = [r / s for r, s in zip(rms, sig)]
                            cols.append(f"{norm(rms):.2f} ({min(qs):.1f}–{max(qs):.1f})")
                    md.append(f"| {w} | {k} | {b} | {m}× | " + " | ".join(cols) + " |")
    # cells in the band [0.7, 1.4] on every axis, per variant and quantity
    checks = [("zeta_stat", 90.0), ("zeta", 90.0), ("phi", 90.0), ("zeta_stat", 30.0)]
    md += ["", f"Cells (of {len(cells)}) with RMS/σ within [0.7, 1.4] on every axis", "",
           "| variant | " + " | ".join(f"{q} {t:g} s" for q, t in checks) + " |", "|" + " --- |" * (len(checks) + 1)]
    for v in variants:
        counts = []
        for q, t in checks:
            counts.append(sum(1 for res in results.values()
                              if all(0.7 <= r / s <= 1.4 for r, s in zip(*res[(v, q, t)]))))
        md.append(f"| {v} | " + " | ".join(str(c) for c in counts) + " |")
    # `denoise: auto` against the better of off and on, for each V with V+denoise=on and V+denoise=auto
    for v in variants:
        on, au = v + "+denoise=on", v + "+denoise=auto"
        if "+denoise=" in v or on not in variants or au not in variants:
            continue
        figs = [(q, t) for q in ("phi", "zeta_stat", "zeta") for t in (30.0, 90.0)]
        md += ["", f"`{au}` against the better of `{v}` (off) and `{on}`: |e| ratio per figure, worst over the "
               "cell's six (φ, ζ_stat, ζ at 30 and 90 s); on / off alongside", "",
               "| wing | kind | band | A | on / off (range) | auto / better (worst) |", "|" + " --- |" * 6]
        within = total = 0
        for w in a.wings.split(","):
            for k in a.kinds.split(","):
                for b in a.bands.split(","):
                    for m in amps:
                        res = results[(k, b, m, w)]
                        e = {x: [norm(res[(x, q, t)][0]) for q, t in figs] for x in (v, on, au)}
                        r_on = [n / o for n, o in zip(e[on], e[v])]
                        r_au = [x / min(o, n) for x, o, n in zip(e[au], e[v], e[on])]
                        within += sum(r <= 1.05 for r in r_au)
                        total += len(r_au)
                        md.append(f"| {w} | {k} | {b} | {m}× | {min(r_on):.2f}–{max(r_on):.2f} | {max(r_au):.3f} |")
        md += ["", f"Figures where `{au}` is within 5 % of the better of off and on: {within} of {total}."]
    cell = next((c for c in results if "_".join([c[0], c[1], f"{c[2]}x", c[3]]) == a.table5), None)
    if cell:
        res = results[cell]
        # the paper's instants, then each variant's last state (a denoised one ends its look-ahead earlier)
        own = {v: sorted(t for (w, q, t) in res if w == v and q == "phi") for v in variants}
        ends = {v: own[v][-1] for v in variants}
        times = sorted(set.intersection(*(set(own[v]) for v in variants)) - set(ends.values()))
        same_end = len(set(ends.values())) == 1
        end_label = f"{ends[variants[0]]:g} s" if same_end else "end [s]"
        md += ["", f"Table 5 in the cell {a.table5}: φ RMS over the runs [arcmin], north / east / down", "",
               "| variant | " + " | ".join(f"{t:g} s" for t in times) + f" | {end_label} |",
               "|" + " --- |" * (len(times) + 2)]
        for v in variants:
            cols = ["{:.2f} / {:.2f} / {:.2f}".format(*res[(v, "phi", t)][0]) for t in times]
            last = "{:.2f} / {:.2f} / {:.2f}".format(*res[(v, "phi", ends[v])][0])
            cols.append(last if same_end else f"{last} ({ends[v]:g})")
            md.append(f"| {v} | " + " | ".join(cols) + " |")
    with open(os.path.join(a.out, "map.md"), "w") as f:
        f.write("\n".join(md) + "\n")
    print("\n".join(md))


if __name__ == "__main__":
    main()
