#!/usr/bin/env python3
"""Turn Google Benchmark JSON (with --benchmark_repetitions and aggregates) into a markdown table.

usage: bench_table.py RESULT.json [--command "..."] [--flags "..."] > RESULT.md

One row per benchmark: median time per iteration, median ns/pair where present, coefficient of
variation, and the ratio to the family's reference (Family/reference) from the same run. Rows
named .../model=NAME (one per bundled model, bench/support/bench_common.hpp) are grouped by model
and compared with Family/reference/model=NAME.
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

    def model_of(name):
        parts = [p for p in name.split("/") if p.startswith("model=")]
        return parts[0] if parts else ""

    models = []
    for name in rows:
        if model_of(name) not in models:
            models.append(model_of(name))
    ordered = [n for m in models for n in rows if model_of(n) == m]

    out = []
    out.append("| benchmark | median wall µs/iter | median CPU µs/iter | median ns/pair (CPU) | CV (wall) | ratio to reference (CPU) |")
    out.append("|---|---:|---:|---:|---:|---:|")
    for name in ordered:
        aggs = rows[name]
        med = aggs.get("median")
        if med is None:
            continue
        family = name.split("/")[0]
        model = model_of(name)
        ref = rows.get(family + "/reference" + ("/" + model if model else ""), {}).get("median")
        t = per_iter_us(med)
        t_cpu = per_iter_us(med, "cpu_time")
        ratio = "%.2f×" % (t_cpu / per_iter_us(ref, "cpu_time")) if ref is not None else "–"
        ns_pair = "%.1f" % med["ns/pair"] if "ns/pair" in med else "–"
        cv = aggs.get("cv")
        cv_text = "%.1f%%" % (100.0 * cv["real_time"]) if cv is not None else "–"
        out.append("| %s | %.2f | %.2f | %s | %s | %s |" % (name, t, t_cpu, ns_pair, cv_text, ratio))
    out.append("")
    out.append("Ratio: CPU time over that of Family/reference (the part of the name before the first '/') on the")
    out.append("same model in the same run; > 1 means slower. CPU time is the process's own time per")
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
    out.append("CPU: %s. Models: %s; checked pairs: %s; %s configurations each. Recorded %s." % (
        cpu, ctx.get("sca_models", ctx.get("sca_model", "?")), ctx.get("sca_checked_pairs", "?"),
        ctx.get("sca_configurations", "?"),
        ctx.get("date", "?")))
    if args.command:
        out.append("")
        out.append("Command: `%s`" % args.command)
    print("\n".join(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
