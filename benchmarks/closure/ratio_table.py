#!/usr/bin/env python3
"""Runs bench_closure once and prints cells/s of each kernel next to the memory-bandwidth bound measured in
the same run (BM_StreamBound over the same 40 bytes per cell), as a Markdown table.

    python3 benchmarks/closure/ratio_table.py build/benchmarks/bench_closure
"""
import json
import subprocess
import sys

exe = sys.argv[1] if len(sys.argv) > 1 else "build/benchmarks/bench_closure"
out = subprocess.run([exe, "--benchmark_format=json", "--benchmark_repetitions=3",
                      "--benchmark_report_aggregates_only=true"], check=True, capture_output=True, text=True).stdout
rows = [b for b in json.loads(out)["benchmarks"] if b.get("aggregate_name") == "median"]
rate = {}
for b in rows:
    name = b["run_name"]
    kernel, n = name.rsplit("/", 1)
    rate[(kernel, int(n))] = b["cells_per_s"]
print("| kernel | cells | cells/s (median of 3, CPU time) | bound cells/s | fraction of bound |")
print("|---|---|---|---|---|")
for (kernel, n), r in sorted(rate.items(), key=lambda kv: (kv[0][1], kv[0][0])):
    bound = rate[("BM_StreamBound", n)]
    print(f"| {kernel.replace('BM_', '')} | {n} | {r / 1e6:.0f} M | {bound / 1e6:.0f} M | {r / bound:.0%} |")
