// The clock: GPS time as the flight module sees it.
//
// In simulation (and on the real receiver) time comes from the measurement
// time tags: MeasurementClock holds the time of the last accepted
// MEASUREMENT packet. The major frame starts on that tag.
#pragma once

#include "hal/packets.hpp"
#include "hal/status.hpp"

namespace gpsatt::hal {

class Clock {
 public:
  // NotReady until a time is known.
  virtual HalStatus now(GpsTime* t) const = 0;

 protected:
  Clock() = default;
  ~Clock() = default;
  Clock(const Clock&) = default;
  Clock& operator=(const Clock&) = default;
};

class MeasurementClock final : public Clock {
 public:
  HalStatus now(GpsTime* t) const override {
    if (!valid_) {
      return HalStatus::NotReady;
    }
    *t = time_;
    return HalStatus::Ok;
  }
  // Called with each accepted MEASUREMENT's time tag (the decoder already
  // refused tags that go backwards).
  void on_measurement(const GpsTime& t) {
    time_ = t;
    valid_ = true;
  }
  void reset() { valid_ = false; }

 private:
  GpsTime time_{};
  bool valid_ = false;
};

// Seconds from a to b (b - a), exact in the integer part.
double seconds_between(const GpsTime& a, const GpsTime& b);

}  // namespace gpsatt::hal
