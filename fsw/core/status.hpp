// Status codes returned by everything in the flight code that can fail.
//
// The enum is [[nodiscard]]: a caller that drops a Status gets a compile
// error (warnings are errors in flight code). A result deliberately ignored
// is cast to void with a comment saying why.
#pragma once

#include "hal/enum_names.hpp"

#include <cstdint>

namespace gpsatt {

enum class [[nodiscard]] Status : std::uint8_t{
    Ok = 0,
    InvalidArgument,  // a parameter or input outside its documented range
    OutOfRange,       // an index or count beyond a capacity
    Full,             // a bounded container has no room
    Empty,            // nothing to take
    NotFinite,        // NaN or infinity where a number was required
    Singular,         // a matrix or geometry without a unique solution
    NotConverged,     // an iteration limit reached first
    NotReady,         // a prerequisite (configuration, data) is missing
    Stale,            // data too old to use
    Rejected,         // an input checked and refused (see the unit's counters)
};
inline constexpr const char* kStatusNames[] = {
    "ok",       "invalid-argument", "out-of-range", "full",  "empty",   "not-finite",
    "singular", "not-converged",    "not-ready",    "stale", "rejected"};
static_assert(hal::names_cover<Status::Rejected>(kStatusNames),
              "kStatusNames: one name a value, in value order");

// A short fixed name for telemetry and logs.
constexpr const char* status_name(Status s) {
  return hal::enum_name(kStatusNames, s);
}

constexpr bool ok(Status s) {
  return s == Status::Ok;
}

// A value with the Status that produced it; the value is meaningful only when ok.
template <typename T>
struct [[nodiscard]] Result {
  Status status;
  T value;
  constexpr bool ok() const { return status == Status::Ok; }
};

}  // namespace gpsatt
