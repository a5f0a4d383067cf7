#include "sim/broadcast_ephemeris.hpp"

#include <cmath>
#include <string>

#include "sim/constants.hpp"
#include "tests/sim/isgps200_user.hpp"

#include "CppUTest/TestHarness.h"

using namespace gpsatt::sim;

namespace {

// Worst distance (m) between the user algorithm's ECEF position and the
// truth rotated to ECEF, over sets at toe = 0, 2 h, ... and times up to 2 h
// either side of each toe.
double worstError(const std::vector<GpsSatellite>& sats, const GpsTime& epoch) {
  double worst = 0.0;
  for (const auto& s : sats) {
    for (int set = 0; set < 4; ++set) {
      const double t_toe = 7200.0 * set;
      const BroadcastEphemeris eph = makeBroadcastEphemeris(s, epoch, t_toe, set);
      for (double dt = -7200.0; dt <= 7200.0; dt += 900.0) {
        const double t = t_toe + dt;
        const GpsTime g = addSeconds(epoch, t);
        const Eigen::Vector3d truth = ecefPosition(propagate(s.elements, k::kMu, t).r, t);
        const Eigen::Vector3d user = gpsatt::simtest::isgps200Position(eph, g.week, g.tow);
        worst = std::fmax(worst, (user - truth).norm());
      }
    }
  }
  return worst;
}

}  // namespace

TEST_GROUP(BroadcastEphemeris){};

TEST(BroadcastEphemeris, TheUserAlgorithmReproducesTheThesisTruthBelowAMicrometre) {
  CHECK_TRUE(worstError(thesisConstellation(), GpsTime{1134, 0.0}) < 1e-6);
  // An epoch in mid-week: OMEGA0 carries the epoch's time of week.
  CHECK_TRUE(worstError(thesisConstellation(), GpsTime{1134, 345678.0}) < 1e-6);
}

TEST(BroadcastEphemeris, TheUserAlgorithmReproducesTheYumaTruthAcrossTheWeekRollover) {
  const std::string path =
      std::string(GPSATT_SOURCE_DIR) + "/config/almanacs/yuma-week1134-2001.txt";
  const GpsTime epoch{1134, 589824.0};  // sets at 2 h and later fall in week 1135
  CHECK_TRUE(worstError(loadYuma(path, epoch), epoch) < 1e-6);
}

TEST(BroadcastEphemeris, TheSetHasNoHarmonicCorrectionsAndItsToeIsTheBroadcastTime) {
  const auto sats = thesisConstellation();
  const BroadcastEphemeris eph =
      makeBroadcastEphemeris(sats[5], GpsTime{1134, 600000.0}, 7200.0, 3);
  LONGS_EQUAL(1135, eph.week);
  DOUBLES_EQUAL(2400.0, eph.toe, 1e-9);
  LONGS_EQUAL(6, eph.prn);
  LONGS_EQUAL(3, eph.iode);
  DOUBLES_EQUAL(0.0, eph.cuc + eph.cus + eph.crc + eph.crs + eph.cic + eph.cis, 0.0);
  DOUBLES_EQUAL(std::sqrt(26560.0e3), eph.sqrt_a, 1e-9);
}
