# tools/gpsatt test --rtklib: docs/ambiguity.md ("RTKLIB as an oracle"). Sourced by tools/gpsatt.
#:   tools/gpsatt test --rtklib                RTKLIB (Debian's librtklib-dev, its header from apt-get source) as a test oracle: the flight ephemeris unit against eph2pos; rnx2rtkp's moving base on the simulator's RINEX against the truth

# --- RTKLIB as a test oracle -------------------------------------------------------
# Debian's librtklib-dev ships /usr/lib/libRTKLib.so without rtklib.h; the
# header comes with the package's source, fetched once with `apt-get source
# rtklib` into build/rtklib-src/ (never into the flight image: only the
# oracle tests under tests/oracle/ include it). apt-get source needs deb-src
# lines: when none are reachable and this is root, a deb-src twin of the
# system's Debian sources is added (/etc/apt/sources.list.d/gpsatt-deb-src.*).
RTKLIB_PACKAGES=(rtklib librtklib-dev dpkg-dev)

rtklib_add_deb_src() {
  [ "$(id -u)" = 0 ] || die "test --rtklib: apt-get source rtklib needs deb-src lines; as root add them (a 'Types: deb-src' twin of /etc/apt/sources.list.d/debian.sources) and run again"
  local f="/etc/apt/sources.list.d/debian.sources"
  if [ -f "$f" ]; then
    sed 's/^Types: deb$/Types: deb-src/' "$f" >/etc/apt/sources.list.d/gpsatt-deb-src.sources
  elif [ -f /etc/apt/sources.list ]; then
    sed -n 's/^deb \(.*\)$/deb-src \1/p' /etc/apt/sources.list >/etc/apt/sources.list.d/gpsatt-deb-src.list
  else
    die "test --rtklib: no Debian sources to derive deb-src lines from"
  fi
  say "rtklib: added deb-src lines (/etc/apt/sources.list.d/gpsatt-deb-src.*); apt-get update"
  apt-get update -qq
}

rtklib_source() {  # prints the directory that holds rtklib.h, fetching the source once
  local dir="$ROOT/build/rtklib-src" h
  h=$(find "$dir" -maxdepth 3 -name rtklib.h -path '*/src/*' 2>/dev/null | head -n 1)
  if [ -n "$h" ]; then
    dirname "$h"
    return 0
  fi
  apt-cache showsrc rtklib >/dev/null 2>&1 || rtklib_add_deb_src
  mkdir -p "$dir"
  say "rtklib: apt-get source rtklib into ${dir#"$ROOT"/}/ (the header libRTKLib.so ships without)"
  (cd "$dir" && apt-get source -qq rtklib >"$dir/apt-get-source.log" 2>&1) ||
    { tail -n 20 "$dir/apt-get-source.log" >&2; die "test --rtklib: apt-get source rtklib failed (log ${dir#"$ROOT"/}/apt-get-source.log)"; }
  h=$(find "$dir" -maxdepth 3 -name rtklib.h -path '*/src/*' | head -n 1)
  [ -n "$h" ] || die "test --rtklib: no src/rtklib.h in the source apt-get fetched into $dir"
  dirname "$h"
}

cmd_test_rtklib() {
  [ $# -eq 0 ] || die "test --rtklib: no arguments expected (got '$1')"
  cd "$ROOT"
  cmd_setup --also "${RTKLIB_PACKAGES[@]}"
  [ -f /usr/lib/libRTKLib.so ] || die "test --rtklib: /usr/lib/libRTKLib.so not found (apt-get install librtklib-dev)"
  local inc
  inc=$(rtklib_source) || exit 1
  say "rtklib: configuring preset host with GPSATT_RTKLIB_INCLUDE=${inc#"$ROOT"/}"
  cmake --preset host -S "$ROOT" -DGPSATT_RTKLIB_INCLUDE="$inc" >/dev/null
  cmake --build "$ROOT/build/host" -j "$JOBS" --target test_rtklib_oracle gpsatt-sim gpsatt-fsw gpsatt-tm gpsatt-rinex
  run_ctest host -L oracle
}
