#!/usr/bin/python3
"""Markdown table of a `tadds latency` run: p50/p99 per case and the ratios to its baselines.

usage: latency_table.py SUMMARY.json [--roles tadds,matrix,baseline-dds,baseline-udp]
"""
import json
import sys


def fmt(v, digits=1):
    return "-" if v is None else ("%.*f" % (digits, v))


def main(argv):
    if len(argv) < 2:
        sys.stderr.write(__doc__)
        return 2
    roles = None
    if len(argv) > 3 and argv[2] == "--roles":
        roles = set(argv[3].split(","))
    with open(argv[1]) as f:
        s = json.load(f)
    print("| case | role | transport | bytes | n | lost | p50 µs | p99 µs | p50/udp | p99/udp | p50/dds | p99/dds "
          "| p50/dds by round [95 %] | target |")
    print("| --- | --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | --- |")
    for c in s["cases"]:
        if roles and c["role"] not in roles:
            continue
        if c["status"] == "skipped":
            print("| %s | %s | %s | %d | | | skipped: %s | | | | | | |" % (
                c["name"], c["role"], c["transport"], c["payload_bytes"], c["reason"]))
            continue
        lat = c["latency_ns"] or {}
        r = c["ratios"]
        target = ""
        if "target_verdict" in c:
            target = c["target_verdict"] if c["target_verdict"] == "met" else "**%s**" % c["target_verdict"]
        elif "within_target" in c:
            target = "met" if c["within_target"] else "**not met**"
        by_round = ""
        br = r.get("p50_to_dds_by_round")
        if br and len(br["per_round"]) >= 2:
            by_round = "%.2f [%.2f, %.2f]" % (br["geo_mean"], br["ci95_lo"], br["ci95_hi"])
        print("| %s | %s | %s | %d | %d | %d | %s | %s | %s | %s | %s | %s | %s | %s |" % (
            c["name"], c["role"], c["transport"], c["payload_bytes"], c["samples"]["received"],
            c["samples"]["lost"], fmt(lat.get("p50", 0) * 1e-3 if lat else None),
            fmt(lat.get("p99", 0) * 1e-3 if lat else None), fmt(r["p50_to_udp"], 2), fmt(r["p99_to_udp"], 2),
            fmt(r["p50_to_dds"], 2), fmt(r["p99_to_dds"], 2), by_round, target))
    env = s["environment"]
    print()
    mode = s["settings"]["mode"]
    if mode == "fixed-rate":
        mode += " at " + s["settings"]["rate"]
    print("%s; %s; %s CPUs; Fast DDS %s; load average %s at start, %s at end; %s" % (
        env["kernel"], env["cpu_model"], env["online_cpus"], env["fastdds_version"],
        env["load_average_1_5_15min"], env.get("load_average_at_end", "?"), mode))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
