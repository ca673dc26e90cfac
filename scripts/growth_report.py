#!/usr/bin/env python3
"""results/growth.md and a log-log results/growth.png from growth_bench's Google Benchmark JSON.

usage: growth_report.py GROWTH.json --md OUT.md --png OUT.png [--command "..."]

Per series (GrowthDistance/<backend>, GrowthCycle/<implementation>): median CPU time per cycle
against checked pairs, and the exponent of a least-squares fit cost ~ pairs^k in log-log.
"""
import math
import re

import report_common


def slope(points):
    if len(points) < 2:
        return float("nan")
    xs = [math.log(p) for p, _ in points]
    ys = [math.log(t) for _, t in points]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    sxx = sum((x - mx) ** 2 for x in xs)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx if sxx else float("nan")


def main():
    args = report_common.parse_args()
    data = report_common.load_json(args.json_file)
    series = {}
    for b in data.get("benchmarks", []):
        is_median = b.get("run_type") == "aggregate" and b.get("aggregate_name") == "median"
        is_single = b.get("run_type") == "iteration" and not any(
            x.get("run_type") == "aggregate" for x in data["benchmarks"])
        if not (is_median or is_single):
            continue
        m = re.match(r"(Growth\w+/[^/]+)/pairs:(\d+)", b["run_name"])
        if not m:
            continue
        scale = {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}[b.get("time_unit", "ns")]
        series.setdefault(m.group(1), []).append((int(m.group(2)), b["cpu_time"] * scale))
    for v in series.values():
        v.sort()
    pairs = sorted({p for v in series.values() for p, _ in v})
    lines = ["# Growth with the number of checked pairs", ""]
    lines.append("Synthetic humanoids (bench/support/synthetic_robot.hpp: a 3-link torso with a head, A arms of 7 "
                 "capsule links with a box hand and F fingers of 3 capsule phalanges; adjacent links excluded), "
                 "(A, F) from (1, 1) to (4, 6). Median CPU time per cycle [µs] along each model's entangling "
                 "trajectory at 1 ms. GrowthDistance: FK + the \"closest n_p\" query (exact culling where the "
                 "backend culls) + n_p selection; GrowthCycle: the whole cycle. k: exponent of a log-log "
                 "least-squares fit, cost ~ pairs^k.")
    lines.append("")
    lines.append("| series | " + " | ".join(f"{p:,} pairs" for p in pairs) + " | k |")
    lines.append("|---|" + "---:|" * len(pairs) + "---:|")
    for name, pts in series.items():
        by = dict(pts)
        cells = [f"{by[p]:.1f}" if p in by else "–" for p in pairs]
        lines.append(f"| {name} | " + " | ".join(cells) + f" | {slope(pts):.2f} |")
    lines.append("")
    refs = {n.split("/")[0]: dict(v) for n, v in series.items() if n.endswith("/reference")}
    lines.append("Ratio to the reference of the same family and size (higher is faster):")
    lines.append("")
    lines.append("| series | " + " | ".join(f"{p:,}" for p in pairs) + " |")
    lines.append("|---|" + "---:|" * len(pairs))
    for name, pts in series.items():
        ref = refs.get(name.split("/")[0], {})
        by = dict(pts)
        cells = [f"{ref[p] / by[p]:.2f}x" if p in by and p in ref else "–" for p in pairs]
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    lines.append("")
    report_common.write_markdown(args, lines)

    plt = report_common.pyplot()
    fig, ax = plt.subplots(figsize=(8, 5.5))
    for name, pts in series.items():
        style = "-o" if name.startswith("GrowthDistance") else "--s"
        ax.plot([p for p, _ in pts], [t for _, t in pts], style, label=f"{name} (k = {slope(pts):.2f})")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("checked pairs")
    ax.set_ylabel("median CPU time per cycle [µs]")
    ax.set_title("Cost per cycle against checked pairs (synthetic humanoids)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.png, dpi=110)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
