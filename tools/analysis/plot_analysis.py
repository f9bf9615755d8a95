#!/usr/bin/env python3
"""PNG plots for `delta analyze <name>` from the CSV data it wrote (like the paper's figures)."""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def rows(path):
    return list(csv.DictReader(open(path)))


def joint_torque(d):
    data = rows(f"{d}/joint_torque.csv")
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for ax, mode in zip(axes, ["flight", "ground"]):
        r = [x for x in data if x["mode"] == mode]
        sc = ax.scatter([float(x["q1"]) for x in r], [float(x["q2"]) for x in r], c=[float(x["required_Nm"]) for x in r], cmap="viridis")
        ax.set_title(f"{mode}: required joint torque")
        ax.set_xlabel("q1 [rad]")
        ax.set_ylabel("q2 [rad]")
        fig.colorbar(sc, ax=ax, label="N m")
    fig.savefig(f"{d}/joint_torque.png", dpi=100, bbox_inches="tight")


def payload(d):
    r = rows(f"{d}/payload.csv")
    fig, ax = plt.subplots(figsize=(5, 3.5))
    ax.plot([float(x["width_m"]) for x in r], [float(x["max_payload_kg"]) for x in r], "o-")
    ax.set_xlabel("object width [m]")
    ax.set_ylabel("max payload [kg]")
    ax.set_title("Theoretical payload (3 links, equal joints)")
    fig.savefig(f"{d}/payload.png", dpi=100, bbox_inches="tight")


def ee_force(d):
    data = rows(f"{d}/ee_force.csv")
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for ax, axis in zip(axes, ["x", "y"]):
        r = [x for x in data if x["axis"] == axis]
        sc = ax.scatter([float(x["ee_x_m"]) for x in r], [float(x["ee_z_m"]) for x in r], c=[float(x["max_force_N"]) for x in r], cmap="plasma")
        ax.set_title(f"max end-effector force along +{axis}")
        ax.set_xlabel("end effector x [m] (CoG frame)")
        ax.set_ylabel("end effector z [m]")
        fig.colorbar(sc, ax=ax, label="N")
    fig.savefig(f"{d}/ee_force.png", dpi=100, bbox_inches="tight")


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
