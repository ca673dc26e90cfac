#!/usr/bin/env python3
"""results/latency.md and results/latency.png from latency_bench's JSON.

usage: latency_report.py LATENCY.json --md OUT.md --png OUT.png [--command "..."]
"""
import report_common


def main():
    args = report_common.parse_args()
    data = report_common.load_json(args.json_file)
    runs = data["runs"]
    # A run's condition: warm, flushed, or (passes > 1) each cycle's minimum over the passes.
    condition = lambda r: ("flushed" if r["flushed"] else "warm") + (
        f", minimum of {r['passes']} passes" if r.get("passes", 1) > 1 else "")
    conditions = list(dict.fromkeys(condition(r) for r in runs))
    ref = {condition(r): r for r in runs if r["implementation"] == "reference"}
    us = lambda ns: f"{ns / 1000.0:.2f}"
    lines = [f"# Cycle latency: {data['model']} ({data['checked_pairs']} checked pairs, {data['dof']} DoF)", ""]
    if data.get("workload", "trajectory") == "standard":
        what = ("The standard workload's configurations in turn (the Cycle benchmark's loop: seeded q_dot, reset() "
                "before each step)")
    else:
        what = (f"Consecutive cycles along the workload's entangling motion at {data['cycle_period_s'] * 1000:g} ms "
                "(bench/support/trajectory.hpp)")
    lines.append(what + ", each cycle timed on its own (steady_clock). \"flushed\": a write "
                 f"over {data['flush_bytes'] >> 20} MiB before every cycle (caches cold). \"minimum of P passes\": "
                 "the same cycles (one trajectory period of 5,000) run P times, the pipeline reset before each pass, each "
                 "cycle's time the least of its P: the code's own cost, without the delays an interrupt or a neighbour on this shared "
                 "machine adds to a cycle in one pass.")
    lines.append("")
    lines.append("| implementation | condition | cycles | p50 µs | p99 µs | p99.9 µs | max µs | mean µs | p50 ratio to reference | cycles with brakes |")
    lines.append("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    for r in runs:
        base = ref.get(condition(r))
        ratio = f"{base['p50_ns'] / r['p50_ns']:.2f}x" if base else "–"
        lines.append(f"| {r['implementation']} | {condition(r)} | {r['cycles']:,} | {us(r['p50_ns'])} | "
                     f"{us(r['p99_ns'])} | {us(r['p999_ns'])} | {us(r['max_ns'])} | {us(r['mean_ns'])} | {ratio} | {r['brakes']:,} |")
    lines.append("")
    report_common.write_markdown(args, lines)

    plt = report_common.pyplot()
    h = data["histogram"]
    lo, hi, bins = h["low_ns"], h["high_ns"], h["bins"]
    edges = [lo * (hi / lo) ** (k / bins) / 1000.0 for k in range(bins + 1)]
    fig, axes = plt.subplots(1, len(conditions), figsize=(6 * len(conditions), 4.5), sharey=True, squeeze=False)
    axes = axes[0]
    for ax, shown in zip(axes, conditions):
        for r in runs:
            if condition(r) != shown:
                continue
            total = sum(r["histogram"]) or 1
            ax.stairs([c / total for c in r["histogram"]], edges, label=f"{r['implementation']} (p50 {us(r['p50_ns'])} µs)")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("cycle time [µs]")
        ax.set_title(f"{data['model']}: {shown}")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    axes[0].set_ylabel("fraction of cycles")
    fig.tight_layout()
    fig.savefig(args.png, dpi=110)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
