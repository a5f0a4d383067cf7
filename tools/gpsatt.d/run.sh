# tools/gpsatt run and suite: docs/running.md. Sourced by tools/gpsatt.
#:   tools/gpsatt run [SCENARIO.toml ...]  simulate, fly, decode, evaluate, plot
#:   tools/gpsatt suite                    every thesis case, the reflector and nadir cases, their twins

# --- runs ----------------------------------------------------------------------
# tools/gpsatt run / suite: docs/running.md. Each run fills out/<name>/ (or
# out/suite/<case>/): params.toml, scenario.toml, truth.csv, telemetry.bin,
# the telemetry CSVs, report.json, report.md, figures/*.png, logs/*.log.

RUN_PRESET=host-release
RUN_TARGETS=(gpsatt-sim gpsatt-fsw gpsatt-tm gpsatt-eval)
PY=/usr/bin/python3
SUITE_CASES=(thesis-known thesis-unknown misalign-x-known misalign-y-known misalign-z-known
             misalign-x-unknown misalign-y-unknown misalign-z-unknown
             thesis-known-h80 thesis-unknown-h80    # the 80-unit network, same sky
             reflector-known reflector-unknown      # the reflector world (issue 12)
             thesis-known-nadir thesis-unknown-nadir    # the thesis flown nadir-pointing
             reflector-known-rbf reflector-unknown-rbf  # the radial-basis calibrator (issue 12 item 5)
             thesis-known-rbf thesis-unknown-rbf)
# The multipath cases: a twin with multipath removed (same seeds).
SUITE_TWINS=(thesis-known thesis-unknown reflector-known reflector-unknown
             thesis-known-nadir thesis-unknown-nadir)

run_build() {  # setup (host packages) and the four programs of the release build
  cmd_setup
  mkdir -p "$ROOT/out/logs"
  local log="$ROOT/out/logs/build-$RUN_PRESET.log"
  say "building ${RUN_TARGETS[*]} (preset $RUN_PRESET; log $log)"
  # A build tree configured before the programs existed has no rule for them:
  # configure it again (the build alone would only regenerate after failing).
  local mk="$ROOT/build/$RUN_PRESET/Makefile" t
  if [ -f "$mk" ]; then
    for t in "${RUN_TARGETS[@]}"; do
      if ! grep -q "^$t:" "$mk"; then
        cmake --preset "$RUN_PRESET" -S "$ROOT" >"$log" 2>&1 || { tail -n 20 "$log" >&2; die "configure of preset $RUN_PRESET failed (log: $log)"; }
        break
      fi
    done
  fi
  if ! configure_build "$RUN_PRESET" "${RUN_TARGETS[@]}" >"$log" 2>&1; then
    tail -n 20 "$log" >&2
    die "build of preset $RUN_PRESET failed (full log: $log)"
  fi
  RUN_BIN="$ROOT/build/$RUN_PRESET/bin"
}

# Prefix every line with [name], keep the whole stream in LOG, and thin the
# hourly progress lines on the terminal to one every 6 simulated hours (the
# per-task timing table stays in the log).
run_progress() {  # name log
  awk -v tag="[$1]" -v logf="$2" '
    { print > logf; fflush(logf) }
    /^gpsatt-sim: [0-9.]+\/[0-9.]+ h simulated/ {
      split($2, h, "/"); if ((h[1] + 0) % 6 != 0 && h[1] != h[2]) next }
    /^gpsatt-fsw: [0-9]+ frames \(/ { if (($2 + 0) % 72 != 0) next }
    /^gpsatt-fsw:   / { next }
    /^gpsatt-fsw: task execution time/ { print tag " gpsatt-fsw: per-task execution times: " logf > "/dev/stderr"; fflush("/dev/stderr"); next }
    { print tag " " $0 > "/dev/stderr"; fflush("/dev/stderr") }'
}

RUN_TIMEOUT_S=${GPSATT_RUN_TIMEOUT_S:-3600}  # a run that takes longer has hung: it fails

# The flight side of run_one, its standard input the uplink pipe: gpsatt-fsw
# on DIR/nv.bin (its non-volatile store). A `reset` fault of the scenario
# (docs/faults.md) makes the simulator wait with LOGS/reset.request once the
# flight module has read everything; then this kills gpsatt-fsw (SIGKILL: the
# frame in progress and any store write in progress are lost, as in a real
# reset) and starts a new one on the same pipe (this shell keeps it open)
# and the same store, and removes the marker. Each incarnation's telemetry
# goes to telemetry.K.bin; they are joined into telemetry.bin at the end.
run_fsw() {  # dir logs
  local dir="$1" logs="$2" marker="$2/reset.request" k=0 pid rc=0 killed deadline
  deadline=$((SECONDS + RUN_TIMEOUT_S))
  local -a nv=() dump=() st=()
  local cpu_ticks=""
  if "$RUN_BIN/gpsatt-fsw" --help 2>/dev/null | grep -q -- '--nv'; then nv=(--nv "$dir/nv.bin"); fi
  # RUN_DUMP_CALIBRATION=1 (tools/gpsatt.d/calibrators.sh): the final training
  # set and network into DIR/dump/ (docs/outputs.md, --dump-calibration).
  if [ "${RUN_DUMP_CALIBRATION:-0}" = 1 ]; then mkdir -p "$dir/dump"; dump=(--dump-calibration "$dir/dump"); fi
  while :; do
    "$RUN_BIN/gpsatt-fsw" --link fd:0 --tm "$dir/telemetry.$k.bin" --params "$dir/params.toml" \
      "${nv[@]}" "${dump[@]}" <&0 &
    pid=$!
    killed=0
    while kill -0 "$pid" 2>/dev/null; do
      # With the dump, also its CPU time (user + system, clock ticks: fields
      # 14 and 15 of /proc/PID/stat, last read at most 0.05 s before its end).
      if [ ${#dump[@]} -gt 0 ] && read -r -a st <"/proc/$pid/stat" 2>/dev/null; then
        cpu_ticks=$((st[13] + st[14]))
      fi
      if [ -e "$marker" ]; then
        kill -KILL "$pid" 2>/dev/null; killed=1; break
      fi
      if [ "$SECONDS" -gt "$deadline" ]; then
        kill -KILL "$pid" 2>/dev/null; killed=2; break
      fi
      sleep 0.05
    done
    wait "$pid" 2>/dev/null; rc=$?
    if [ "$killed" = 1 ]; then
      echo "reset $(cat "$marker" 2>/dev/null): gpsatt-fsw $k killed (exit $rc), $((k + 1)) started" >>"$logs/resets.log"
      k=$((k + 1))
      rm -f "$marker"
      continue
    fi
    [ "$killed" = 2 ] && rc=timeout
    # Exited by itself (end of stream, or a failure): a simulator waiting on a
    # reset must not hang, nor one still writing.
    rm -f "$marker"
    echo "$rc" >"$logs/fsw.rc"
    [ -z "$cpu_ticks" ] || echo "$cpu_ticks $(getconf CLK_TCK)" >"$logs/fsw.cpu_ticks"
    cat >/dev/null
    break
  done
  local i
  : >"$dir/telemetry.bin"
  for ((i = 0; i <= k; i++)); do
    cat "$dir/telemetry.$i.bin" >>"$dir/telemetry.bin" 2>/dev/null || true
    rm -f "$dir/telemetry.$i.bin"
  done
}

# One scenario into DIR: sim | fsw over a pipe (fd:1 -> fd:0), then the
# telemetry decoder, the evaluation (its summary table into DIR/summary.txt)
# and the plots. Returns non-zero with one "gpsatt: error:" line when any
# stage fails.
run_one() {  # scenario_file dir
  local f="$1" dir="$2" name logs t0 t1
  name=$("$PY" "$ROOT/tools/scenario_tool.py" name "$f") || return 2
  logs="$dir/logs"
  mkdir -p "$dir" "$logs"
  # Stale results of an earlier run must not survive a failed one.
  rm -rf "$dir/figures" "$dir/dump" "$logs"/*.rc
  rm -f "$dir"/telemetry.*.bin "$dir"/{faults.csv,nv.bin} "$logs"/{reset.request,resets.log}
  rm -f "$dir"/{scenario.toml,truth.csv,telemetry.bin,receiver.bin,attitude.csv,los.csv,calibration.csv} \
        "$dir"/{events.csv,health.csv,report.json,report.md,eval_los.csv,eval_epochs.csv,summary.txt,params.toml}
  "$PY" "$ROOT/tools/scenario_tool.py" params "$f" "$dir/params.toml" || return 2
  say "[$name] $f -> ${dir#"$ROOT"/}: simulator | flight module (two processes, a pipe)"
  t0=$SECONDS
  # The flight module starts once the simulator has accepted the scenario
  # (it writes DIR/scenario.toml before its first packet), so a bad file
  # gives the simulator's one line only. Exit codes go to logs/*.rc.
  (
    set +e
    { timeout "$RUN_TIMEOUT_S" "$RUN_BIN/gpsatt-sim" --scenario "$f" --out "$dir" --link fd:1 \
        --reset-marker "$logs/reset.request"; echo $? >"$logs/sim.rc"; } |
    {
      n=0
      while [ ! -e "$dir/scenario.toml" ] && [ ! -e "$logs/sim.rc" ] && [ $n -lt 600 ]; do
        sleep 0.05; n=$((n + 1))
      done
      if [ ! -e "$dir/scenario.toml" ] && [ -e "$logs/sim.rc" ]; then
        echo skipped >"$logs/fsw.rc"; cat >/dev/null
      else
        run_fsw "$dir" "$logs"
      fi
    }
  ) 2>&1 >/dev/null | run_progress "$name" "$logs/fly.log" || true
  local sim_rc fsw_rc
  sim_rc=$(cat "$logs/sim.rc" 2>/dev/null || echo killed)
  fsw_rc=$(cat "$logs/fsw.rc" 2>/dev/null || echo killed)
  if [ "$fsw_rc" = skipped ]; then
    say "error: [$name] the simulator rejected $f (exit $sim_rc; the line above); nothing flown"
    return 2
  fi
  if [ "$fsw_rc" != 0 ]; then
    say "error: [$name] the flight module failed (exit $fsw_rc; simulator exit $sim_rc); log ${logs#"$ROOT"/}/fly.log"
    return 1
  fi
  if [ "$sim_rc" != 0 ]; then
    say "error: [$name] the simulator failed (exit $sim_rc); log ${logs#"$ROOT"/}/fly.log"
    return 1
  fi
  t1=$SECONDS
  say "[$name] simulated and flown in $((t1 - t0)) s; decoding telemetry"
  # Telemetry carries GPS week and time of week; the CSVs count seconds from
  # the scenario epoch, as truth.csv does.
  local epoch_week epoch_tow
  read -r epoch_week epoch_tow < <("$PY" "$ROOT/tools/scenario_tool.py" epoch "$dir/scenario.toml")
  if ! "$RUN_BIN/gpsatt-tm" "$dir/telemetry.bin" --out "$dir" --epoch-week "$epoch_week" --epoch-tow "$epoch_tow" \
      2>&1 >"$logs/tm.out" | run_progress "$name" "$logs/tm.log"; then
    say "error: [$name] gpsatt-tm failed; log ${logs#"$ROOT"/}/tm.log"
    return 1
  fi
  say "[$name] evaluating"
  if ! "$RUN_BIN/gpsatt-eval" --run "$dir" 2>&1 >"$dir/summary.txt" | run_progress "$name" "$logs/eval.log"; then
    say "error: [$name] gpsatt-eval failed; log ${logs#"$ROOT"/}/eval.log"
    return 1
  fi
  if [ "${RUN_HEADLESS:-0}" = 1 ]; then  # campaign runs (tools/gpsatt.d/campaign.sh): no figures
    say "[$name] done in $((SECONDS - t0)) s (headless: no figures)"
    return 0
  fi
  say "[$name] drawing the figures"
  if ! "$PY" "$ROOT/tools/plots.py" "$dir" 2>&1 >"$logs/plots.out" | run_progress "$name" "$logs/plots.log"; then
    say "error: [$name] tools/plots.py failed; log ${logs#"$ROOT"/}/plots.log"
    return 1
  fi
  say "[$name] done in $((SECONDS - t0)) s"
}

run_summary() {  # name dir: the report's summary table and where things are, on stdout
  local name="$1" rel="${2#"$ROOT"/}"
  printf '\n== %s ==\n' "$name"
  cat "$2/summary.txt"
  cat <<TXT

before = raw: the LOS from the uncalibrated single differences and the attitude
         solved from them; after = calibrated: the same measurements through the
         trained network. Both over the same evaluation-phase epochs (the 12 h
         after the 24 h calibration window, those with a calibrated solution);
         "thesis" columns are the thesis's figures for the same case.
Report (figures beside the thesis's): $rel/report.md (and report.json)
Thesis-style figures (PNG) in $rel/figures/:
  los_distortion_map.png     LOS distortion over the field of view, before (top) / after (bottom)
  deformation_arrows.png     deformation arrows over the field of view, before / after
  sky_plot.png               visible GPS satellites, calibration and evaluation phases
  los_error_cdf.png          CDF of the residual LOS error, before / after
  attitude_error_cdf.png     CDF of the attitude error, before / after
  attitude_error_by_nsv.png  attitude error by number of visible satellites
  attitude_error_time.png    attitude error against time (evaluation phase)
  multipath_field.png        the simulated multipath field over the antenna-frame sky
TXT
}

cmd_run() {
  cd "$ROOT"
  local files=("$@") f
  [ ${#files[@]} -gt 0 ] || files=("config/scenarios/thesis-unknown.toml")
  for f in "${files[@]}"; do
    case "$f" in -*) die "run: unknown option '$f' (usage: tools/gpsatt run [SCENARIO.toml ...])" ;; esac
    [ -f "$f" ] || die "run: $f: no such scenario file"
    "$PY" "$ROOT/tools/scenario_tool.py" name "$f" >/dev/null || exit 2
  done
  run_build
  local failed=0 name rc
  local -a done_names=() done_dirs=()
  for f in "${files[@]}"; do
    name=$("$PY" "$ROOT/tools/scenario_tool.py" name "$f")
    rc=0
    run_one "$f" "$ROOT/out/$name" || rc=$?
    if [ "$rc" = 0 ]; then
      done_names+=("$name"); done_dirs+=("$ROOT/out/$name")
    else
      failed=$rc
    fi
  done
  local i
  for i in "${!done_names[@]}"; do run_summary "${done_names[$i]}" "${done_dirs[$i]}"; done
  return "$failed"
}

cmd_suite() {
  cd "$ROOT"
  [ $# -eq 0 ] || die "suite: no arguments expected (got '$1')"
  local c
  for c in "${SUITE_CASES[@]}"; do
    [ -f "config/scenarios/$c.toml" ] || die "suite: config/scenarios/$c.toml: no such scenario file"
  done
  run_build
  local s="$ROOT/out/suite" t0=$SECONDS failed=0
  mkdir -p "$s"
  local -a args=()
  for c in "${SUITE_CASES[@]}"; do
    run_one "config/scenarios/$c.toml" "$s/$c" || failed=1
    case "$c" in
      *-h80) args+=("$s/$c:$s/${c%-h80}-nomp") ;;  # same seeds: the thesis case's twin is its floor
      *-rbf) args+=("$s/$c:$s/${c%-rbf}-nomp") ;;  # the same
      *) args+=("$s/$c") ;;
    esac
  done
  for c in "${SUITE_TWINS[@]}"; do
    mkdir -p "$s/$c-nomp"
    "$PY" "$ROOT/tools/scenario_tool.py" twin "config/scenarios/$c.toml" "$c-nomp" "$s/$c-nomp/twin.toml" || exit 2
    run_one "$s/$c-nomp/twin.toml" "$s/$c-nomp" || failed=1
  done
  say "suite: writing ${s#"$ROOT"/}/summary.md"
  "$PY" "$ROOT/tools/suite_summary.py" --out "$s/summary.md" "${args[@]}" || failed=1
  cat <<TXT

before = raw (uncalibrated LOS and attitude), after = calibrated, over the same
evaluation epochs; D0 = the multipath-free twin's raw distortion (the noise floor).
Summary: ${s#"$ROOT"/}/summary.md (and summary.json); each case's report and figures:
${s#"$ROOT"/}/<case>/report.md and ${s#"$ROOT"/}/<case>/figures/*.png.
TXT
  say "suite: ${#SUITE_CASES[@]} cases and ${#SUITE_TWINS[@]} twins in $((SECONDS - t0)) s"
  return "$failed"
}

