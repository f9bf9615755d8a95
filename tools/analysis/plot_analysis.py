#!/usr/bin/env python3
"""PNG plots for `delta analyze <name>` from the CSV data it wrote (like the paper's figures)."""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def rows(path):
    return list(csv.DictReader(open(path)))


def scatter_pair(d, csv_name, key, groups, x, y, value, titles, labels, colorbar, png, cmap):
    """Two side-by-side scatter plots of `value` over (x, y), one per group of rows."""
    data = rows(f"{d}/{csv_name}")
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for ax, group, title in zip(axes, groups, titles):
        r = [row for row in data if row[key] == group]
        sc = ax.scatter([float(row[x]) for row in r], [float(row[y]) for row in r], c=[float(row[value]) for row in r], cmap=cmap)
        ax.set_title(title)
        ax.set_xlabel(labels[0])
        ax.set_ylabel(labels[1])
        fig.colorbar(sc, ax=ax, label=colorbar)
    fig.savefig(f"{d}/{png}", dpi=100, bbox_inches="tight")


def joint_torque(d):
    scatter_pair(d, "joint_torque.csv", "mode", ["flight", "ground"], "q1", "q2", "required_Nm",
                 ["flight: required joint torque", "ground: required joint torque"], ["q1 [rad]", "q2 [rad]"], "N m",
                 "joint_torque.png", "viridis")


def payload(d):
    r = rows(f"{d}/payload.csv")
    fig, ax = plt.subplots(figsize=(5, 3.5))
    ax.plot([float(x["width_m"]) for x in r], [float(x["max_payload_kg"]) for x in r], "o-")
    ax.set_xlabel("object width [m]")
    ax.set_ylabel("max payload [kg]")
    ax.set_title("Theoretical payload (3 links, equal joints)")
    fig.savefig(f"{d}/payload.png", dpi=100, bbox_inches="tight")


def ee_force(d):
    scatter_pair(d, "ee_force.csv", "axis", ["x", "y"], "ee_x_m", "ee_z_m", "max_force_N",
                 ["max end-effector force along +x", "max end-effector force along +y"],
                 ["end effector x [m] (CoG frame)", "end effector z [m]"], "N", "ee_force.png", "plasma")


def alloc_bench(d):
    r = rows(f"{d}/alloc_bench.csv")
    solvers = sorted({x["solver"] for x in r})
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.5))
    for key, ax in zip(["mean_iterations", "mean_us"], axes):
        for i, s in enumerate(solvers):
            xs = [int(x["links"]) + 0.25 * (i - 1) for x in r if x["solver"] == s]
            ax.bar(xs, [float(x[key]) for x in r if x["solver"] == s], width=0.25, label=s)
        ax.set_xlabel("links")
        ax.set_ylabel(key)
        ax.legend()
    fig.savefig(f"{d}/alloc_bench.png", dpi=100, bbox_inches="tight")


if __name__ == "__main__":
    name, out = sys.argv[1], sys.argv[2]
    plots = {"joint-torque": joint_torque, "payload": payload, "ee-force": ee_force, "alloc-bench": alloc_bench}
    if name in plots:
        plots[name](out)
