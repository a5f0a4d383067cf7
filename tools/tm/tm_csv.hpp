// Telemetry packets -> the run's CSV files (../shared/docs/interfaces.md):
// attitude.csv, los.csv, calibration.csv, events.csv, plus health.csv.
// Host code. Never trusts the input: a damaged file gives fewer rows and a
// report of what was rejected, never a crash.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>

#include "hal/decoder.hpp"

namespace gpsatt::tm {

struct TmOptions {
  std::string input;                // telemetry file
  std::string out_dir;              // created if missing
  std::uint16_t epoch_week = 1134;  // t_s = GPS time - epoch, seconds
  double epoch_tow_s = 0.0;
};

struct TmSummary {
  std::uint64_t bytes = 0;
  std::uint32_t accepted = 0;
  std::uint32_t rejected = 0;
  std::uint32_t discarded = 0;
};

// Decodes opt.input into the CSVs. Returns 0 on success (whatever the
// file's damage), 2 when the input cannot be read or the outputs written;
// *error then holds one line. The per-reason report goes to `report`.
int decode_telemetry_file(const TmOptions& opt, std::ostream& report, TmSummary* summary,
                          std::string* error);

// Seconds from the epoch to t, exact to the nanosecond, as text ("-12.5", "300").
std::string seconds_text(const hal::GpsTime& t, std::uint16_t epoch_week,
                         std::int64_t epoch_tow_ns);

}  // namespace gpsatt::tm
