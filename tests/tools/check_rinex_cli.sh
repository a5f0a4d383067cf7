#!/bin/sh
# RINEX end to end (docs/rinex.md): gpsatt-sim --rinex refuses a format other
# than 2 with one line and exit 2, writes the five files for format 2 and the
# same bytes on a replay; gpsatt-rinex turns them into a stream that
# gpsatt-fsw accepts whole; a bad file is one line FILE:LINE: what, exit 2.
# Usage: check_rinex_cli.sh BIN_DIR WORKDIR
set -u
bin="$1"; work="$2"
rm -rf "$work"; mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }

printf '[scenario]\ncalibration_hours = 1.0\nevaluation_hours = 1.0\n' > "$work/f0.toml"
"$bin/gpsatt-sim" --scenario "$work/f0.toml" --out "$work/f0" --rinex 2> "$work/err.txt"
rc=$?
[ "$rc" -eq 2 ] || fail "--rinex on format 0: exit $rc, expected 2"
grep -qx "gpsatt-sim: $work/f0.toml: --rinex needs \[receiver\] format = 2 (raw phase), not 0" "$work/err.txt" ||
  fail "--rinex on format 0: $(cat "$work/err.txt")"

printf '[scenario]\ncalibration_hours = 1.0\nevaluation_hours = 1.0\n[attitude]\nprofile = "nadir"\n[receiver]\nformat = 2\n' > "$work/f2.toml"
"$bin/gpsatt-sim" --scenario "$work/f2.toml" --out "$work/a" --rinex 2> /dev/null || fail "run failed"
"$bin/gpsatt-sim" --scenario "$work/a/scenario.toml" --out "$work/b" --rinex 2> /dev/null || fail "replay failed"
for f in antenna0.rnx antenna1.rnx antenna2.rnx antenna3.rnx nav.rnx; do
  [ -s "$work/a/rinex/$f" ] || fail "no rinex/$f"
  cmp -s "$work/a/rinex/$f" "$work/b/rinex/$f" || fail "replay differs in rinex/$f"
done
r="$work/a/rinex"
"$bin/gpsatt-rinex" --obs "$r/antenna0.rnx" "$r/antenna1.rnx" "$r/antenna2.rnx" "$r/antenna3.rnx" \
  --nav "$r/nav.rnx" --out "$work/rx.bin" --mode unknown --hidden 40 2> "$work/rx.txt" ||
  fail "gpsatt-rinex: $(cat "$work/rx.txt")"
grep -q ": 24 epochs (24 with a navigation fix)" "$work/rx.txt" || fail "gpsatt-rinex: $(cat "$work/rx.txt")"
"$bin/gpsatt-fsw" --link "file:$work/rx.bin" --tm "$work/tm.bin" 2> "$work/fsw.txt" || fail "gpsatt-fsw failed"
n=$(sed -n 's/.* \([0-9]*\) packets accepted, 0 rejected$/\1/p' "$work/fsw.txt")
[ -n "$n" ] || fail "gpsatt-fsw rejected packets: $(grep accepted "$work/fsw.txt")"
[ "$n" -eq "$(sed -n 's/.*, \([0-9]*\) packets, .*/\1/p' "$work/rx.txt")" ] || fail "gpsatt-fsw accepted $n packets"

head -c 200 "$r/nav.rnx" > "$work/cut.rnx"
"$bin/gpsatt-rinex" --obs "$r/antenna0.rnx" "$r/antenna1.rnx" "$r/antenna2.rnx" "$r/antenna3.rnx" \
  --nav "$work/cut.rnx" --out "$work/x.bin" 2> "$work/bad.txt"
rc=$?
[ "$rc" -eq 2 ] || fail "cut navigation file: exit $rc, expected 2"
[ "$(wc -l < "$work/bad.txt")" -eq 1 ] || fail "cut navigation file: not one line"
grep -qx "gpsatt-rinex: $work/cut.rnx:3: the file ends before END OF HEADER" "$work/bad.txt" ||
  fail "cut navigation file: $(cat "$work/bad.txt")"
echo "OK"
