#!/usr/bin/python3
"""Plots of `sca simulate` output (results/simulation/): Fig. 8 of the paper as reproduced,
energy over time, the emergency run and the campaign's minimum-distance histogram.

usage: scripts/plot_simulation.py DIR [DIR ...]   (each DIR holds a summary.json)

Writes PNGs next to each summary.json:
  fig8_throw.png       distance, repulsive force, damping force of the two closest pairs of the
                       undamped throw, the four zeta in one plot (paper's line styles)
  energy_throw.png     kinetic, field and total energy over time per zeta
  emergency.png        distance, force and d_ke / d_os of the pair that braked, and energies
  campaign_histogram.png  minimum distance per run, with and without the emergency logic
Needs only matplotlib (Debian python3-matplotlib).
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

STYLES = {0.0: ("tab:blue", "-"), 0.7: ("tab:green", "--"), 1.0: ("tab:red", ":"), 1.3: ("black", "-.")}


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    cols = {}
    for i, name in enumerate(header):
        values = [r[i] for r in body]
        try:
            cols[name] = [float(v) for v in values]
        except ValueError:
            cols[name] = values
    return cols


def style(zeta):
    return STYLES.get(round(zeta, 3), (None, "-"))


def fig8(d, runs):
    throws = [r for r in runs if r["scenario"] == "throw"]
    if not throws:
        return
    undamped = min(throws, key=lambda r: r["zeta"])
    # The two pairs the throw brings into the field closest (pairs inside d_start already at
    # the start, e.g. forearm / hand of one arm, are loaded before the throw).
    brought_in = [p for p in undamped["pairs"] if not p.get("inside_at_start")] or undamped["pairs"]
    pairs = ["|".join(p["pair"]) for p in brought_in[:2]]
    fig, axes = plt.subplots(3, len(pairs), figsize=(6 * len(pairs), 8), sharex=True, squeeze=False)
    for run in throws:
        cols = read_csv(os.path.join(d, run["csv"]))
        color, ls = style(run["zeta"])
        for c, pair in enumerate(pairs):
            if pair + ":d" not in cols:
                continue
            for row, (suffix, label) in enumerate([(":d", "distance d [m]"), (":F_rep", "repulsive force [N]"),
                                                   (":F_damp", "damping force [N]")]):
                ax = axes[row][c]
                ax.plot(cols["time"], cols[pair + suffix], color=color, ls=ls, label=f"zeta = {run['zeta']:g}")
                ax.set_ylabel(label)
                ax.grid(True, alpha=0.3)
            axes[0][c].set_title(pair.replace("|", " / "))
    for c in range(len(pairs)):
        axes[-1][c].set_xlabel("time [s]")
    axes[0][0].legend()
    fig.suptitle("Fig. 8 reproduced: throw of the left arm (Simbody, sca simulate)")
    fig.tight_layout()
    fig.savefig(os.path.join(d, "fig8_throw.png"), dpi=110)
    plt.close(fig)

    fig, ax = plt.subplots(1, 1, figsize=(8, 4.5))
    for run in throws:
        cols = read_csv(os.path.join(d, run["csv"]))
        color, ls = style(run["zeta"])
        total = [k + f for k, f in zip(cols["kinetic_energy"], cols["field_energy"])]
        ax.plot(cols["time"], total, color=color, ls=ls, lw=2, label=f"E_kin + E_field, zeta = {run['zeta']:g}")
        ax.plot(cols["time"], cols["field_energy"], color=color, ls=ls, lw=0.8, alpha=0.6)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("energy [J]")
    ax.set_title("Energy over time (thick: kinetic + field; thin: field)")
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(d, "energy_throw.png"), dpi=110)
    plt.close(fig)


def emergency(d, runs):
    for run in runs:
        if not run["scenario"].startswith(("emergency", "campaign_worst")) or not run["csv"]:
            continue
        cols = read_csv(os.path.join(d, run["csv"]))
        pair = "|".join(run.get("brake_pair") or run["min_distance_pair"])
        if pair + ":d" not in cols:
            pair = "|".join(run["pairs"][0]["pair"])
        fig, axes = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
        t = cols["time"]
        axes[0].plot(t, cols[pair + ":d"], label="d")
        axes[0].plot(t, cols[pair + ":d_ke"], ls="--", label="d_ke (36)")
        axes[0].plot(t, cols[pair + ":d_os"], ls=":", label="d_os")
        axes[0].axhline(0.0, color="k", lw=0.5)
        axes[0].set_ylabel("[m]")
        axes[0].legend()
        axes[1].plot(t, cols[pair + ":F_rep"], label="F_rep / F_max")
        axes[1].plot(t, cols[pair + ":F_damp"], label="damping force")
        axes[1].set_ylabel("[N]")
        axes[1].legend()
        axes[2].plot(t, cols["kinetic_energy"], label="kinetic")
        axes[2].plot(t, cols["field_energy"], label="field")
        axes[2].set_ylabel("[J]")
        axes[2].set_xlabel("time [s]")
        axes[2].legend()
        if run.get("brakes_engaged"):
            for ax in axes:
                ax.axvline(run["brake_time"], color="r", lw=0.8)
        for ax in axes:
            ax.grid(True, alpha=0.3)
        axes[0].set_title(f"{run['scenario']}: {pair.replace('|', ' / ')} (red line: brakes engaged)")
        fig.tight_layout()
        fig.savefig(os.path.join(d, f"{run['scenario']}.png"), dpi=110)
        plt.close(fig)


def campaign(d, summary):
    c = summary.get("campaign")
    if not c:
        return
    edges = c["histogram_bin_edges"]
    fig, ax = plt.subplots(1, 1, figsize=(9, 4.5))
    width = (edges[1] - edges[0]) / (len(c["groups"]) + 1)
    for g_index, g in enumerate(c["groups"]):
        label = f"{g['implementation']}, {'with' if g['emergency_logic'] else 'without'} (37): " \
                f"{g['runs_with_collision']}/{g['runs']} collide"
        xs = [e + width * g_index for e in edges[:-1]]
        ax.bar(xs, g["min_distance_histogram"], width=width, align="edge", label=label)
    ax.axvline(0.0, color="k", lw=0.8)
    ax.set_xlabel("minimum distance over the run [m] (outer bins open)")
    ax.set_ylabel("runs")
    ax.set_title(f"Campaign: {c['count']} random throws, energies {c['energy_min']:g}-{c['energy_max']:g} E_rep(0)")
    ax.legend(fontsize=8)
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(d, "campaign_histogram.png"), dpi=110)
    plt.close(fig)


def main(dirs):
    if not dirs:
        print(__doc__, file=sys.stderr)
        return 2
    for d in dirs:
        with open(os.path.join(d, "summary.json")) as f:
            summary = json.load(f)
        fig8(d, summary["runs"])
        emergency(d, summary["runs"])
        campaign(d, summary)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
