#include "sim/scenario.hpp"

#include <filesystem>
#include <string>

#include "sim/simulator.hpp"

#include "CppUTest/TestHarness.h"

using namespace gpsatt::sim;

namespace {

// The error line a malformed text gets ("" when it loads).
std::string errorOf(const std::string& text) {
  try {
    (void)parseScenario(text, "bad.toml", ".");
  } catch (const ScenarioError& e) {
    return e.line_text();
  }
  return "";
}

}  // namespace

TEST_GROUP(Scenario){};

TEST(Scenario, AnEmptyFileIsTheThesisScenario) {
  const Scenario s = parseScenario("", "empty.toml", ".");
  STRCMP_EQUAL("thesis", s.constellation_model.c_str());
  DOUBLES_EQUAL(7.0e6, s.semi_major_axis_m, 0.0);
  DOUBLES_EQUAL(23.0, s.inclination_deg, 0.0);
  DOUBLES_EQUAL(300.0, s.step_s, 0.0);
  DOUBLES_EQUAL(0.0042, s.multipath_rms_m[0], 0.0);
  DOUBLES_EQUAL(0.0028, s.multipath_rms_m[1], 0.0);
  LONGS_EQUAL(4, s.multipath_seed);
  DOUBLES_EQUAL(0.0005, s.phase_sigma_m, 0.0);
  LONGS_EQUAL(40, s.hidden_units);
  STRCMP_EQUAL("unknown", s.calibration_mode.c_str());
}

TEST(Scenario, EveryScenarioFileInConfigLoadsAndBuildsASimulator) {
  int files = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(GPSATT_SOURCE_DIR) + "/config/scenarios")) {
    if (entry.path().extension() != ".toml")
      continue;
    ++files;
    std::string err;
    try {
      const Scenario s = loadScenario(entry.path().string());
      const Simulator sim(s);
      CHECK_TRUE(sim.epochCount() > 0);
      CHECK_TRUE(sim.satellites().size() >= 24);
    } catch (const ScenarioError& e) {
      err = e.line_text();
    }
    STRCMP_EQUAL("", err.c_str());
  }
  CHECK_TRUE(files >= 9);  // the nine, and any added later
}

TEST(Scenario, AMalformedScenarioGetsItsClearLine) {
  STRCMP_EQUAL("bad.toml:3: key 'scenario.stepp_s': unknown key",
               errorOf("[scenario]\nseed = 3\nstepp_s = 300.0\n").c_str());
  STRCMP_EQUAL("bad.toml:2: key 'noise.phase_sigma_m': expected a number",
               errorOf("[noise]\nphase_sigma_m = \"small\"\n").c_str());
  STRCMP_EQUAL(
      "bad.toml:4: key 'visibility.max_channels': must be in [1, 12], got 13",
      errorOf("[visibility]\n\nearth_grazing_height_m = 5e4\nmax_channels = 13\n").c_str());
  STRCMP_EQUAL("bad.toml:1: key 'orbit': unknown section", errorOf("[orbit]\na = 1\n").c_str());
  STRCMP_EQUAL("bad.toml:2: key 'attitude.misalignment_deg': expected an array of 3 numbers",
               errorOf("[attitude]\nmisalignment_deg = [0.1, 0.2]\n").c_str());
  STRCMP_EQUAL(
      "bad.toml:2: key 'flight.calibration_mode': must be one of \"known\", \"unknown\", got "
      "\"maybe\"",
      errorOf("[flight]\ncalibration_mode = \"maybe\"\n").c_str());
  STRCMP_EQUAL("bad.toml:2: key 'multipath.degree': expected an integer",
               errorOf("[multipath]\ndegree = 15.0\n").c_str());
  STRCMP_EQUAL("bad.toml:3: key 'receiver.format': must be in [0, 2], got 3",
               errorOf("[receiver]\n\nformat = 3\n").c_str());
  STRCMP_EQUAL("bad.toml:2: key 'receiver.format': expected an integer",
               errorOf("[receiver]\nformat = \"raw\"\n").c_str());
  // A syntax error names its line too.
  const std::string syntax = errorOf("[scenario]\nseed = = 1\n");
  CHECK_TRUE(syntax.rfind("bad.toml:2: key '(syntax)': ", 0) == 0);
}

TEST(Scenario, TheWrittenScenarioReadsBackToTheSameValues) {
  Scenario s = parseScenario(
      "[scenario]\nseed = 9\nstep_s = 60\n[attitude]\nmisalignment_deg = [0.1, 0, 0]\n", "a.toml",
      ".");
  const std::string text = formatScenario(s);
  const Scenario t = parseScenario(text, "b.toml", ".");
  STRCMP_EQUAL(text.c_str(), formatScenario(t).c_str());
  LONGS_EQUAL(9, t.seed);
  DOUBLES_EQUAL(60.0, t.step_s, 0.0);
  DOUBLES_EQUAL(0.1, t.misalignment_deg[0], 0.0);
}

TEST(Scenario, TheFlightCalibratorKeysAreKeptForTheParameterFileAndWrittenBack) {
  // Unset: nothing of them is written (the flight's defaults apply).
  const Scenario none = parseScenario("", "a.toml", ".");
  CHECK_TRUE(none.calibrator.empty());
  CHECK_TRUE(formatScenario(none).find("calibrator") == std::string::npos);
  CHECK_TRUE(formatScenario(none).find("rbf_") == std::string::npos);
  const Scenario s = parseScenario(
      "[flight]\ncalibrator = \"rbf\"\nrbf_spacing = 0.2\nrbf_ridge = 0.0\nrbf_cg_iterations = "
      "50\n",
      "a.toml", ".");
  STRCMP_EQUAL("rbf", s.calibrator.c_str());
  DOUBLES_EQUAL(0.2, s.rbf_spacing, 0.0);
  DOUBLES_EQUAL(0.0, s.rbf_ridge, 0.0);
  LONGS_EQUAL(50, s.rbf_cg_iterations);
  const Scenario t = parseScenario(formatScenario(s), "b.toml", ".");
  STRCMP_EQUAL(formatScenario(s).c_str(), formatScenario(t).c_str());
  STRCMP_EQUAL("rbf", t.calibrator.c_str());
  LONGS_EQUAL(50, t.rbf_cg_iterations);
  STRCMP_EQUAL("bad.toml:2: key 'flight.calibrator': must be one of \"mlp\", \"rbf\", got \"grid\"",
               errorOf("[flight]\ncalibrator = \"grid\"\n").c_str());
}
