// gpsatt-tm TM_FILE --out DIR [--epoch-week W] [--epoch-tow S]
// gpsatt-tm --icd-tables   (prints the ICD's generated tables, hal/ICD.md)
// gpsatt-tm --table-upload IMAGE --out FILE [--epoch-week W] [--epoch-tow S] [--transaction N]
// gpsatt-tm --dump-table --out FILE [--epoch-week W] [--epoch-tow S]
//   (the ground's packets for the calibration table, tools/tm/ground_commands.hpp)
// Decodes a telemetry file into attitude.csv, los.csv, calibration.csv,
// events.csv (and health.csv) in DIR. t_s is GPS seconds since the epoch
// (default week 1134, 0 s: the thesis scenario's start; tools/gpsatt passes
// the scenario's start_gps_week / start_gps_seconds).
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <string>

#include "tools/tm/ground_commands.hpp"
#include "tools/tm/icd_tables.hpp"
#include "tools/tm/tm_csv.hpp"

namespace {

int usage(const std::string& why) {
  std::cerr << "gpsatt-tm: error: " << why << "\n"
            << "usage: gpsatt-tm TM_FILE --out DIR [--epoch-week W] [--epoch-tow SECONDS]\n"
            << "       gpsatt-tm --icd-tables   (the ICD's generated tables, hal/ICD.md)\n"
            << "       gpsatt-tm --table-upload IMAGE --out FILE [--epoch-week W] [--epoch-tow S] "
               "[--transaction N]\n"
            << "       gpsatt-tm --dump-table --out FILE [--epoch-week W] [--epoch-tow S]\n";
  return 2;
}

bool parse_double(const std::string& s, double* v) {
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  return !s.empty() && end != nullptr && *end == '\0';
}

}  // namespace

int main(int argc, char** argv) {
  gpsatt::tm::TmOptions opt;
  std::string upload_image;
  bool dump_table = false;
  double transaction = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    if (a == "--out" && has_value) {
      opt.out_dir = argv[++i];
    } else if (a == "--epoch-week" && has_value) {
      double w = 0;
      if (!parse_double(argv[++i], &w) || w < 0 || w > 65535 ||
          w != static_cast<double>(static_cast<int>(w))) {
        return usage("--epoch-week must be a whole GPS week 0..65535");
      }
      opt.epoch_week = static_cast<std::uint16_t>(w);
    } else if (a == "--epoch-tow" && has_value) {
      if (!parse_double(argv[++i], &opt.epoch_tow_s) ||
          !(opt.epoch_tow_s >= 0 && opt.epoch_tow_s < 604800)) {
        return usage("--epoch-tow must be seconds of week in [0, 604800)");
      }
    } else if (a == "--table-upload" && has_value) {
      upload_image = argv[++i];
    } else if (a == "--dump-table") {
      dump_table = true;
    } else if (a == "--transaction" && has_value) {
      if (!parse_double(argv[++i], &transaction) || transaction < 0 || transaction > 65535 ||
          transaction != static_cast<double>(static_cast<int>(transaction))) {
        return usage("--transaction must be a whole number 0..65535");
      }
    } else if (a == "--icd-tables" && argc == 2) {
      std::cout << gpsatt::tm::icd_tables();
      return 0;
    } else if (a == "-h" || a == "--help") {
      usage("help");
      return 0;
    } else if (!a.empty() && a[0] == '-') {
      return usage("unknown or incomplete option '" + a + "'");
    } else if (opt.input.empty()) {
      opt.input = a;
    } else {
      return usage("more than one telemetry file ('" + a + "')");
    }
  }
  if (!upload_image.empty() || dump_table) {
    if (opt.out_dir.empty() || !opt.input.empty() || (dump_table && !upload_image.empty())) {
      return usage("--table-upload IMAGE or --dump-table, with --out FILE and no telemetry file");
    }
    gpsatt::tm::GroundPacketOptions g;
    g.out = opt.out_dir;
    g.week = opt.epoch_week;
    g.tow_ns = static_cast<std::uint64_t>(std::llround(opt.epoch_tow_s * 1e9));
    g.transaction = static_cast<std::uint16_t>(transaction);
    std::string error;
    const int rc = dump_table ? gpsatt::tm::write_dump_table(g, &error)
                              : gpsatt::tm::write_table_upload(upload_image, g, &error);
    if (rc != 0) {
      std::cerr << "gpsatt-tm: error: " << error << "\n";
    }
    return rc;
  }
  if (opt.input.empty()) {
    return usage("no telemetry file");
  }
  if (opt.out_dir.empty()) {
    return usage("no --out DIR");
  }
  gpsatt::tm::TmSummary summary;
  std::string error;
  const int rc = gpsatt::tm::decode_telemetry_file(opt, std::cout, &summary, &error);
  if (rc != 0) {
    std::cerr << "gpsatt-tm: error: " << error << "\n";
  }
  return rc;
}
