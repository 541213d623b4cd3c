#!/usr/bin/env bash
# `make sitl`: flies the paper's two-waypoint scenario once per attitude strategy, prints the table
# and plots the flights as the paper's figure. Usage: run_paper_scenario.sh BUILD_DIR OUT_DIR
set -euo pipefail
build=${1:-build/release}
out=${2:-out/sitl}
root=$(cd "$(dirname "$0")/../.." && pwd)
sitl="$build/boards/sitl/runner/fullact_sitl"
scenario="$root/boards/sitl/scenarios/paper_waypoints.yaml"
strategies=(full_tilt min_tilt zero_tilt fixed_tilt fixed_attitude)

mkdir -p "$out"
for mode in 0 1 2 3 4; do
  "$sitl" --scenario "$scenario" --out "$out/${strategies[$mode]}" --set FA_ATT_MODE=$mode --quiet \
    >/dev/null
done

/usr/bin/python3 - "$out" "${strategies[@]}" <<'PY'
import json, sys
out, names = sys.argv[1], sys.argv[2:]
print(f"{'strategy':<16}{'max tilt':>10}{'max |roll|':>12}{'max |pitch|':>13}{'wp 1 [s]':>10}{'wp 2 [s]':>10}")
for n in names:
    s = json.load(open(f"{out}/{n}/summary.json"))
    wp = [("%.2f" % t) if t is not None else "never" for t in s["waypoint_reached_s"]]
    wp += ["-"] * (2 - len(wp))
    print(f"{n:<16}{s['max_tilt_deg']:>9.2f}°{s['max_abs_roll_deg']:>11.2f}°{s['max_abs_pitch_deg']:>12.2f}°"
          f"{wp[0]:>10}{wp[1]:>10}")
PY

args=()
for n in "${strategies[@]}"; do args+=("$n=$out/$n/flight.csv"); done
/usr/bin/python3 "$root/boards/sitl/plot/plot_flight.py" --out "$out/plots" "${args[@]}" >/dev/null
echo "logs:  $out/<strategy>/flight.{csv,ulg}, summary.json"
echo "plots: $(ls "$out"/plots/*.png | tr '\n' ' ')"
