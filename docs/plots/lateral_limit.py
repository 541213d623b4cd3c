#!/usr/bin/env python3
"""Plots the paper hexarotor's attainable lateral thrust against direction (docs/allocation.md).

Usage: /usr/bin/python3 docs/plots/lateral_limit.py [path/to/fullact_eval] [airframe.params]
The numbers come from fullact_eval's "lateral_limit" op (the library's exact LP), at three normal
thrusts: hover weight and +-30 %.
"""
import json
import math
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
EVAL = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "build/release/boards/eval/fullact_eval")
AIRFRAME = sys.argv[2] if len(sys.argv) > 2 else os.path.join(ROOT, "boards/airframes/paper_hexa.params")
WEIGHT = 7.427 * 9.80665  # 72.83 N

dirs = [math.radians(d * 0.5) for d in range(721)]
levels = [("hover weight 72.8 N", WEIGHT), ("0.7 x weight", 0.7 * WEIGHT), ("1.3 x weight", 1.3 * WEIGHT)]
lines = [json.dumps({"op": "lateral_limit", "airframe": AIRFRAME, "normal_force_N": f, "direction": d})
         for _, f in levels for d in dirs]
out = subprocess.run([EVAL], input="\n".join(lines) + "\n", capture_output=True, text=True, check=True)
values = [json.loads(l)["lateral_max_N"] for l in out.stdout.splitlines()]

fig = plt.figure(figsize=(9, 4.2))
ax = fig.add_subplot(1, 2, 1, projection="polar")
ax2 = fig.add_subplot(1, 2, 2)
for k, (label, _) in enumerate(levels):
    v = values[k * len(dirs):(k + 1) * len(dirs)]
    ax.plot(dirs, v, label=label)
    ax2.plot([math.degrees(d) for d in dirs], v, label=label)
ax.set_theta_zero_location("N")   # body +x (forward) up
ax.set_theta_direction(-1)        # toward +y (right), clockwise as seen from above
ax.set_title("max lateral thrust [N], body frame", fontsize=10)
ax2.set_xlabel("direction from +x toward +y [deg]")
ax2.set_ylabel("max lateral thrust at zero torque [N]")
ax2.set_xticks(range(0, 361, 60))
ax2.grid(True)
ax2.legend(fontsize=8)
fig.suptitle("Paper hexarotor: attainable lateral thrust (exact LP)", fontsize=11)
fig.tight_layout()
dst = os.path.join(ROOT, "docs/plots/lateral_limit_paper_hexa.png")
fig.savefig(dst, dpi=110)
hover = values[:len(dirs)]
print(f"wrote {dst}; at hover weight min {min(hover):.2f} N, max {max(hover):.2f} N")
