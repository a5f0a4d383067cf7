// The calibrator's parameters checked against the parameter table (calibrator.hpp).
#include "fsw/calib/calibrator.hpp"

namespace gpsatt::calib {

param::Id first_bad_calibrator_param(const CalibratorParams& p) {
  if (!param::valid(param::Id::HiddenUnits, static_cast<double>(p.hidden_units))) {
    return param::Id::HiddenUnits;
  }
  if (!param::valid_unsigned(param::Id::NetworkSeed, p.seed)) {
    return param::Id::NetworkSeed;
  }
  if (!param::valid(param::Id::ValidationStride, static_cast<double>(p.validation_stride))) {
    return param::Id::ValidationStride;
  }
  const param::Id lm = first_bad_lm_setting(p.lm);
  if (lm != param::Id::None) {
    return lm;
  }
  if (!param::valid(param::Id::CalibratorModel, static_cast<double>(p.kind))) {
    return param::Id::CalibratorModel;
  }
  // The range keeps the lattice within its capacity; centre_count checks it.
  if (!param::valid(param::Id::RbfSpacing, p.rbf_spacing) ||
      Rbf::centre_count(p.rbf_spacing) == 0) {
    return param::Id::RbfSpacing;
  }
  if (!param::valid(param::Id::RbfRidge, p.rbf_ridge)) {
    return param::Id::RbfRidge;
  }
  if (!param::valid(param::Id::RbfCgIterations, static_cast<double>(p.rbf_cg_iterations))) {
    return param::Id::RbfCgIterations;
  }
  return param::Id::None;
}

Status validate_calibrator_params(const CalibratorParams& p) {
  return first_bad_calibrator_param(p) == param::Id::None ? Status::Ok : Status::InvalidArgument;
}

}  // namespace gpsatt::calib
