// Every compile-time capacity of the flight module, in one place.
// Every loop in fsw/ is bounded by one of these or by an iteration limit.
#pragma once

#include <cstddef>

namespace gpsatt::cap {

constexpr std::size_t kAntennas = 4;               // master + 3 slaves, coplanar
constexpr std::size_t kBaselines = kAntennas - 1;  // slave minus master
constexpr std::size_t kMaxChannels = 12;           // receiver tracking channels
constexpr std::size_t kMaxPrn = 32;                // PRN 1..32
constexpr double kFramePeriodS = 300.0;            // the major frame
constexpr std::size_t kWindowEpochs = 288;         // 24 h of 300 s epochs
constexpr std::size_t kWindowEntries = kWindowEpochs * kMaxChannels;
// MLP hidden layer capacity. The thesis's network (and the default count,
// fsw/app/params.hpp) has 40 units; the capacity is 80 because 40 units are
// what limits the calibration (docs/calibration-results.md).
constexpr std::size_t kMaxHiddenUnits = 80;
constexpr std::size_t kMlpInputs = 2;
constexpr std::size_t kMlpOutputs = 2;
// Parameters of the 2-H-2 network at capacity: hidden weights and biases,
// output weights and biases.
constexpr std::size_t kMaxMlpParameters =
    kMaxHiddenUnits * (kMlpInputs + 1) + kMlpOutputs * (kMaxHiddenUnits + 1);

static_assert(kMaxMlpParameters == 402, "a 2-80-2 network has 402 parameters");

// Radial-basis calibrator (fsw/calib/rbf.hpp): Gaussian centres on a square
// lattice of the stereographic plane, at most kMaxRbfCentres (the finest
// spacing of the parameter table, 0.1, gives 845), the lattice at most
// kMaxRbfHalf steps from the origin along each axis (17 at 0.1).
constexpr std::size_t kMaxRbfCentres = 1024;
constexpr std::size_t kMaxRbfHalf = 24;

}  // namespace gpsatt::cap
