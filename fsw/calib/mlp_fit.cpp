// The solver instantiated at the flight sizes (the 2-40-2 network over the
// full 24 h window), so the flight library's rule checks (symbol audit,
// stack report) see its code.
#include "fsw/calib/mlp_fit.hpp"

#include "fsw/calib/levenberg_marquardt.hpp"
#include "fsw/core/capacities.hpp"

namespace gpsatt::calib {

template class MlpFit<cap::kWindowEntries>;
template class LevenbergMarquardt<MlpFit<cap::kWindowEntries>, cap::kMaxMlpParameters>;

}  // namespace gpsatt::calib
