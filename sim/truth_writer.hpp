// DIR/truth.csv: one row per epoch and visible satellite, exactly the columns
// of docs/interfaces.md ("Run outputs").
#pragma once

#include <ostream>
#include <string>

#include "sim/simulator.hpp"

namespace gpsatt::sim {

extern const char* const kTruthHeader;

class TruthWriter {
 public:
  explicit TruthWriter(std::ostream& out);
  void write(const EpochTruth& epoch, const Eigen::Quaterniond& q_true);

 private:
  std::ostream& out_;
};

// Shortest text that reads back to the same double.
std::string formatDouble(double v);

}  // namespace gpsatt::sim
