#include "fsw/app/host/params_file.hpp"

#include <toml++/toml.h>

#include <cmath>
#include <cstdint>
#include <sstream>

namespace gpsatt::app::host {

namespace {

struct Reader {
  std::string path;
  std::string error;

  std::string where(const toml::node& n) const {
    std::ostringstream s;
    s << path << ':' << n.source().begin.line;
    return s.str();
  }
  bool fail(const toml::node& n, const std::string& key, const std::string& msg) {
    if (error.empty()) {
      error = where(n) + ": key '" + key + "': " + msg;
    }
    return false;
  }
  bool number(const toml::node& n, const std::string& key, double* out) {
    if (auto v = n.value<double>(); v && (n.is_floating_point() || n.is_integer())) {
      if (!std::isfinite(*v)) {
        return fail(n, key, "must be a finite number");
      }
      *out = *v;
      return true;
    }
    return fail(n, key, "must be a number");
  }
  template <typename T>
  bool integer(const toml::node& n, const std::string& key, std::int64_t lo, std::int64_t hi,
               T* out) {
    if (!n.is_integer()) {
      return fail(n, key, "must be an integer");
    }
    const std::int64_t v = *n.value<std::int64_t>();
    if (v < lo || v > hi) {
      return fail(n, key, "must be in " + std::to_string(lo) + ".." + std::to_string(hi));
    }
    *out = static_cast<T>(v);
    return true;
  }
  bool vec3(const toml::node& n, const std::string& key, Vec3* out) {
    const toml::array* a = n.as_array();
    if (a == nullptr || a->size() != 3) {
      return fail(n, key, "must be an array of 3 numbers");
    }
    for (std::size_t i = 0; i < 3; ++i) {
      double v = 0.0;
      if (!number(*a->get(i), key, &v)) {
        return false;
      }
      (*out)(static_cast<Eigen::Index>(i)) = v;
    }
    return true;
  }
};

bool read_array(Reader& r, const toml::table& t, Params* p) {
  for (auto&& [k, node] : t) {
    const std::string key = "array." + std::string(k.str());
    if (k == "baselines_m") {
      const toml::array* a = node.as_array();
      if (a == nullptr || a->size() != cap::kBaselines) {
        return r.fail(node, key, "must be an array of 3 baselines [x, y, z] in metres");
      }
      for (std::size_t i = 0; i < cap::kBaselines; ++i) {
        if (!r.vec3(*a->get(i), key, &p->array.baselines_m[i])) {
          return false;
        }
      }
    } else if (k == "line_bias_cycles") {
      Vec3 v;
      if (!r.vec3(node, key, &v)) {
        return false;
      }
      p->array.line_bias_cycles = {v.x(), v.y(), v.z()};
    } else {
      return r.fail(node, key, "unknown key");
    }
  }
  return true;
}

bool read_limits(Reader& r, const toml::table& t, Params* p) {
  for (auto&& [k, node] : t) {
    const std::string key = "limits." + std::string(k.str());
    bool ok = true;
    if (k == "ephemeris_max_age_s") {
      ok = r.number(node, key, &p->ephemeris_max_age_s);
    } else if (k == "navigation_max_age_s") {
      ok = r.number(node, key, &p->navigation_max_age_s);
    } else if (k == "los_sigma_rad") {
      ok = r.number(node, key, &p->los_sigma_rad);
    } else if (k == "min_channels") {
      ok = r.integer(node, key, 2, static_cast<std::int64_t>(cap::kMaxChannels), &p->min_channels);
    } else {
      return r.fail(node, key, "unknown key");
    }
    if (!ok) {
      return false;
    }
  }
  return true;
}

bool read_calibration(Reader& r, const toml::table& t, Params* p) {
  for (auto&& [k, node] : t) {
    const std::string key = "calibration." + std::string(k.str());
    bool ok = true;
    if (k == "mode") {
      const auto v = node.value<std::string>();
      if (!node.is_string() || (*v != "known" && *v != "unknown")) {
        return r.fail(node, key, "must be \"known\" or \"unknown\"");
      }
      p->calibration_mode = *v == "known" ? CalibrationMode::Known : CalibrationMode::Unknown;
    } else if (k == "hidden_units") {
      ok = r.integer(node, key, 1, static_cast<std::int64_t>(cap::kMaxHiddenUnits),
                     &p->hidden_units);
    } else if (k == "seed") {
      ok = r.integer(node, key, 0, INT64_MAX, &p->network_seed);
    } else if (k == "window_epochs") {
      ok =
          r.integer(node, key, 1, static_cast<std::int64_t>(cap::kWindowEpochs), &p->window_epochs);
    } else if (k == "validation_stride") {
      ok = r.integer(node, key, 0, 100, &p->validation_stride);
    } else if (k == "lm_iterations_per_frame") {
      ok = r.integer(node, key, 1, 1000, &p->lm_iterations_per_frame);
    } else if (k == "max_outer_iterations") {
      ok = r.integer(node, key, 1, 100, &p->max_outer_iterations);
    } else if (k == "outer_attitude_tolerance_rad") {
      ok = r.number(node, key, &p->outer_attitude_tolerance_rad);
    } else if (k == "outer_loss_tolerance") {
      ok = r.number(node, key, &p->outer_loss_tolerance);
    } else {
      return r.fail(node, key, "unknown key");
    }
    if (!ok) {
      return false;
    }
  }
  return true;
}

bool read_lm(Reader& r, const toml::table& t, Params* p) {
  for (auto&& [k, node] : t) {
    const std::string key = "lm." + std::string(k.str());
    bool ok = true;
    calib::LmSettings& lm = p->lm;
    if (k == "rule") {
      const auto v = node.value<std::string>();
      if (!node.is_string() || (*v != "trainlm" && *v != "nielsen")) {
        return r.fail(node, key, "must be \"trainlm\" or \"nielsen\"");
      }
      lm.rule = *v == "trainlm" ? calib::DampingRule::Trainlm : calib::DampingRule::Nielsen;
    } else if (k == "mu_initial") {
      ok = r.number(node, key, &lm.mu_initial);
    } else if (k == "mu_decrease") {
      ok = r.number(node, key, &lm.mu_decrease);
    } else if (k == "mu_increase") {
      ok = r.number(node, key, &lm.mu_increase);
    } else if (k == "mu_min") {
      ok = r.number(node, key, &lm.mu_min);
    } else if (k == "mu_max") {
      ok = r.number(node, key, &lm.mu_max);
    } else if (k == "loss_goal") {
      ok = r.number(node, key, &lm.loss_goal);
    } else if (k == "gradient_min") {
      ok = r.number(node, key, &lm.gradient_min);
    } else if (k == "max_iterations") {
      ok = r.integer(node, key, 1, 10000, &lm.max_iterations);
    } else if (k == "max_validation_fails") {
      ok = r.integer(node, key, 1, 1000, &lm.max_validation_fails);
    } else {
      return r.fail(node, key, "unknown key");
    }
    if (!ok) {
      return false;
    }
  }
  return true;
}

}  // namespace

ParamsFileResult load_params_file(const std::string& path, Params* params) {
  ParamsFileResult res;
  toml::table root;
  try {
    root = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    std::ostringstream s;
    s << path << ':' << e.source().begin.line << ": key '(syntax)': " << e.description();
    res.error = s.str();
    return res;
  }
  Reader r{path, {}};
  Params p = *params;
  for (auto&& [k, node] : root) {
    const toml::table* t = node.as_table();
    if (t == nullptr) {
      r.fail(node, std::string(k.str()), "must be a table");
      break;
    }
    bool ok = false;
    if (k == "array") {
      ok = read_array(r, *t, &p);
    } else if (k == "limits") {
      ok = read_limits(r, *t, &p);
    } else if (k == "calibration") {
      ok = read_calibration(r, *t, &p);
    } else if (k == "lm") {
      ok = read_lm(r, *t, &p);
    } else {
      r.fail(node, std::string(k.str()), "unknown section");
    }
    if (!ok) {
      break;
    }
  }
  if (!r.error.empty()) {
    res.error = r.error;
    return res;
  }
  ParamField bad = ParamField::None;
  if (validate_params(p, &bad) != Status::Ok) {
    res.error = path + ": parameter '" + param_field_name(bad) + "' out of range";
    return res;
  }
  *params = p;
  res.ok = true;
  return res;
}

const char* param_field_name(ParamField f) {
  switch (f) {
    case ParamField::None:
      return "none";
    case ParamField::Baselines:
      return "array.baselines_m";
    case ParamField::LineBias:
      return "array.line_bias_cycles";
    case ParamField::EphemerisMaxAge:
      return "limits.ephemeris_max_age_s";
    case ParamField::NavigationMaxAge:
      return "limits.navigation_max_age_s";
    case ParamField::LosSigma:
      return "limits.los_sigma_rad";
    case ParamField::MinChannels:
      return "limits.min_channels";
    case ParamField::CalibrationMode:
      return "calibration.mode";
    case ParamField::HiddenUnits:
      return "calibration.hidden_units";
    case ParamField::WindowEpochs:
      return "calibration.window_epochs";
    case ParamField::ValidationStride:
      return "calibration.validation_stride";
    case ParamField::LmSettings:
      return "lm";
    case ParamField::LmIterationsPerFrame:
      return "calibration.lm_iterations_per_frame";
    case ParamField::MaxOuterIterations:
      return "calibration.max_outer_iterations";
    case ParamField::OuterAttitudeTolerance:
      return "calibration.outer_attitude_tolerance_rad";
    case ParamField::OuterLossTolerance:
      return "calibration.outer_loss_tolerance";
  }
  return "unknown";
}

}  // namespace gpsatt::app::host
