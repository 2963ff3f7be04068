#!/usr/bin/env python3
"""Per case (where, rate): number of runs, samples, lost, and the median over runs of p50/p90/p99 RTT (us)."""
import csv, statistics, sys
rows = {}
for fn in sys.argv[1:] or ["results.csv", "results_shuffled.csv"]:
    try:
        for r in csv.DictReader(open(fn)):
            rows.setdefault((fn, r["where"], r["rate_hz"]), []).append(r)
    except FileNotFoundError:
        pass
print(f"{'file':22} {'case':22} {'rate':>5} {'runs':>4} {'samples':>8} {'lost':>4} {'p50':>7} {'p90':>7} {'p99':>7}  reader sample in")
for (fn, w, rate), rs in rows.items():
    med = lambda k: statistics.median(float(x[k]) for x in rs)
    where = rs[0]["reader_map"].split("/")[-1][:28] if rs[0]["reader_map"] else ""
    print(f"{fn:22} {w:22} {rate:>5} {len(rs):>4} {sum(int(x['n']) for x in rs):>8} {sum(int(x['lost']) for x in rs):>4} "
          f"{med('p50'):7.1f} {med('p90'):7.1f} {med('p99'):7.1f}  {where}")
