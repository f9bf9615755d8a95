#!/usr/bin/env python3
"""Plots of a scenario run (DIR/<name>.csv), laid out like the paper's figures. A recorder CSV gives
the trajectory against its reference (none on the ground), position and attitude errors, thrusts,
vectoring and joint angles, and power (DIR/<name>.png); a stand-up CSV (target and measured
baselink roll) gives the stand-up tracking plot (DIR/<name>_profile.png); a door push CSV (the door_open
scenario's door_push.csv) gives the panels of the paper's door figure that the recorder's plot has
not: the end effector and the handle in the xy plane, the heading, the commanded yaw angular
acceleration, the handle's force and the door's travel (DIR/<name>.png).
Usage: plot_scenario.py DIR NAME"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def column(rows, key):
    return [float(r[key]) for r in rows]


def world_xy(ax, title):
    """A path panel in the world's xy plane, to scale."""
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.legend()
    ax.set_title(title)


def stand_up(out, name, rows):
    t = column(rows, "t_s")
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(t, column(rows, "target_roll_rad"), "--", label="target")
    ax.plot(t, column(rows, "roll_rad"), label="baselink roll")
    ax.plot(t, column(rows, "pitch_rad"), label="baselink pitch")
    ax.set_xlabel("t since stand [s]")
    ax.set_ylabel("[rad]")
    ax.legend()
    ax.set_title(name)
    fig.tight_layout()
    fig.savefig(f"{out}/{name}_profile.png", dpi=90)


def door_push(out, name, rows):
    t = column(rows, "t_s")
    pushing = [r["pushing"] == "1" for r in rows]
    fig, axes = plt.subplots(2, 2, figsize=(11, 8))
    ax = axes[0][0]
    ax.plot(column(rows, "ee_x_m"), column(rows, "ee_y_m"), label="end effector")
    ax.plot(column(rows, "handle_x_m"), column(rows, "handle_y_m"), "--", label="handle")
    world_xy(ax, "xy plane of the world")
    ax = axes[0][1]
    ax.plot(t, column(rows, "heading_rad"))
    ax.set_ylabel("heading (yaw of the links' plane) [rad]")
    ax = axes[1][0]
    ax.plot(t, column(rows, "yaw_alpha_cmd_radps2"), label="commanded yaw acceleration [rad/s^2]")
    ax.plot(t, column(rows, "yaw_torque_cmd_Nm"), label="commanded yaw torque [N m]")
    ax.axhline(0, color="k", linewidth=0.5)
    ax.set_xlabel("t since the entry turn [s]")
    ax.legend()
    ax = axes[1][1]
    ax.plot(t, column(rows, "handle_force_N"), label="handle force, the twin's [N]")
    ax.plot(t, column(rows, "force_est_N"), label="estimated from the thrusts [N]")
    ax.axhline(7.0, color="k", linestyle=":", label="door friction 7 N")
    ax.set_xlabel("t since the entry turn [s]")
    ax.legend(loc="upper left")
    travel = ax.twinx()
    travel.plot(t, column(rows, "door_travel_m"), color="C3", label="door travel [m]")
    travel.set_ylabel("door travel [m]")
    travel.legend(loc="lower right")
    ends = [t[i] for i in range(len(t)) if pushing[i]]
    if ends:
        for a in (axes[0][1], axes[1][0], axes[1][1]):
            a.axvspan(ends[0], ends[-1], color="0.9", zorder=0)
    fig.suptitle(f"{name} (shaded: the push)")
    fig.tight_layout()
    fig.savefig(f"{out}/{name}.png", dpi=90)


def main(out, name):
    rows = list(csv.DictReader(open(f"{out}/{name}.csv")))
    if not rows:
        raise SystemExit(f"{out}/{name}.csv: no samples")
    if "target_roll_rad" in rows[0]:
        return stand_up(out, name, rows)
    if "handle_force_N" in rows[0]:
        return door_push(out, name, rows)
    t = column(rows, "t_s")
    fig, axes = plt.subplots(3, 2, figsize=(11, 10))
    ax = axes[0][0]
    if any(float(r["ref_x"]) or float(r["ref_y"]) for r in rows):
        ax.plot(column(rows, "ref_x"), column(rows, "ref_y"), "--", label="reference")
    ax.plot(column(rows, "x_m"), column(rows, "y_m"), label="CoG (estimate)")
    world_xy(ax, "trajectory")
    ax = axes[0][1]
    for k in "xyz":
        ax.plot(t, column(rows, f"err_{k}"), label=f"e_{k}")
    ax.set_ylabel("position error [m]")
    ax.legend()
    ax = axes[1][0]
    for k in ("roll", "pitch", "yaw"):
        ax.plot(t, column(rows, f"{k}_rad"), label=k)
    ax.set_ylabel("CoG attitude [rad]")
    ax.legend()
    ax = axes[1][1]
    for i in (1, 2, 3):
        ax.plot(t, column(rows, f"thrust{i}_N"), label=f"rotor {i}")
    ax.axhline(26.5, color="k", linestyle=":", label="limit")
    ax.set_ylabel("thrust [N]")
    ax.legend()
    ax = axes[2][0]
    for i in (1, 2, 3):
        ax.plot(t, column(rows, f"phi{i}_rad"), label=f"phi {i}")
    for j in (1, 2):
        ax.plot(t, column(rows, f"q{j}_rad"), "--", label=f"joint {j}")
    ax.set_ylabel("angle [rad]")
    ax.set_xlabel("t [s]")
    ax.legend()
    ax = axes[2][1]
    ax.plot(t, column(rows, "power_W"))
    ax.set_ylabel("rotor power [W]")
    ax.set_xlabel("t [s]")
    rec = [r for r in rows if r["recording"] == "1"]
    if rec:
        for a in axes.flat[1:]:
            a.axvspan(float(rec[0]["t_s"]), float(rec[-1]["t_s"]), color="0.9", zorder=0)
    fig.suptitle(f"{name} (shaded: measured interval)")
    fig.tight_layout()
    fig.savefig(f"{out}/{name}.png", dpi=90)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
