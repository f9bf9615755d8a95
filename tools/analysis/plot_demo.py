#!/usr/bin/env python3
"""Plots for the runtime demo report: received path and hop-latency histogram."""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(out):
    rows = list(csv.DictReader(open(f"{out}/samples.csv")))
    pose = [r for r in rows if r["topic"] == "pose"]
    echo = [r for r in rows if r["topic"] == "echo"]
    fig, ax = plt.subplots(figsize=(5, 5))
    ax.plot([float(r["x_m"]) for r in pose], [float(r["y_m"]) for r in pose], label="source (delta/demo/pose)")
    ax.plot([float(r["x_m"]) for r in echo], [float(r["y_m"]) for r in echo], "--", label="echo (delta/demo/echo)")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_aspect("equal")
    ax.legend()
    ax.set_title("Pose received over DDS")
    fig.savefig(f"{out}/path.png", dpi=100, bbox_inches="tight")
    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.hist([float(r["latency_us"]) for r in echo], bins=80)
    ax.set_xlabel("source tick -> echo publication [us]")
    ax.set_ylabel("samples")
    ax.set_yscale("log")
    fig.savefig(f"{out}/latency.png", dpi=100, bbox_inches="tight")


def sil(out):
    r = list(csv.DictReader(open(f"{out}/sil.csv")))
    fig, ax = plt.subplots(figsize=(6, 3.5))
    t = [float(x["t_s"]) for x in r]
    ax.plot(t, [float(x["z_m"]) for x in r], label="mocap z")
    ax.fill_between(t, 0, [float(x["armed"]) * max(0.1, max(float(y["z_m"]) for y in r)) for x in r], alpha=0.2, label="armed, lift command")
    ax.set_xlabel("simulated time [s]")
    ax.set_ylabel("height [m]")
    ax.legend()
    ax.set_title("SIL twin: open-loop hop")
    fig.savefig(f"{out}/sil_hop.png", dpi=100, bbox_inches="tight")


def hover(out):
    r = list(csv.DictReader(open(f"{out}/hover.csv")))
    t = [float(x["t_s"]) for x in r]
    fig, axes = plt.subplots(2, 1, figsize=(7, 5), sharex=True)
    for k in ["x_m", "y_m", "z_m"]:
        axes[0].plot(t, [float(x[k]) for x in r], label=k[0])
    axes[0].set_ylabel("position error [m]")
    axes[0].legend()
    for k in ["roll_rad", "pitch_rad", "yaw_rad"]:
        axes[1].plot(t, [float(x[k]) for x in r], label=k.split("_")[0])
    axes[1].set_ylabel("CoG attitude [rad]")
    axes[1].set_xlabel("hover time [s]")
    axes[1].legend()
    axes[0].set_title("SIL hover at 0.8 m: estimator + flight allocator + supervisor")
    fig.savefig(f"{out}/hover.png", dpi=100, bbox_inches="tight")


if __name__ == "__main__":
    if len(sys.argv) > 2 and sys.argv[2] == "sil":
        sil(sys.argv[1])
    elif len(sys.argv) > 2 and sys.argv[2] == "hover":
        hover(sys.argv[1])
    else:
        main(sys.argv[1])
