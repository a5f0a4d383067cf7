// gpsatt-tm's decoding into CSV files (tools/tm), on generated telemetry.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "hal/codec.hpp"
#include "tests/hal/samples.hpp"
#include "tools/tm/tm_csv.hpp"

#include "CppUTest/TestHarness.h"

using namespace gpsatt::hal;

namespace {

std::vector<std::string> lines(const std::string& path) {
  std::ifstream f(path);
  std::vector<std::string> out;
  std::string l;
  while (std::getline(f, l))
    out.push_back(l);
  return out;
}

std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream s(line);
  std::string f;
  while (std::getline(s, f, ','))
    out.push_back(f);
  return out;
}

struct TempDir {
  std::string path = "/tmp/gpsatt_tm_test_" + std::to_string(getpid());
  TempDir() { std::filesystem::create_directories(path); }
  ~TempDir() { std::filesystem::remove_all(path); }
};

void append(std::vector<std::uint8_t>* v, const Packet& p) {
  std::uint8_t b[kMaxPacketBytes];
  const EncodeResult e = encode(p, b, sizeof(b));
  CHECK_TRUE(e.ok());
  v->insert(v->end(), b, b + e.size);
}

void write_file(const std::string& path, const std::vector<std::uint8_t>& v) {
  std::ofstream f(path, std::ios::binary);
  f.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size()));
}

}  // namespace

TEST_GROUP(TelemetryCsv){};

TEST(TelemetryCsv, WritesOneRowPerPacketWithTheContractColumns) {
  TempDir dir;
  std::vector<std::uint8_t> tm;
  Packet p;
  for (int k = 0; k < 3; ++k) {  // three epochs of every TM packet, garbage between
    for (std::size_t i = 5; i < test::kSampleCount; ++i) {
      test::make_sample(i, 300.0 * k, &p);
      append(&tm, p);
      tm.push_back(0x55);
    }
  }
  std::vector<std::uint8_t> bad = tm;  // a corrupted copy of the first packet at the end
  bad.resize(102);
  bad[50] ^= 0x10;
  tm.insert(tm.end(), bad.begin(), bad.end());
  write_file(dir.path + "/tm.bin", tm);

  gpsatt::tm::TmOptions opt;
  opt.input = dir.path + "/tm.bin";
  opt.out_dir = dir.path + "/out";
  std::ostringstream report;
  gpsatt::tm::TmSummary sum;
  std::string error;
  LONGS_EQUAL(0, gpsatt::tm::decode_telemetry_file(opt, report, &sum, &error));
  UNSIGNED_LONGS_EQUAL(15, sum.accepted);
  // Each garbage byte right after a good packet is a lost sync (15), plus the corrupted copy.
  UNSIGNED_LONGS_EQUAL(16, sum.rejected);
  UNSIGNED_LONGS_EQUAL(15 + 102, sum.discarded);
  CHECK(report.str().find("bad-header 15") != std::string::npos);
  CHECK(report.str().find("crc-mismatch 1") != std::string::npos);

  const auto att = lines(opt.out_dir + "/attitude.csv");
  UNSIGNED_LONGS_EQUAL(4, att.size());
  const std::string contract =
      "t_s,mode,n_sv,raw_valid,raw_qw,raw_qx,raw_qy,raw_qz,cal_valid,cal_qw,cal_qx,cal_qy,cal_qz";
  STRCMP_EQUAL(contract.c_str(),
               att[0].substr(0, contract.size()).c_str());  // extra columns only after
  auto f = fields(att[2]);
  STRCMP_EQUAL("300.5", f[0].c_str());  // 300 s + the sample's 0.5 s offset
  STRCMP_EQUAL("unknown", f[1].c_str());
  STRCMP_EQUAL("7", f[2].c_str());
  DOUBLES_EQUAL(0.6, std::strtod(f[4].c_str(), nullptr), 0.0);  // %.17g: exact
  DOUBLES_EQUAL(-0.8, std::strtod(f[12].c_str(), nullptr), 0.0);

  const auto los = lines(opt.out_dir + "/los.csv");
  UNSIGNED_LONGS_EQUAL(1 + 3 * 3, los.size());
  STRCMP_EQUAL("t_s,prn,raw_x,raw_y,raw_z,cal_valid,cal_x,cal_y,cal_z", los[0].c_str());
  f = fields(los[2]);
  STRCMP_EQUAL("29", f[1].c_str());
  STRCMP_EQUAL("1", f[5].c_str());

  const auto cal = lines(opt.out_dir + "/calibration.csv");
  UNSIGNED_LONGS_EQUAL(4, cal.size());
  STRCMP_EQUAL("t_s,mode,state,window_epochs,outer_iteration,lm_iteration,loss,mu", cal[0].c_str());
  f = fields(cal[1]);
  STRCMP_EQUAL("train", f[2].c_str());
  STRCMP_EQUAL("288", f[3].c_str());
  STRCMP_EQUAL("41", f[5].c_str());

  const auto ev = lines(opt.out_dir + "/events.csv");
  UNSIGNED_LONGS_EQUAL(4, ev.size());
  STRCMP_EQUAL("t_s,severity,id,text", ev[0].c_str());
  f = fields(ev[1]);
  UNSIGNED_LONGS_EQUAL(4, f.size());
  STRCMP_EQUAL("info", f[1].c_str());
  STRCMP_EQUAL("8", f[2].c_str());
  CHECK(f[3].rfind("training converged: 0.333", 0) == 0);

  const auto health = lines(opt.out_dir + "/health.csv");
  UNSIGNED_LONGS_EQUAL(4, health.size());
}

TEST(TelemetryCsv, RandomBytesGiveEmptyTablesAndZeroAccepted) {
  TempDir dir;
  std::vector<std::uint8_t> junk(200000);
  test::Rng rng{99};
  for (auto& b : junk)
    b = static_cast<std::uint8_t>(rng.next() >> 40);
  write_file(dir.path + "/junk.bin", junk);
  gpsatt::tm::TmOptions opt;
  opt.input = dir.path + "/junk.bin";
  opt.out_dir = dir.path + "/out";
  std::ostringstream report;
  gpsatt::tm::TmSummary sum;
  std::string error;
  LONGS_EQUAL(0, gpsatt::tm::decode_telemetry_file(opt, report, &sum, &error));
  UNSIGNED_LONGS_EQUAL(0, sum.accepted);
  UNSIGNED_LONGS_EQUAL(junk.size(), sum.discarded);
  UNSIGNED_LONGS_EQUAL(1, lines(opt.out_dir + "/attitude.csv").size());  // the header alone
  CHECK(report.str().find("0 packets accepted") != std::string::npos);
}

TEST(TelemetryCsv, AMissingFileIsOneClearError) {
  gpsatt::tm::TmOptions opt;
  opt.input = "/nonexistent/tm.bin";
  opt.out_dir = "/tmp/gpsatt_tm_never";
  std::ostringstream report;
  gpsatt::tm::TmSummary sum;
  std::string error;
  LONGS_EQUAL(2, gpsatt::tm::decode_telemetry_file(opt, report, &sum, &error));
  CHECK(error.find("/nonexistent/tm.bin") != std::string::npos);
}

TEST(TelemetryCsv, TimesAreExactSecondsSinceTheEpoch) {
  GpsTime t{};
  t.week = 1135;
  t.tow_ns = 1;
  STRCMP_EQUAL("604800.000000001", gpsatt::tm::seconds_text(t, 1134, 0).c_str());
  t.week = 1134;
  t.tow_ns = 300000000000ULL;
  STRCMP_EQUAL("300", gpsatt::tm::seconds_text(t, 1134, 0).c_str());
  STRCMP_EQUAL("-0.5", gpsatt::tm::seconds_text(t, 1134, 300500000000LL).c_str());
}
