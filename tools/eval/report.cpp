#include "tools/eval/report.hpp"

#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

namespace gpsatt::eval {
namespace {

std::optional<Eigen::Vector3d> axis_rms(const std::vector<Eigen::Vector3d>& v) {
  if (v.empty())
    return std::nullopt;
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& x : v)
    s += x.cwiseProduct(x);
  return (s / static_cast<double>(v.size())).cwiseSqrt();
}

}  // namespace

Side side_figures(const std::vector<Eigen::Vector3d>& u_true,
                  const std::vector<Eigen::Vector3d>& u_hat,
                  const std::vector<double>& attitude_error_arcmin,
                  const std::vector<Eigen::Vector3d>& attitude_error_vector_arcmin) {
  Side s;
  s.los_samples = u_true.size();
  s.epochs = attitude_error_arcmin.size();
  if (const auto f = field_figures(u_true, u_hat)) {
    s.misalignment = f->misalignment * kRadToArcmin;
    s.distortion = f->distortion * kRadToArcmin;
  }
  std::vector<double> los_err;
  std::vector<Eigen::Vector3d> los_axis;
  for (std::size_t p = 0; p < u_true.size(); ++p) {
    los_err.push_back(angle_between(u_hat[p], u_true[p]) * kRadToArcmin);
    los_axis.push_back((u_hat[p] - u_true[p]) * kRadToArcmin);
  }
  s.los_error = distribution(los_err);
  s.los_error_axis_rms = axis_rms(los_axis);
  s.attitude_error = distribution(attitude_error_arcmin);
  s.attitude_error_axis_rms = axis_rms(attitude_error_vector_arcmin);
  if (!attitude_error_vector_arcmin.empty()) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& x : attitude_error_vector_arcmin)
      mean += x;
    mean /= static_cast<double>(attitude_error_vector_arcmin.size());
    double ss = 0.0;
    for (const Eigen::Vector3d& x : attitude_error_vector_arcmin)
      ss += (x - mean).squaredNorm();
    s.attitude_error_axis_mean = mean;
    s.attitude_error_rms_about_mean =
        std::sqrt(ss / static_cast<double>(attitude_error_vector_arcmin.size()));
  }
  return s;
}

Report evaluate(const Run& run) {
  Report r;
  r.scenario = run.scenario;
  r.thesis = match_thesis_case(run.scenario.name);
  r.training = run.training;
  r.los_rows = run.los.size();
  r.los_unmatched = run.los_unmatched;
  r.attitude_rows = run.attitude.size();
  r.attitude_unmatched = run.attitude_unmatched;

  // Evaluation epochs with an attitude row; the calibrated ones.
  for (std::size_t e = 0; e < run.epochs.size(); ++e) {
    if (!run.epochs[e].eval || !run.attitude_of_epoch[e])
      continue;
    ++r.evaluation_epochs;
    if (run.attitude[*run.attitude_of_epoch[e]].cal_valid)
      ++r.calibrated_epochs;
  }
  r.calibrated = r.calibrated_epochs > 0;

  // The compared epochs: every evaluation epoch with an attitude row, or,
  // once anything is calibrated, only those with a calibrated attitude.
  auto compared_epoch = [&](std::size_t e) {
    if (!run.epochs[e].eval || !run.attitude_of_epoch[e])
      return false;
    return !r.calibrated || run.attitude[*run.attitude_of_epoch[e]].cal_valid;
  };

  // Attitude samples.
  std::vector<double> att_raw, att_cal, att_all;
  std::vector<Eigen::Vector3d> attv_raw, attv_cal, attv_all;
  std::map<long, std::pair<std::vector<double>, std::vector<double>>> nsv;
  for (std::size_t e = 0; e < run.epochs.size(); ++e) {
    if (!run.epochs[e].eval || !run.attitude_of_epoch[e])
      continue;
    const AttitudeRow& a = run.attitude[*run.attitude_of_epoch[e]];
    const Eigen::Quaterniond& q_true = run.epochs[e].q;
    EpochSample es;
    es.t = run.epochs[e].t;
    es.n_sv = a.n_sv;
    es.raw_valid = a.raw_valid;
    es.cal_valid = a.cal_valid;
    if (a.raw_valid) {
      es.err_raw = attitude_error_angle(a.raw, q_true) * kRadToArcmin;
      att_all.push_back(es.err_raw);
      attv_all.push_back(attitude_error_vector(a.raw, q_true) * kRadToArcmin);
    }
    if (a.cal_valid)
      es.err_cal = attitude_error_angle(a.cal, q_true) * kRadToArcmin;
    es.compared = compared_epoch(e) && a.raw_valid;
    if (es.compared) {
      att_raw.push_back(es.err_raw);
      attv_raw.push_back(attitude_error_vector(a.raw, q_true) * kRadToArcmin);
      auto& bucket = nsv[a.n_sv];
      bucket.first.push_back(es.err_raw);
      if (r.calibrated) {
        att_cal.push_back(es.err_cal);
        attv_cal.push_back(attitude_error_vector(a.cal, q_true) * kRadToArcmin);
        bucket.second.push_back(es.err_cal);
      }
    }
    r.epoch_samples.push_back(es);
  }
  for (const auto& kv : nsv) {
    ByNsv b;
    b.n_sv = kv.first;
    b.before = *mean_std(kv.second.first);
    b.after = mean_std(kv.second.second);
    r.by_nsv.push_back(b);
  }

  // LOS samples.
  std::vector<Eigen::Vector3d> t_cmp, raw_cmp, cal_cmp, t_all, raw_all;
  for (const JoinedLos& j : run.joined_los) {
    if (!run.epochs[j.epoch].eval)
      continue;
    const LosRow& l = run.los[j.los];
    LosSample s;
    s.t = run.epochs[j.epoch].t;
    s.prn = l.prn;
    s.u_true = j.u_true;
    s.raw = l.raw;
    s.cal = l.cal;
    s.cal_valid = l.cal_valid;
    s.err_raw = angle_between(l.raw, j.u_true) * kRadToArcmin;
    if (l.cal_valid)
      s.err_cal = angle_between(l.cal, j.u_true) * kRadToArcmin;
    s.compared = compared_epoch(j.epoch) && (!r.calibrated || l.cal_valid);
    t_all.push_back(j.u_true);
    raw_all.push_back(l.raw);
    if (s.compared) {
      t_cmp.push_back(j.u_true);
      raw_cmp.push_back(l.raw);
      if (r.calibrated)
        cal_cmp.push_back(l.cal);
    }
    r.los_samples.push_back(s);
  }

  r.before = side_figures(t_cmp, raw_cmp, att_raw, attv_raw);
  if (r.calibrated)
    r.after = side_figures(t_cmp, cal_cmp, att_cal, attv_cal);
  r.raw_all = side_figures(t_all, raw_all, att_all, attv_all);
  return r;
}

// --- writers -------------------------------------------------------------------

namespace {

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

std::string num(const std::optional<double>& v) {
  return v ? num(*v) : "null";
}

std::string quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x",
                    static_cast<unsigned>(static_cast<unsigned char>(c)));
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string vec4(const std::optional<Eigen::Vector3d>& v) {
  if (!v)
    return "null";
  return "[" + num((*v)(0)) + ", " + num((*v)(1)) + ", " + num((*v)(2)) + ", " + num(v->norm()) +
         "]";
}

std::string vec3(const std::optional<Eigen::Vector3d>& v) {
  if (!v)
    return "null";
  return "[" + num((*v)(0)) + ", " + num((*v)(1)) + ", " + num((*v)(2)) + "]";
}

std::string dist(const std::optional<Distribution>& d) {
  if (!d)
    return "null";
  return "{\"p50\": " + num(d->p50) + ", \"p80\": " + num(d->p80) + ", \"p95\": " + num(d->p95) +
         ", \"rms\": " + num(d->rms) + ", \"mean\": " + num(d->mean) + ", \"max\": " + num(d->max) +
         ", \"count\": " + std::to_string(d->count) + "}";
}

std::string fig4(const Figure4& f) {
  return "[" + num(f[0]) + ", " + num(f[1]) + ", " + num(f[2]) + ", " + num(f[3]) + "]";
}

std::string side_json(const Side& s, const std::string& indent) {
  std::ostringstream o;
  o << "{\n"
    << indent << "  \"epochs\": " << s.epochs << ", \"los_samples\": " << s.los_samples << ",\n"
    << indent << "  \"misalignment_arcmin\": " << vec4(s.misalignment) << ",\n"
    << indent << "  \"distortion_arcmin\": " << vec4(s.distortion) << ",\n"
    << indent << "  \"los_error_arcmin\": " << dist(s.los_error) << ",\n"
    << indent << "  \"attitude_error_arcmin\": " << dist(s.attitude_error) << "\n"
    << indent << "}";
  return o.str();
}

}  // namespace

std::string report_json(const Report& r) {
  const bool cal = r.calibrated;
  std::ostringstream o;
  o << "{\n";
  o << "  \"scenario\": " << quote(r.scenario.name) << ",\n";
  o << "  \"scenario_name_source\": " << quote(r.scenario.name_source) << ",\n";
  o << "  \"calibration_mode\": "
    << (r.scenario.calibration_mode ? quote(*r.scenario.calibration_mode) : "null") << ",\n";
  o << "  \"multipath_enabled\": "
    << (r.scenario.multipath_enabled ? (*r.scenario.multipath_enabled ? "true" : "false") : "null")
    << ",\n";
  o << "  \"noise_enabled\": "
    << (r.scenario.noise_enabled ? (*r.scenario.noise_enabled ? "true" : "false") : "null")
    << ",\n";
  o << "  \"evaluation_epochs\": " << r.evaluation_epochs
    << ", \"calibrated_epochs\": " << r.calibrated_epochs << ",\n";
  o << "  \"calibrated\": " << (cal ? "true" : "false") << ",\n";
  o << "  \"note\": "
    << quote(cal ? "before and after over the evaluation epochs with a calibrated solution"
                 : "no calibrated solution: after is null; before is over every evaluation epoch")
    << ",\n";
  o << "  \"compared_epochs\": " << r.before.epochs
    << ", \"compared_los\": " << r.before.los_samples << ",\n";
  o << "  \"misalignment_arcmin\": {\"before\": " << vec4(r.before.misalignment)
    << ", \"after\": " << (cal ? vec4(r.after.misalignment) : "null") << "},\n";
  o << "  \"distortion_arcmin\": {\"before\": " << vec4(r.before.distortion)
    << ", \"after\": " << (cal ? vec4(r.after.distortion) : "null") << "},\n";
  o << "  \"los_error_arcmin\": {\"before\": " << dist(r.before.los_error)
    << ", \"after\": " << (cal ? dist(r.after.los_error) : "null") << "},\n";
  o << "  \"attitude_error_arcmin\": {\"before\": " << dist(r.before.attitude_error)
    << ", \"after\": " << (cal ? dist(r.after.attitude_error) : "null") << "},\n";
  o << "  \"los_error_axis_rms_arcmin\": {\"before\": " << vec3(r.before.los_error_axis_rms)
    << ", \"after\": " << (cal ? vec3(r.after.los_error_axis_rms) : "null") << "},\n";
  o << "  \"attitude_error_axis_rms_arcmin\": {\"before\": "
    << vec3(r.before.attitude_error_axis_rms)
    << ", \"after\": " << (cal ? vec3(r.after.attitude_error_axis_rms) : "null") << "},\n";
  o << "  \"attitude_error_axis_mean_arcmin\": {\"before\": "
    << vec3(r.before.attitude_error_axis_mean)
    << ", \"after\": " << (cal ? vec3(r.after.attitude_error_axis_mean) : "null") << "},\n";
  o << "  \"attitude_error_rms_about_mean_arcmin\": {\"before\": "
    << num(r.before.attitude_error_rms_about_mean)
    << ", \"after\": " << (cal ? num(r.after.attitude_error_rms_about_mean) : "null") << "},\n";
  o << "  \"attitude_error_by_nsv\": [";
  for (std::size_t i = 0; i < r.by_nsv.size(); ++i) {
    const ByNsv& b = r.by_nsv[i];
    o << (i ? ",\n    " : "\n    ") << "{\"n_sv\": " << b.n_sv << ", \"epochs\": " << b.before.count
      << ", \"before_mean\": " << num(b.before.mean) << ", \"before_std\": " << num(b.before.std)
      << ", \"after_mean\": " << (b.after ? num(b.after->mean) : "null")
      << ", \"after_std\": " << (b.after ? num(b.after->std) : "null") << "}";
  }
  o << (r.by_nsv.empty() ? "],\n" : "\n  ],\n");
  o << "  \"raw_all_epochs\": " << side_json(r.raw_all, "  ") << ",\n";
  if (r.training) {
    o << "  \"training\": {\"lm_iterations\": " << r.training->lm_iterations
      << ", \"outer_iterations\": " << r.training->outer_iterations
      << ", \"final_loss\": " << num(r.training->final_loss)
      << ", \"frames\": " << r.training->frames
      << ", \"final_state\": " << quote(r.training->final_state) << "},\n";
  } else {
    o << "  \"training\": null,\n";
  }
  if (r.thesis) {
    const ThesisCase& t = *r.thesis;
    o << "  \"thesis\": {\"case\": " << quote(t.key) << ", \"title\": " << quote(t.title)
      << ", \"tables\": " << quote(t.tables) << ",\n"
      << "    \"misalignment_arcmin\": {\"before\": " << fig4(t.misalignment_before)
      << ", \"after\": " << fig4(t.misalignment_after) << "},\n"
      << "    \"distortion_arcmin\": {\"before\": " << fig4(t.distortion_before)
      << ", \"after\": " << fig4(t.distortion_after) << "},\n"
      << "    \"los_error_p80_arcmin\": {\"before\": " << num(t.los_error_p80_before)
      << ", \"after\": " << num(t.los_error_p80_after) << "},\n"
      << "    \"attitude_error_p50_arcmin\": {\"before\": " << num(t.attitude_error_p50_before)
      << ", \"after\": " << num(t.attitude_error_p50_after) << "},\n"
      << "    \"attitude_error_after_by_nsv_arcmin\": {\"3\": " << num(t.attitude_error_after_nsv3)
      << ", \"4\": " << num(t.attitude_error_after_nsv4) << "},\n"
      << "    \"note\": " << quote(t.note) << "},\n";
  } else {
    o << "  \"thesis\": null,\n";
  }
  o << "  \"join\": {\"time_tolerance_s\": " << num(kTimeTolerance)
    << ", \"los_rows\": " << r.los_rows << ", \"los_unmatched\": " << r.los_unmatched
    << ", \"attitude_rows\": " << r.attitude_rows
    << ", \"attitude_unmatched\": " << r.attitude_unmatched << "},\n";
  o << "  \"percentile_rule\": \"linear interpolation between order statistics: h = (n-1) p\"\n";
  o << "}\n";
  return o.str();
}

namespace {

std::string f3(const std::optional<double>& v) {
  if (!v)
    return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3f", *v);
  return buf;
}

std::optional<double> comp(const std::optional<Eigen::Vector3d>& v, int i) {
  if (!v)
    return std::nullopt;
  return i < 3 ? (*v)(i) : v->norm();
}

std::optional<double> ratio(const std::optional<double>& after,
                            const std::optional<double>& before) {
  // Of magnitudes: the thesis tabulates magnitudes; the project's components carry a sign.
  if (!after || !before || !(std::fabs(*before) > 0.0))
    return std::nullopt;
  return std::fabs(*after) / std::fabs(*before);
}

void vector_table(std::ostringstream& o, const Report& r, const char* title,
                  const std::optional<Eigen::Vector3d>& before,
                  const std::optional<Eigen::Vector3d>& after, const Figure4* tb,
                  const Figure4* ta) {
  static const char* const kAxis[4] = {"x", "y", "z", "**total**"};
  o << "### " << title << " (arc-minutes)\n\n";
  o << "| axis | thesis before | thesis after | thesis after/before | project before | project "
       "after | "
       "project after/before |\n";
  o << "| --- | ---: | ---: | ---: | ---: | ---: | ---: |\n";
  for (int i = 0; i < 4; ++i) {
    const std::optional<double> thb = tb ? (*tb)[static_cast<std::size_t>(i)] : std::nullopt;
    const std::optional<double> tha = ta ? (*ta)[static_cast<std::size_t>(i)] : std::nullopt;
    const std::optional<double> pb = comp(before, i);
    const std::optional<double> pa = r.calibrated ? comp(after, i) : std::nullopt;
    o << "| " << kAxis[i] << " | " << f3(thb) << " | " << f3(tha) << " | " << f3(ratio(tha, thb))
      << " | " << f3(pb) << " | " << (r.calibrated ? f3(pa) : "no calibrated solution") << " | "
      << (r.calibrated ? f3(ratio(pa, pb)) : "-") << " |\n";
  }
  o << "\n";
}

std::optional<double> p80(const std::optional<Distribution>& d) {
  return d ? std::optional<double>(d->p80) : std::nullopt;
}
std::optional<double> p50(const std::optional<Distribution>& d) {
  return d ? std::optional<double>(d->p50) : std::nullopt;
}

void dist_row(std::ostringstream& o, const char* what, const std::optional<Distribution>& d) {
  if (!d) {
    o << "| " << what << " | - | - | - | - | 0 |\n";
    return;
  }
  o << "| " << what << " | " << f3(d->p50) << " | " << f3(d->p80) << " | " << f3(d->p95) << " | "
    << f3(d->rms) << " | " << d->count << " |\n";
}

}  // namespace

std::string report_markdown(const Report& r) {
  std::ostringstream o;
  const ThesisCase* t = r.thesis;
  o << "# Evaluation of " << r.scenario.name << "\n\n";
  o << "- scenario: `" << r.scenario.name << "` (name from " << r.scenario.name_source << ")";
  if (r.scenario.calibration_mode)
    o << ", calibration mode " << *r.scenario.calibration_mode;
  if (r.scenario.multipath_enabled)
    o << ", multipath " << (*r.scenario.multipath_enabled ? "on" : "off");
  if (r.scenario.noise_enabled)
    o << ", noise " << (*r.scenario.noise_enabled ? "on" : "off");
  o << "\n";
  if (t) {
    o << "- thesis case: " << t->title << " (tables " << t->tables
      << "; docs/method.md section 9)\n";
  } else {
    o << "- thesis case: none matches this scenario name (the thesis columns are empty)\n";
  }
  o << "- evaluation epochs: " << r.evaluation_epochs
    << "; with a calibrated solution: " << r.calibrated_epochs << "\n";
  if (r.calibrated) {
    o << "- before (raw) and after (calibrated) over the same " << r.before.epochs << " epochs and "
      << r.before.los_samples << " LOS\n";
  } else {
    o << "- **no calibrated solution**: the after columns are empty; before is over all "
      << r.before.epochs << " epochs with a raw attitude and " << r.before.los_samples << " LOS\n";
  }
  if (r.los_unmatched || r.attitude_unmatched) {
    o << "- join: " << r.los_unmatched << " of " << r.los_rows << " LOS rows and "
      << r.attitude_unmatched << " of " << r.attitude_rows << " attitude rows had no truth within "
      << kTimeTolerance * 1e3 << " ms\n";
  }
  o << "\n";
  vector_table(o, r, "Mean misalignment (eq. 5.4)", r.before.misalignment, r.after.misalignment,
               t ? &t->misalignment_before : nullptr, t ? &t->misalignment_after : nullptr);
  vector_table(o, r, "Mean distortion (eq. 5.5 as restated)", r.before.distortion,
               r.after.distortion, t ? &t->distortion_before : nullptr,
               t ? &t->distortion_after : nullptr);
  if (r.scenario.calibration_mode && *r.scenario.calibration_mode == "unknown") {
    o << "In the unknown-attitude (on-board) mode one rigid rotation of the whole LOS field\n"
         "is unobservable from GPS LOS alone: the epoch attitudes absorb it (method.md\n"
         "section 6). The calibration therefore cannot remove a mean misalignment that is\n"
         "such a rotation; the flight module fixes that freedom so that the calibration\n"
         "adds no net rotation (fsw/modes/README.md). What the after column shows of the\n"
         "misalignment is the part that is not one rigid rotation; the constant part of the\n"
         "attitude error below is the rotation left.\n\n";
    if (r.calibrated && r.after.attitude_error_axis_mean && r.after.attitude_error_rms_about_mean) {
      const Eigen::Vector3d m = *r.after.attitude_error_axis_mean;
      char line[200];
      std::snprintf(line, sizeof line,
                    "- calibrated attitude error: constant part (%.3f, %.3f, %.3f), |%.3f|; "
                    "RMS about it %.3f arc-minutes\n\n",
                    m.x(), m.y(), m.z(), m.norm(), *r.after.attitude_error_rms_about_mean);
      o << line;
    }
  }

  o << "### CDF read-outs the thesis quotes (arc-minutes)\n\n";
  o << "| figure | thesis before | thesis after | project before | project after |\n";
  o << "| --- | ---: | ---: | ---: | ---: |\n";
  const std::string none = "no calibrated solution";
  o << "| residual LOS error at p = 0.8 | " << f3(t ? t->los_error_p80_before : std::nullopt)
    << " | " << f3(t ? t->los_error_p80_after : std::nullopt) << " | "
    << f3(p80(r.before.los_error)) << " | " << (r.calibrated ? f3(p80(r.after.los_error)) : none)
    << " |\n";
  o << "| attitude error at p = 0.5 | " << f3(t ? t->attitude_error_p50_before : std::nullopt)
    << " | " << f3(t ? t->attitude_error_p50_after : std::nullopt) << " | "
    << f3(p50(r.before.attitude_error)) << " | "
    << (r.calibrated ? f3(p50(r.after.attitude_error)) : none) << " |\n\n";
  if (t && std::string(t->note).size())
    o << "Thesis: " << t->note << ".\n\n";

  o << "### Distributions (arc-minutes)\n\n";
  o << "| figure | p50 | p80 | p95 | RMS | samples |\n| --- | ---: | ---: | ---: | ---: | ---: |\n";
  dist_row(o, "LOS error, before", r.before.los_error);
  if (r.calibrated)
    dist_row(o, "LOS error, after", r.after.los_error);
  dist_row(o, "attitude error, before", r.before.attitude_error);
  if (r.calibrated)
    dist_row(o, "attitude error, after", r.after.attitude_error);
  if (!r.calibrated)
    o << "| after | no calibrated solution | | | | |\n";
  o << "\n";

  o << "### Attitude error by number of satellites used (arc-minutes, mean and standard "
       "deviation)\n\n";
  o << "| n_sv | epochs | before mean | before std | after mean | after std |\n";
  o << "| ---: | ---: | ---: | ---: | ---: | ---: |\n";
  for (const ByNsv& b : r.by_nsv) {
    o << "| " << b.n_sv << " | " << b.before.count << " | " << f3(b.before.mean) << " | "
      << f3(b.before.std) << " | " << (b.after ? f3(b.after->mean) : "-") << " | "
      << (b.after ? f3(b.after->std) : "-") << " |\n";
  }
  o << "\n";

  o << "### Raw figures over every evaluation epoch (" << r.raw_all.epochs << " epochs, "
    << r.raw_all.los_samples << " LOS)\n\n";
  o << "misalignment x/y/z/total " << f3(comp(r.raw_all.misalignment, 0)) << " / "
    << f3(comp(r.raw_all.misalignment, 1)) << " / " << f3(comp(r.raw_all.misalignment, 2))
    << " / **" << f3(comp(r.raw_all.misalignment, 3)) << "**; distortion "
    << f3(comp(r.raw_all.distortion, 0)) << " / " << f3(comp(r.raw_all.distortion, 1)) << " / "
    << f3(comp(r.raw_all.distortion, 2)) << " / **" << f3(comp(r.raw_all.distortion, 3))
    << "**; LOS error p80 " << f3(p80(r.raw_all.los_error)) << "; attitude error p50 "
    << f3(p50(r.raw_all.attitude_error)) << "\n\n";

  o << "### Training\n\n";
  if (r.training) {
    o << "frames " << r.training->frames << ", outer iterations " << r.training->outer_iterations
      << ", LM iterations " << r.training->lm_iterations << ", final loss "
      << f3(r.training->final_loss) << ", final state " << r.training->final_state << "\n";
  } else {
    o << "no calibration.csv in the run\n";
  }
  return o.str();
}

std::string summary_table(const Report& r) {
  std::ostringstream o;
  const ThesisCase* t = r.thesis;
  const std::string none = r.calibrated ? "-" : "no cal.";
  o << r.scenario.name << ": " << r.evaluation_epochs << " evaluation epochs, "
    << r.calibrated_epochs << " calibrated"
    << (t ? std::string(", thesis case ") + t->key : std::string(", no thesis case")) << "\n";
  o << "| arc-minutes | thesis before | thesis after | before | after |\n| --- | ---: | ---: | "
       "---: | ---: |\n";
  auto row = [&](const char* what, const std::optional<double>& tb, const std::optional<double>& ta,
                 const std::optional<double>& b, const std::optional<double>& a) {
    o << "| " << what << " | " << f3(tb) << " | " << f3(ta) << " | " << f3(b) << " | "
      << (r.calibrated ? f3(a) : none) << " |\n";
  };
  row("mean misalignment, total", t ? t->misalignment_before[3] : std::nullopt,
      t ? t->misalignment_after[3] : std::nullopt, comp(r.before.misalignment, 3),
      comp(r.after.misalignment, 3));
  row("mean distortion, total", t ? t->distortion_before[3] : std::nullopt,
      t ? t->distortion_after[3] : std::nullopt, comp(r.before.distortion, 3),
      comp(r.after.distortion, 3));
  row("LOS error p80", t ? t->los_error_p80_before : std::nullopt,
      t ? t->los_error_p80_after : std::nullopt, p80(r.before.los_error), p80(r.after.los_error));
  row("attitude error p50", t ? t->attitude_error_p50_before : std::nullopt,
      t ? t->attitude_error_p50_after : std::nullopt, p50(r.before.attitude_error),
      p50(r.after.attitude_error));
  return o.str();
}

std::string los_samples_csv(const Report& r) {
  std::ostringstream o;
  o << "t_s,prn,compared,true_x,true_y,true_z,raw_x,raw_y,raw_z,cal_valid,cal_x,cal_y,cal_z,err_"
       "raw_arcmin,"
       "err_cal_arcmin\n";
  for (const LosSample& s : r.los_samples) {
    o << num(s.t) << ',' << s.prn << ',' << (s.compared ? 1 : 0);
    for (int i = 0; i < 3; ++i)
      o << ',' << num(s.u_true(i));
    for (int i = 0; i < 3; ++i)
      o << ',' << num(s.raw(i));
    o << ',' << (s.cal_valid ? 1 : 0);
    for (int i = 0; i < 3; ++i)
      o << ',' << (s.cal_valid ? num(s.cal(i)) : "");
    o << ',' << num(s.err_raw) << ',' << (s.cal_valid ? num(s.err_cal) : "") << '\n';
  }
  return o.str();
}

std::string epoch_samples_csv(const Report& r) {
  std::ostringstream o;
  o << "t_s,n_sv,compared,raw_valid,cal_valid,att_err_raw_arcmin,att_err_cal_arcmin\n";
  for (const EpochSample& s : r.epoch_samples) {
    o << num(s.t) << ',' << s.n_sv << ',' << (s.compared ? 1 : 0) << ',' << (s.raw_valid ? 1 : 0)
      << ',' << (s.cal_valid ? 1 : 0) << ',' << (s.raw_valid ? num(s.err_raw) : "") << ','
      << (s.cal_valid ? num(s.err_cal) : "") << '\n';
  }
  return o.str();
}

}  // namespace gpsatt::eval
