# tools/gpsatt faults: docs/faults.md ("The fault campaign"). Sourced by tools/gpsatt.
#:   tools/gpsatt faults [--ci] [--only A,B] [--jobs N] [--out DIR] [--strict] [BASE.toml]   the fault campaign (issue 11): out/faults/summary.md

# --- the fault campaign ----------------------------------------------------------
# 1. The base scenario (default config/scenarios/thesis-unknown.toml; the mode
#    is a dimension) simulated alone into DIR/sky/ (truth: which PRNs are in
#    view when, so that a PRN fault lands on a satellite in view).
# 2. tools/faults_campaign.py plan writes DIR/faults.toml: one case a fault
#    class plus the nominal twin, x both calibration modes (--ci: 8 classes).
# 3. The campaign runs it headless through GNU parallel into DIR/campaign/
#    (resumable: the same command skips the runs already finished), every
#    run with its training set dumped (--dump-calibration).
# 4. tools/faults_campaign.py report: DIR/summary.md and summary.json.
# Exit 1 when a run crashed or hung; with --strict also when a check failed.

cmd_faults() {
  cd "$ROOT"
  local base="$ROOT/config/scenarios/thesis-unknown.toml" out="$ROOT/out/faults" jobs="" ci=0 strict=0 seen=0 only=""
  while [ $# -gt 0 ]; do
    case "$1" in
      --ci) ci=1 ;;
      --strict) strict=1 ;;
      --only) [ -n "${2:-}" ] || die "faults: --only needs class names (docs/faults.md)"; only="$2"; shift ;;
      --jobs) [[ "${2:-}" =~ ^[1-9][0-9]*$ ]] || die "faults: --jobs needs a positive number"; jobs="$2"; shift ;;
      --out) [ -n "${2:-}" ] || die "faults: --out needs a directory"; out="$2"; shift ;;
      -*) die "faults: unknown option '$1' (usage: tools/gpsatt faults [--ci] [--only A,B] [--jobs N] [--out DIR] [--strict] [BASE.toml])" ;;
      *) [ "$seen" = 0 ] || die "faults: one base scenario expected (got '$base' and '$1')"; base="$1"; seen=1 ;;
    esac
    shift
  done
  [ -f "$base" ] || die "faults: $base: no such scenario file"
  local t0=$SECONDS
  cmd_setup --also "${CAMPAIGN_PACKAGES[@]}"
  campaign_bin
  mkdir -p "$out"
  out="$(cd "$out" && pwd)"
  say "faults: the sky of $(basename "$base") (the simulator alone, into ${out#"$ROOT"/}/sky/)"
  rm -rf "$out/sky"
  mkdir -p "$out/sky"
  "$RUN_BIN/gpsatt-sim" --scenario "$base" --out "$out/sky" --link "file:$out/sky/receiver.bin" \
    >"$out/sky/sim.log" 2>&1 || { cat "$out/sky/sim.log" >&2; die "faults: the simulator refused $base"; }
  rm -f "$out/sky/receiver.bin"
  local -a popt=()
  [ "$ci" = 1 ] && popt=(--ci)
  [ -n "$only" ] && popt+=(--only "$only")
  "$PY" "$ROOT/tools/faults_campaign.py" plan "$out/sky" "$base" "$out/faults.toml" "${popt[@]}" >/dev/null || exit 2
  local dir="$out/campaign"
  mkdir -p "$dir"
  "$PY" "$CAMPAIGN_PY" expand "$out/faults.toml" --out "$dir" --sim "$RUN_BIN/gpsatt-sim" >&2 || exit 2
  local rc=0
  export RUN_DUMP_CALIBRATION=1  # every run: its training set and network into RUN_DIR/dump/
  campaign_local "$dir" "${jobs:-$(nproc)}" || rc=$?
  unset RUN_DUMP_CALIBRATION
  say "faults: judging every class against its nominal twin"
  local -a ropt=()
  [ "$strict" = 1 ] && ropt=(--strict)
  "$PY" "$ROOT/tools/faults_campaign.py" report "$dir" "$out" "${ropt[@]}" >/dev/null || rc=1
  say "faults: ${out#"$ROOT"/}/summary.md (and summary.json; the runs in ${dir#"$ROOT"/}/runs/); $((SECONDS - t0)) s"
  return "$rc"
}
