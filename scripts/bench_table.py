#!/usr/bin/env python3
"""Turn Google Benchmark JSON (with --benchmark_repetitions and aggregates) into a markdown table.

usage: bench_table.py RESULT.json [--command "..."] [--flags "..."] > RESULT.md

One row per benchmark: median time per iteration, median ns/pair where present, coefficient of
variation, and the ratio to the family's reference (Family/reference) from the same run.
"""
import argparse
import json
import platform
import subprocess
import sys


def compiler_version():
    try:
        return subprocess.run(["c++", "--version"], capture_output=True, text=True).stdout.splitlines()[0]
    except (OSError, IndexError):
        return "unknown"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("json_file")
    ap.add_argument("--command", default="")
    ap.add_argument("--flags", default="")
    args = ap.parse_args()
    with open(args.json_file) as f:
        data = json.load(f)
    ctx = data.get("context", {})
    rows = {}
    for b in data.get("benchmarks", []):
        if b.get("run_type") != "aggregate":
            continue
        name = b["run_name"]
        agg = b["aggregate_name"]
        rows.setdefault(name, {})[agg] = b
    if not rows:
        print("no aggregate results in " + args.json_file, file=sys.stderr)
        return 1

    def per_iter_us(b, key="real_time"):
        scale = {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}[b.get("time_unit", "ns")]
        return b[key] * scale

    out = []
    out.append("| benchmark | median wall µs/iter | median CPU µs/iter | median ns/pair (CPU) | CV (wall) | ratio to reference (CPU) |")
    out.append("|---|---:|---:|---:|---:|---:|")
    for name, aggs in rows.items():
        med = aggs.get("median")
        if med is None:
            continue
        family = name.split("/")[0]
        ref = rows.get(family + "/reference", {}).get("median")
        t = per_iter_us(med)
        t_cpu = per_iter_us(med, "cpu_time")
        ratio = "%.2f×" % (t_cpu / per_iter_us(ref, "cpu_time")) if ref is not None else "–"
        ns_pair = "%.1f" % med["ns/pair"] if "ns/pair" in med else "–"
        cv = aggs.get("cv")
        cv_text = "%.1f%%" % (100.0 * cv["real_time"]) if cv is not None else "–"
        out.append("| %s | %.2f | %.2f | %s | %s | %s |" % (name, t, t_cpu, ns_pair, cv_text, ratio))
    out.append("")
    out.append("Ratio: CPU time over that of Family/reference (the part of the name before the first '/') in the")
    out.append("same run; > 1 means slower. CPU time is the process's own time per")
    out.append("iteration (robust on this shared machine); wall time includes waiting for a core. CV: coefficient of")
    out.append("variation of wall time over the repetitions.")
    out.append("")
    out.append("Machine: %s, %s cores (%s MHz), %s; compiler %s; flags %s." % (
        ctx.get("host_name", "?"), ctx.get("num_cpus", "?"), ctx.get("mhz_per_cpu", "?"),
        platform.platform(), compiler_version(), args.flags or "?"))
    cpu = "unknown"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    out.append("CPU: %s. Model: %s, %s checked pairs, %s configurations. Recorded %s." % (
        cpu, ctx.get("sca_model", "?"), ctx.get("sca_checked_pairs", "?"), ctx.get("sca_configurations", "?"),
        ctx.get("date", "?")))
    if args.command:
        out.append("")
        out.append("Command: `%s`" % args.command)
    print("\n".join(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
