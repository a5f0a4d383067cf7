#!/usr/bin/env bash
# Runs one scenario through the simulator and the flight module as two
# processes joined by a pipe, decodes the telemetry, then a check.
#   run_chain.sh BIN_DIR SCENARIO PARAMS OUT_DIR CHECK
set -euo pipefail
bin="$1" scenario="$2" params="$3" out="$4" check="$5"
here="$(cd "$(dirname "$0")" && pwd)"
rm -rf "$out"
mkdir -p "$out"
"$bin/gpsatt-sim" --scenario "$scenario" --out "$out" --link fd:1 2>"$out/sim.log" |
  "$bin/gpsatt-fsw" --link fd:0 --tm "$out/telemetry.bin" --params "$params" 2>"$out/fsw.log"
tail -n 8 "$out/fsw.log"
"$bin/gpsatt-tm" "$out/telemetry.bin" --out "$out"
/usr/bin/python3 "$here/check_chain.py" "$check" "$out"
