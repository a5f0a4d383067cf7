#include "tools/eval/thesis.hpp"

#include <string>

namespace gpsatt::eval {
namespace {

constexpr std::nullopt_t kNone = std::nullopt;

// The thesis's results in arc-minutes, copied from docs/method.md section 9
// (the thesis's tables 6.1 to 6.14 and its CDF plots). Where the table gives
// only a total (the same raw data as another case), the axes are empty.
// The table below is laid out as the thesis's tables: not reformatted.
// clang-format off
std::array<ThesisCase, 8> make_cases() {
  std::array<ThesisCase, 8> c{};
  c[0] = ThesisCase{"thesis-known", "attitude known", "6.1, 6.2",
                    {4.371, 2.426, 0.820, 5.067}, {1.781, 0.933, 0.664, 2.116},
                    {17.416, 10.075, 18.364, 27.237}, {6.312, 4.341, 7.814, 10.842},
                    150.0, 30.0, 40.0, 20.0, 29.0, 20.0,
                    "CDF read-outs from the plots; calibrated attitude error with 3 visible satellites 29, "
                    "with 4 about 20; over the 12 h errors spread over 10-80 before and 10-40 after"};
  c[1] = ThesisCase{"thesis-unknown", "attitude unknown", "6.13, 6.14",
                    {kNone, kNone, kNone, 5.067}, {2.498, 1.491, 0.791, 3.014},
                    {kNone, kNone, kNone, 27.237}, {7.820, 5.427, 9.082, 13.156},
                    150.0, 40.0, kNone, kNone, 32.5, 25.0,
                    "CDF read-out from the plots; calibrated attitude error with 3 visible satellites 32.5, "
                    "with 4 about 25"};
  c[2] = ThesisCase{"misalign-x-known", "known, misalignment about x, no multipath, no noise", "6.3, 6.4",
                    {9.862, 0.134, 0.207, 9.865}, {1.1, 0.110, 0.160, 1.133},
                    {0.682, 0.810, 0.574, 1.202}, {0.320, 0.381, 0.264, 0.565},
                    kNone, kNone, kNone, kNone, kNone, kNone, "after x is approximate in the source (~1.1)"};
  c[3] = ThesisCase{"misalign-y-known", "known, misalignment about y", "6.5, 6.6",
                    {0.802, 8.914, 0.281, 8.953}, {0.159, 1.938, 0.198, 1.954},
                    {kNone, kNone, kNone, 1.292}, {0.470, 0.583, 0.383, 0.840},
                    kNone, kNone, kNone, kNone, kNone, kNone, ""};
  c[4] = ThesisCase{"misalign-z-known", "known, misalignment about z", "6.7, 6.8",
                    {0.802, 0.514, 9.881, 9.926}, {0.159, 0.203, 2.012, 2.028},
                    {kNone, kNone, kNone, 1.418}, {0.332, 0.297, 0.372, 0.580},
                    kNone, kNone, kNone, kNone, kNone, kNone, ""};
  c[5] = ThesisCase{"misalign-x-unknown", "unknown, misalignment about x", "6.9, 6.10",
                    {kNone, kNone, kNone, 9.219}, {3.089, 0.391, 0.418, 3.141},
                    {kNone, kNone, kNone, 1.384}, {0.691, 0.589, 0.497, 1.085},
                    kNone, kNone, kNone, kNone, kNone, kNone, ""};
  c[6] = ThesisCase{"misalign-y-unknown", "unknown, misalignment about y", "6.11, 6.12",
                    {kNone, kNone, kNone, 9.929}, {0.316, 3.638, 0.379, 3.671},
                    {kNone, kNone, kNone, 1.371}, {0.628, 0.612, 0.431, 0.977},
                    kNone, kNone, kNone, kNone, kNone, kNone, ""};
  c[7] = ThesisCase{"misalign-z-unknown", "unknown, misalignment about z", "6.11, 6.12 bis",
                    {kNone, kNone, kNone, 9.118}, {0.316, 0.638, 2.012, 2.134},
                    {kNone, kNone, kNone, 1.298}, {0.598, 0.527, 0.713, 1.069},
                    kNone, kNone, kNone, kNone, kNone, kNone, ""};
  return c;
}
// clang-format on

}  // namespace

const std::array<ThesisCase, 8>& thesis_cases() {
  static const std::array<ThesisCase, 8> cases = make_cases();
  return cases;
}

const ThesisCase* match_thesis_case(const std::string& scenario_name) {
  const ThesisCase* best = nullptr;
  for (const ThesisCase& c : thesis_cases()) {
    const std::string key = c.key;
    if (scenario_name == key)
      return &c;
    const std::string prefix = key + "-";
    if (scenario_name.compare(0, prefix.size(), prefix) == 0 &&
        (best == nullptr || key.size() > std::string(best->key).size())) {
      best = &c;
    }
  }
  return best;
}

}  // namespace gpsatt::eval
