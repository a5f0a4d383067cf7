// The parameter table (fsw/core/param_table.hpp) against its copies and its
// readers: docs/parameters.md's generated table and config/params/default.toml
// must be what gpsatt-fsw --param-table prints, and the host parameter file's
// reader must accept every row's edges and refuse what lies beyond them.
#include "fsw/app/host/params_file.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "CppUTest/TestHarness.h"

namespace ah = gpsatt::app::host;
using gpsatt::app::Params;
using gpsatt::param::Id;
using gpsatt::param::Kind;
using gpsatt::param::Row;

namespace {

std::string read_file(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// The block NAME of a Markdown file, markers included; empty if missing.
std::string block_of(const std::string& text, const std::string& name) {
  const std::string begin = "<!-- generated: " + name + " ";
  const std::string end = "<!-- end generated: " + name + " -->\n";
  const std::size_t a = text.find(begin);
  const std::size_t b = a == std::string::npos ? a : text.find(end, a);
  return b == std::string::npos ? std::string() : text.substr(a, b + end.size() - a);
}

// Loads "[section]\nkey = value\n" over the defaults.
ah::ParamsFileResult load(const Row& r, const std::string& value, Params* p) {
  const std::string path = GPSATT_WORK_DIR "/param_" + std::string(r.key) + ".toml";
  {
    std::ofstream f(path);
    f << "[" << r.section << "]\n" << r.key << " = " << value << "\n";
  }
  *p = Params{};
  return ah::load_params_file(path, p);
}

std::string toml_number(const Row& r, double v) {
  std::ostringstream s;
  s.precision(17);
  if (r.kind == Kind::Integer) {
    s << static_cast<long long>(v);
  } else {
    s << std::showpoint << v;
  }
  return s.str();
}

}  // namespace

TEST_GROUP(ParamDocs){};

TEST(ParamDocs, DocsTableIsTheParameterTable) {
  const std::string doc = read_file(GPSATT_SOURCE_DIR "/docs/parameters.md");
  CHECK_FALSE(doc.empty());
  const std::string want = "<!-- generated: parameters (gpsatt-fsw --param-table markdown) -->\n" +
                           ah::param_table_markdown() + "<!-- end generated: parameters -->\n";
  // On a difference: paste gpsatt-fsw --param-table markdown into docs/parameters.md.
  STRCMP_EQUAL(want.c_str(), block_of(doc, "parameters").c_str());
}

TEST(ParamDocs, DefaultTomlIsTheParameterTable) {
  const std::string have = read_file(GPSATT_SOURCE_DIR "/config/params/default.toml");
  // On a difference: gpsatt-fsw --param-table toml > config/params/default.toml
  STRCMP_EQUAL(ah::param_table_toml().c_str(), have.c_str());
}

TEST(ParamDocs, DefaultTomlLoadsToTheDefaults) {
  Params p;
  p.hidden_units = 7;  // the file must set every key back to the table's default
  p.lm.max_iterations = 7;
  const ah::ParamsFileResult r =
      ah::load_params_file(GPSATT_SOURCE_DIR "/config/params/default.toml", &p);
  CHECK_TRUE_TEXT(r.ok, r.error.c_str());
  for (const Row& row : gpsatt::param::kTable) {
    double v = 0.0;
    if (row.kind != Kind::Baselines && row.kind != Kind::Real3) {
      CHECK_TRUE_TEXT(ah::param_value(p, row.id, &v), row.key);
      DOUBLES_EQUAL(row.def, v, 0.0);
    }
  }
}

TEST(ParamDocs, ReaderAcceptsEveryEdgeAndSetsItsField) {
  for (const Row& r : gpsatt::param::kTable) {
    if (r.kind != Kind::Real && r.kind != Kind::Integer) {
      continue;
    }
    for (const double edge : {r.lo, r.hi}) {
      const bool open = edge == r.lo ? r.lo_open : r.hi_open;
      if (!std::isfinite(edge) || open) {
        continue;
      }
      Params p;
      const ah::ParamsFileResult res = load(r, toml_number(r, edge), &p);
      // A rule across rows may refuse an edge (mu_min at its floor is fine);
      // every edge the table allows alone must load.
      CHECK_TRUE_TEXT(res.ok, (std::string(r.key) + ": " + res.error).c_str());
      double v = -1.0;
      CHECK_TRUE_TEXT(ah::param_value(p, r.id, &v), r.key);
      DOUBLES_EQUAL(edge, v, 0.0);
    }
  }
}

namespace {

// A valid value other than the default: twice (or half) the default, one
// more (or less), or the other choice; 0.5 for a zero default.
double other_value(const Row& r) {
  if (r.kind == Kind::Choice) {
    return 1.0 - r.def;
  }
  const double tries[] = {r.kind == Kind::Integer ? r.def + 1.0 : r.def * 2.0,
                          r.kind == Kind::Integer ? r.def - 1.0 : r.def / 2.0, 0.5};
  for (const double v : tries) {
    if (v != r.def && gpsatt::param::valid(r, v)) {
      return v;
    }
  }
  return r.def;
}

}  // namespace

TEST(ParamDocs, EachKeySetsItsOwnFieldAndNoOther) {
  for (const Row& r : gpsatt::param::kTable) {
    if (r.kind == Kind::Baselines || r.kind == Kind::Real3) {
      continue;
    }
    const double v = other_value(r);
    CHECK_TRUE_TEXT(v != r.def, r.key);
    const std::string text = r.kind == Kind::Choice
                                 ? "\"" + std::string(r.choice[static_cast<int>(v)]) + "\""
                                 : toml_number(r, v);
    Params p;
    const ah::ParamsFileResult res = load(r, text, &p);
    CHECK_TRUE_TEXT(res.ok, (std::string(r.key) + ": " + res.error).c_str());
    for (const Row& o : gpsatt::param::kTable) {
      double have = 0.0;
      if (o.kind == Kind::Baselines || o.kind == Kind::Real3) {
        continue;
      }
      CHECK_TRUE_TEXT(ah::param_value(p, o.id, &have), o.key);
      const double want = o.id == r.id ? v : o.def;
      CHECK_TRUE_TEXT(have == want,
                      (std::string(r.key) + " = " + text + " changed " + o.key).c_str());
    }
  }
}

TEST(ParamDocs, ReaderRefusesJustBeyondEveryBoundNamingKeyAndRange) {
  int refused = 0;
  for (const Row& r : gpsatt::param::kTable) {
    if (r.kind != Kind::Real && r.kind != Kind::Integer) {
      continue;
    }
    for (const bool low : {true, false}) {
      const double edge = low ? r.lo : r.hi;
      const bool open = low ? r.lo_open : r.hi_open;
      if (!std::isfinite(edge)) {
        continue;
      }
      double beyond = edge;
      if (!open) {
        const double step =
            r.kind == Kind::Integer ? 1.0 : std::fmax(std::fabs(edge) * 1e-9, 1e-300);
        beyond = low ? edge - step : edge + step;
      }
      if (r.zero_allowed && beyond == 0.0) {
        beyond = 1.0;  // validation_stride: 0 is "none", 1 is refused
      }
      Params p;
      const ah::ParamsFileResult res = load(r, toml_number(r, beyond), &p);
      const std::string what =
          std::string(r.section) + "." + r.key + " = " + toml_number(r, beyond);
      CHECK_FALSE_TEXT(res.ok, what.c_str());
      CHECK_TRUE_TEXT(
          res.error.find("'" + std::string(r.section) + "." + r.key + "'") != std::string::npos,
          (what + ": " + res.error).c_str());
      CHECK_TRUE_TEXT(res.error.find(ah::range_text(r)) != std::string::npos,
                      (what + ": " + res.error).c_str());
      ++refused;
    }
  }
  CHECK(refused >= 30);
}

TEST(ParamDocs, ChoicesAreTheEnumCodes) {
  Params p;
  const Row& mode = gpsatt::param::row(Id::CalibrationMode);
  CHECK_TRUE(load(mode, "\"known\"", &p).ok);
  CHECK(p.calibration_mode == gpsatt::modes::CalibrationMode::Known);
  CHECK_TRUE(load(mode, "\"unknown\"", &p).ok);
  CHECK(p.calibration_mode == gpsatt::modes::CalibrationMode::Unknown);
  const Row& rule = gpsatt::param::row(Id::LmRule);
  CHECK_TRUE(load(rule, "\"trainlm\"", &p).ok);
  CHECK(p.lm.rule == gpsatt::calib::DampingRule::Trainlm);
  CHECK_TRUE(load(rule, "\"nielsen\"", &p).ok);
  CHECK(p.lm.rule == gpsatt::calib::DampingRule::Nielsen);
  const ah::ParamsFileResult bad = load(rule, "\"gauss\"", &p);
  CHECK_FALSE(bad.ok);
  CHECK(bad.error.find("\"trainlm\" or \"nielsen\"") != std::string::npos);
  const Row& model = gpsatt::param::row(Id::CalibratorModel);
  CHECK_TRUE(load(model, "\"rbf\"", &p).ok);
  CHECK(p.calibrator_model == gpsatt::calib::CalibratorKind::Rbf);
  CHECK_TRUE(load(model, "\"mlp\"", &p).ok);
  CHECK(p.calibrator_model == gpsatt::calib::CalibratorKind::Mlp);
  const ah::ParamsFileResult no_model = load(model, "\"grid\"", &p);
  CHECK_FALSE(no_model.ok);
  CHECK(no_model.error.find("'calibrator.model'") != std::string::npos);
}
