#include "sim/broadcast_ephemeris.hpp"

#include <cmath>

#include "sim/constants.hpp"

namespace gpsatt::sim {

BroadcastEphemeris makeBroadcastEphemeris(const GpsSatellite& sat, const GpsTime& epoch,
                                          double t_toe, int iode) {
  const KeplerElements& el = sat.elements;
  const GpsTime toe = addSeconds(epoch, t_toe);
  BroadcastEphemeris b;
  b.prn = sat.prn;
  b.week = toe.week;
  b.toe = toe.tow;
  b.toc = toe.tow;
  b.sqrt_a = std::sqrt(el.a);
  b.e = el.e;
  b.i0 = el.i;
  b.omega = el.argp;
  b.m0 = wrapPi(el.m0 + meanMotion(el.a, k::kMu) * t_toe);
  b.omega0 = wrapPi(
      el.raan - k::kEarthRotationRate *
                    (static_cast<double>(toe.week - epoch.week) * k::kSecondsPerWeek - epoch.tow));
  b.iode = iode % 256;
  return b;
}

}  // namespace gpsatt::sim
