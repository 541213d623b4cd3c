#!/usr/bin/python3
"""Plots FullAct SITL flight logs (the CSV written by fullact_sitl, columns in docs/logs.md).

Usage:
    /usr/bin/python3 boards/sitl/plot/plot_flight.py --out DIR LABEL=CSV [LABEL=CSV ...]

Writes into DIR:
    path.png      3-D path of every log with the waypoints, and the x-y top view
    attitude.png  roll, pitch and yaw of the vehicle against time, one panel per log (paper Fig. 7 b-f)
    tilt.png      tilt of the vehicle (solid) and of the attitude setpoint (dashed)
    thrust.png    body thrust setpoint x, y, z and the lateral thrust magnitude, one panel per log

Needs only numpy and matplotlib as Debian packages them (python3-numpy, python3-matplotlib); the Agg
backend, so no display is needed. Exit status 2 on bad arguments or unreadable logs.
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

REQUIRED = ["t_s", "x", "y", "z", "roll", "pitch", "yaw", "tilt", "tilt_sp", "thrust_sp_x",
            "thrust_sp_y", "thrust_sp_z", "lat_thrust", "pos_sp_x", "pos_sp_y", "pos_sp_z"]


class LogError(Exception):
    pass


def read_log(path):
    """Returns {column: numpy array} of one CSV log."""
    if not os.path.isfile(path):
        raise LogError(f"{path}: no such file")
    with open(path, "r", encoding="ascii") as f:
        header = f.readline().strip().split(",")
    missing = [c for c in REQUIRED if c not in header]
    if missing:
        raise LogError(f"{path}: not a FullAct SITL log, missing columns: {', '.join(missing)}")
    data = np.genfromtxt(path, delimiter=",", skip_header=1, dtype=float)
    if data.size == 0:
        raise LogError(f"{path}: no samples")
    data = np.atleast_2d(data)
    if data.shape[1] != len(header):
        raise LogError(f"{path}: {data.shape[1]} columns in the rows, {len(header)} in the header")
    return {name: data[:, i] for i, name in enumerate(header)}


def setpoints(log):
    """One marker per waypoint: the first finite position setpoint of each waypoint index, in flight
    order. Logs without waypoints (wp_index < 0 throughout) give none."""
    sp = np.column_stack([log["pos_sp_x"], log["pos_sp_y"], log["pos_sp_z"]])
    idx = log.get("wp_index", np.zeros(len(sp)))
    out = []
    seen = set()
    for i, p in enumerate(sp):
        k = int(idx[i]) if np.isfinite(idx[i]) else -1
        if k < 0 or k in seen or not np.all(np.isfinite(p)):
            continue
        seen.add(k)
        out.append(p)
    return np.array(out).reshape(-1, 3)


def plot_path(logs, out_dir):
    fig = plt.figure(figsize=(12, 5.5))
    ax3 = fig.add_subplot(1, 2, 1, projection="3d")
    ax2 = fig.add_subplot(1, 2, 2)
    for label, log in logs:
        # Altitude up (-z) reads naturally; North on x, East on y as in NED.
        line, = ax3.plot(log["x"], log["y"], -log["z"], label=label, linewidth=1.5)
        ax2.plot(log["y"], log["x"], color=line.get_color(), label=label, linewidth=1.5)
    sp = setpoints(logs[0][1])
    if len(sp):
        ax3.scatter(sp[:, 0], sp[:, 1], -sp[:, 2], color="k", marker="x", s=50, label="waypoints")
        ax2.scatter(sp[:, 1], sp[:, 0], color="k", marker="x", s=50, label="waypoints")
    ax3.set_xlabel("x (North) [m]")
    ax3.set_ylabel("y (East) [m]")
    ax3.set_zlabel("altitude -z [m]")
    ax3.set_title("Path")
    ax3.legend(loc="upper left", fontsize=8)
    ax2.set_xlabel("y (East) [m]")
    ax2.set_ylabel("x (North) [m]")
    ax2.set_title("Top view")
    ax2.set_aspect("equal", adjustable="datalim")
    ax2.grid(True, alpha=0.3)
    ax2.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "path.png"), dpi=110)
    plt.close(fig)


def panels(n):
    cols = 1 if n == 1 else 2
    rows = (n + cols - 1) // cols
    return rows, cols


def plot_panels(logs, out_dir, file_name, title, ylabel, draw):
    """One panel per log in a grid (the paper's figure layout); draw(ax, log) fills a panel."""
    rows, cols = panels(len(logs))
    fig, axes = plt.subplots(rows, cols, figsize=(6.5 * cols, 3.2 * rows), squeeze=False,
                             sharex=True)
    for k, (label, log) in enumerate(logs):
        ax = axes[k // cols][k % cols]
        draw(ax, log)
        ax.set_title(label)
        ax.set_ylabel(ylabel)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8, loc="best")
    for k in range(len(logs), rows * cols):
        axes[k // cols][k % cols].axis("off")
    for ax in axes[-1]:
        ax.set_xlabel("time [s]")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, file_name), dpi=110)
    plt.close(fig)


def plot_attitude(logs, out_dir):
    def draw(ax, log):
        t = log["t_s"]
        ax.plot(t, np.degrees(log["roll"]), label="roll")
        ax.plot(t, np.degrees(log["pitch"]), label="pitch")
        ax.plot(t, np.degrees(log["yaw"]), label="yaw")

    plot_panels(logs, out_dir, "attitude.png", "Vehicle attitude", "angle [deg]", draw)


def plot_tilt(logs, out_dir):
    fig, ax = plt.subplots(figsize=(9, 4))
    for label, log in logs:
        line, = ax.plot(log["t_s"], np.degrees(log["tilt"]), label=f"{label}")
        ax.plot(log["t_s"], np.degrees(log["tilt_sp"]), "--", color=line.get_color(), linewidth=0.8,
                label=f"{label} setpoint")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("tilt [deg]")
    ax.set_title("Tilt of the vehicle (solid) and of the attitude setpoint (dashed)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, ncol=2)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "tilt.png"), dpi=110)
    plt.close(fig)


def plot_thrust(logs, out_dir):
    def draw(ax, log):
        t = log["t_s"]
        ax.plot(t, log["thrust_sp_x"], label="x")
        ax.plot(t, log["thrust_sp_y"], label="y")
        ax.plot(t, log["thrust_sp_z"], label="z")
        ax.plot(t, log["lat_thrust"], "k--", linewidth=0.9, label="|lateral|")

    plot_panels(logs, out_dir, "thrust.png", "Body thrust setpoint (FRD)", "normalized thrust", draw)


def main(argv):
    parser = argparse.ArgumentParser(description="Plot FullAct SITL CSV logs.")
    parser.add_argument("--out", required=True, help="directory for the PNG files")
    parser.add_argument("logs", nargs="+", metavar="LABEL=CSV", help="a label and a CSV log")
    args = parser.parse_args(argv)
    logs = []
    try:
        for item in args.logs:
            label, sep, path = item.partition("=")
            if not sep or not label or not path:
                raise LogError(f"'{item}': expected LABEL=CSV")
            logs.append((label, read_log(path)))
    except LogError as e:
        print(f"plot_flight.py: {e}", file=sys.stderr)
        return 2
    os.makedirs(args.out, exist_ok=True)
    plot_path(logs, args.out)
    plot_attitude(logs, args.out)
    plot_tilt(logs, args.out)
    plot_thrust(logs, args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
