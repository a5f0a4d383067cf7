// The thesis's published figures (docs/method.md section 9), as data.
#pragma once

#include <array>
#include <optional>
#include <string>

namespace gpsatt::eval {

using Figure4 =
    std::array<std::optional<double>, 4>;  // x, y, z, total (arc-minutes); empty = not given

struct ThesisCase {
  const char* key;     // the scenario name it matches: thesis-known, misalign-x-unknown, ...
  const char* title;   // what the thesis calls it
  const char* tables;  // the thesis's table numbers
  Figure4 misalignment_before, misalignment_after;
  Figure4 distortion_before, distortion_after;
  std::optional<double> los_error_p80_before, los_error_p80_after;  // read off the CDF plots
  std::optional<double> attitude_error_p50_before,
      attitude_error_p50_after;  // read off the CDF plots
  std::optional<double> attitude_error_after_nsv3,
      attitude_error_after_nsv4;  // calibrated, mean by n_sv (plots)
  const char* note;               // string literals: no allocation behind the static table
};

// Every case of method.md section 9.
const std::array<ThesisCase, 8>& thesis_cases();

// The case a scenario name matches: the exact key, else the longest key the
// name starts with followed by '-' (so "thesis-known-nomp", a twin, matches
// "thesis-known"). Nothing when no key matches.
const ThesisCase* match_thesis_case(const std::string& scenario_name);

}  // namespace gpsatt::eval
