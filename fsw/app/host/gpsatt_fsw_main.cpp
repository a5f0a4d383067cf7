// gpsatt-fsw: the flight module on the host, fed through a HAL link.
//
//   gpsatt-fsw --link SPEC --tm FILE [--params FILE] [--dump-calibration DIR] [--nv FILE]
//              [--ground-first FILE]
// --ground-first: a file of ground packets (gpsatt-tm --table-upload /
// --dump-table) read before the link.
//   gpsatt-fsw --param-table toml|markdown
//
// Every error is one line on stderr naming the path and the reason.
// The module is the same statically allocated FlightModule the target image
// runs; this driver only opens the links, steps it until the uplink ends,
// and reports progress and the per-task execution times on stderr.
#include "fsw/app/flight_module.hpp"
#include "fsw/app/host/params_file.hpp"
#include "hal/host/host_link.hpp"
#include "hal/host/nv_file.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <string>
#include <sys/stat.h>
#include <vector>

namespace {

using gpsatt::app::FlightModule;

FlightModule g_module;  // static storage, as on the target

std::uint64_t steady_us(void* /*context*/) {
  return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::microseconds>(
                                        std::chrono::steady_clock::now().time_since_epoch())
                                        .count());
}

constexpr const char* kUsage =
    "usage: gpsatt-fsw --link SPEC --tm FILE [--params FILE] [--dump-calibration DIR] [--nv FILE]\n"
    "                  [--ground-first FILE]\n"
    "       gpsatt-fsw --param-table toml|markdown\n";

int usage(const std::string& msg) {
  std::fprintf(stderr, "gpsatt-fsw: error: %s\n%s", msg.c_str(), kUsage);
  return 2;
}

int error(const std::string& msg, int rc) {
  std::fprintf(stderr, "gpsatt-fsw: error: %s\n", msg.c_str());
  return rc;
}

// mkdir -p: "" on success, else "PATH: reason".
std::string make_directories(const std::string& dir) {
  std::string path;
  std::size_t at = 0;
  while (at != std::string::npos) {
    at = dir.find('/', at + 1);
    path = dir.substr(0, at);
    if (path.empty() || path == ".") {
      continue;
    }
    struct stat st {};
    if (stat(path.c_str(), &st) == 0) {
      if (!S_ISDIR(st.st_mode)) {
        return path + ": " + std::strerror(ENOTDIR);
      }
      continue;
    }
    if (mkdir(path.c_str(), 0755) != 0 && errno != EEXIST) {
      return path + ": " + std::strerror(errno);
    }
  }
  return "";
}

// The first link to its end, then the second (--ground-first).
class ChainLink final : public gpsatt::hal::Link {
 public:
  ChainLink(gpsatt::hal::Link* first, gpsatt::hal::Link* then) : first_(first), then_(then) {}
  gpsatt::hal::IoResult read(std::uint8_t* buf, std::size_t cap) override {
    if (first_ != nullptr) {
      const gpsatt::hal::IoResult r = first_->read(buf, cap);
      if (r.status != gpsatt::hal::HalStatus::EndOfStream) {
        return r;
      }
      first_ = nullptr;
    }
    return then_->read(buf, cap);
  }
  gpsatt::hal::IoResult write(const std::uint8_t* buf, std::size_t n) override {
    return then_->write(buf, n);
  }

 private:
  gpsatt::hal::Link* first_;
  gpsatt::hal::Link* then_;
};

double median(std::vector<double> v) {
  if (v.empty()) {
    return 0.0;
  }
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// "FILE: reason" of the last failed file operation.
std::string io_error(const std::string& path) {
  return path + ": " + std::strerror(errno != 0 ? errno : EIO);
}

// "" on success, else the file and the reason.
std::string dump_calibration(const std::string& dir, const FlightModule& m) {
  const gpsatt::calib::Calibrator& c = m.calibration().calibrator();
  const gpsatt::calib::WindowFit& fit = c.fit();
  const std::string set_path = dir + "/training_set.csv";
  errno = 0;
  std::ofstream set(set_path);
  if (!set) {
    return io_error(set_path);
  }
  // Where each sample came from: the window epoch's time and the PRN (the
  // fault campaign checks them against faults.csv, docs/faults.md).
  const std::string origin_path = dir + "/training_origin.csv";
  std::ofstream origin(origin_path);
  if (!origin) {
    return io_error(origin_path);
  }
  set << "sample,validation,in_x,in_y,target_x,target_y\n";
  set.precision(17);
  origin << "sample,window_epoch,t_gps_s,prn\n";
  origin.precision(17);
  const gpsatt::phase_buffer::PhaseBuffer& window = m.calibration().window();
  for (std::size_t i = 0; i < fit.sample_count(); ++i) {
    gpsatt::Vec2 in;
    gpsatt::Vec2 tgt;
    if (fit.pair(i, &in, &tgt) != gpsatt::Status::Ok) {
      continue;
    }
    set << i << ',' << (fit.is_validation(i) ? 1 : 0) << ',' << in.x() << ',' << in.y() << ','
        << tgt.x() << ',' << tgt.y() << '\n';
    using View = gpsatt::modes::CalibrationController::WindowView;
    const std::size_t j = fit.source_index(i);
    const std::size_t e = View::epoch_of(j);
    const std::size_t ch = View::channel_of(j);
    if (e < window.size() && ch < window.epoch(e).n_entries) {
      origin << i << ',' << e << ',' << window.epoch(e).t_s << ','
             << static_cast<int>(window.entry(e, ch).prn) << '\n';
    }
  }
  set.close();
  origin.close();
  if (!set || !origin) {
    return io_error(!set ? set_path : origin_path);
  }
  // The model in force: rbf.csv for the radial basis functions, else weights.csv.
  const bool rbf_model = c.kind() == gpsatt::calib::CalibratorKind::Rbf;
  const std::string m_path = dir + (rbf_model ? "/rbf.csv" : "/weights.csv");
  std::ofstream f(m_path);
  if (!f) {
    return io_error(m_path);
  }
  f.precision(17);
  if (rbf_model) {
    const gpsatt::calib::Rbf& rbf = c.active_rbf();
    f << "# radial basis functions (fsw/calib/rbf.hpp): Gaussians of width " << rbf.spacing()
      << " on the stereographic lattice of that spacing; out = p + sum c_k phi_k(p)\n"
      << "k,centre_x,centre_y,c_x,c_y\n";
    for (std::size_t k = 0; k < rbf.size(); ++k) {
      const gpsatt::Vec2 z = rbf.centre(k);
      f << k << ',' << z.x() << ',' << z.y() << ',' << rbf.coefficients()[2 * k] << ','
        << rbf.coefficients()[2 * k + 1] << '\n';
    }
  } else {
    const gpsatt::calib::Mlp& net = c.active();
    f << "# 2-" << net.hidden() << "-2 network, parameter layout of fsw/calib/mlp.hpp; input scale "
      << gpsatt::calib::Mlp::kInputScale << "\nindex,value\n";
    for (std::size_t p = 0; p < net.parameter_count(); ++p) {
      f << p << ',' << net.parameters()[p] << '\n';
    }
  }
  f.close();
  return f ? "" : io_error(m_path);
}

}  // namespace

int main(int argc, char** argv) {
  std::string link_spec;
  std::string tm_path;
  std::string params_path;
  std::string dump_dir;
  std::string table_format;
  std::string nv_path;
  std::string ground_first;
  // Every option takes one value.
  const struct {
    const char* name;
    std::string* value;
  } options[] = {{"--link", &link_spec},           {"--tm", &tm_path},
                 {"--params", &params_path},       {"--dump-calibration", &dump_dir},
                 {"--ground-first", &ground_first}, {"--nv", &nv_path},
                 {"--param-table", &table_format}};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-h" || a == "--help") {
      std::printf("%s", kUsage);
      return 0;
    }
    std::string* target = nullptr;
    for (const auto& o : options) {
      target = a == o.name ? o.value : target;
    }
    if (target == nullptr) {
      return usage("unknown argument '" + a + "'");
    }
    if (i + 1 >= argc) {
      return usage("'" + a + "' needs a value");
    }
    *target = argv[++i];
  }
  if (!table_format.empty()) {
    namespace ah = gpsatt::app::host;
    if (table_format != "toml" && table_format != "markdown") {
      return usage("--param-table: unknown format '" + table_format + "' (toml or markdown)");
    }
    std::printf(
        "%s",
        (table_format == "toml" ? ah::param_table_toml() : ah::param_table_markdown()).c_str());
    return 0;
  }
  if (link_spec.empty() || tm_path.empty()) {
    return usage("--link and --tm are required");
  }

  gpsatt::app::Params params;
  if (!params_path.empty()) {
    const auto r = gpsatt::app::host::load_params_file(params_path, &params);
    if (!r.ok) {
      std::fprintf(stderr, "%s\n", r.error.c_str());
      return 2;
    }
  }
  gpsatt::param::Id bad = gpsatt::param::Id::None;
  if (g_module.configure(params, &bad) != gpsatt::Status::Ok) {
    return error("parameter '" + gpsatt::app::host::param_name(bad) + "' out of range", 2);
  }
  // The dump's directory first: a 24 h flight must not end unable to write it.
  if (!dump_dir.empty()) {
    const std::string why = make_directories(dump_dir);
    if (!why.empty()) {
      return error("--dump-calibration: cannot create the directory " + why, 2);
    }
  }

  namespace hh = gpsatt::hal::host;
  hh::OpenResult up = hh::open_link(link_spec, hh::Access::Read);
  if (!up.link) {
    return error("--link: " + up.error, 2);
  }
  hh::OpenResult first;
  if (!ground_first.empty()) {
    first = hh::open_link("file:" + ground_first, hh::Access::Read);
    if (!first.link) {
      return error("--ground-first: " + first.error, 2);
    }
  }
  ChainLink chain(first.link.get(), up.link.get());
  hh::OpenResult down = hh::open_link("file:" + tm_path, hh::Access::Write);
  if (!down.link) {
    return error("--tm: " + down.error, 2);
  }
  if (g_module.init(&chain, down.link.get(), &steady_us, nullptr) != gpsatt::Status::Ok) {
    std::fprintf(stderr, "gpsatt-fsw: error: flight module initialisation failed\n");
    return 1;
  }

  // The non-volatile store (docs/faults.md, "NV in the flight module"):
  // created and zero-extended (empty) if missing; what it holds is restored.
  std::unique_ptr<hh::FileNvDevice> nv;
  if (!nv_path.empty()) {
    std::string why;
    nv = hh::FileNvDevice::open(
        nv_path, gpsatt::hal::NvStore::required_bytes(gpsatt::app::kNvLayout, gpsatt::app::kNvRecords),
        false, &why);
    if (!nv) {
      return error("--nv: " + why, 2);
    }
    const gpsatt::hal::NvStatus s = g_module.attach_nv(nv.get());
    if (s != gpsatt::hal::NvStatus::Ok) {
      return error("--nv: " + nv_path + ": " + gpsatt::hal::nv_status_name(s), 2);
    }
    const gpsatt::app::NvBootReport& b = g_module.nv_boot();
    std::fprintf(stderr, "gpsatt-fsw: store %s:", nv_path.c_str());
    const char* names[gpsatt::app::kNvRecords] = {"state", "table", "window", "ephemeris"};
    for (std::size_t r = 0; r < gpsatt::app::kNvRecords; ++r) {
      const bool unread = r == gpsatt::app::kNvWindow && g_module.mode() == gpsatt::modes::Mode::Correct;
      std::fprintf(stderr, " %s %s", names[r],
                   unread ? "(not needed)" : gpsatt::hal::nv_status_name(b.status[r]));
    }
    std::fprintf(stderr, "; restored: %u window epochs, %u ephemeris sets, %s, %s\n",
                 b.window_epochs, b.ephemeris_sets,
                 b.in_force == 1 ? "a network in force" : (b.in_force == 2 ? "the identity in force" : "no calibration in force"),
                 gpsatt::modes::mode_name(g_module.mode()));
  }

  const gpsatt::scheduler::Scheduler& sched = g_module.schedule();
  std::vector<std::vector<double>> task_us(sched.stage_count());
  std::uint32_t frames_seen = 0;
  bool link_error = false;
  const auto t0 = std::chrono::steady_clock::now();
  for (;;) {
    const gpsatt::app::StepResult r = g_module.step();
    if (r.frames > 0 && g_module.counters().frames != frames_seen) {
      frames_seen = g_module.counters().frames;
      for (std::size_t k = 0; k < sched.stage_count(); ++k) {
        task_us[k].push_back(static_cast<double>(sched.stats(k).last_ticks));
      }
      if (frames_seen % 12 == 0) {
        const auto& rep = g_module.calibration().report();
        std::fprintf(stderr, "gpsatt-fsw: %u frames (%.1f h), %s, window %u, LM %u, outer %u\n",
                     frames_seen, frames_seen * 300.0 / 3600.0,
                     gpsatt::modes::mode_name(g_module.mode()), rep.window_epochs,
                     rep.lm_iterations, rep.outer_iteration);
      }
    }
    if (r.link_error) {
      link_error = true;
      break;
    }
    if (r.end_of_stream) {
      (void)g_module.finish();
      break;
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const auto& c = g_module.counters();
  const auto& rep = g_module.calibration().report();
  std::fprintf(stderr,
               "gpsatt-fsw: %u frames in %.2f s: %u raw and %u calibrated solutions, %u epochs "
               "without one; %u packets accepted, %u rejected\n",
               c.frames, wall, c.raw_solutions, c.cal_solutions, c.no_solution,
               g_module.decoder().accepted_total(), g_module.decoder().rejected_total());
  std::fprintf(stderr,
               "gpsatt-fsw: calibration %s, LM iterations %u over %u frames, outer iterations %u, "
               "loss %.3e, validation %.3e\n",
               gpsatt::modes::mode_name(g_module.mode()), rep.lm_iterations, rep.frames_training,
               rep.outer_iteration, rep.loss, rep.validation_loss);
  std::fprintf(stderr, "gpsatt-fsw: task execution time per frame (us): median / max\n");
  for (std::size_t k = 0; k < sched.stage_count(); ++k) {
    std::fprintf(stderr, "gpsatt-fsw:   %-13s %10.0f / %10llu\n", sched.stage(k).name,
                 median(task_us[k]), static_cast<unsigned long long>(sched.stats(k).max_ticks));
  }
  if (!dump_dir.empty()) {
    const std::string why = dump_calibration(dump_dir, g_module);
    if (!why.empty()) {
      return error("--dump-calibration: cannot write " + why, 1);
    }
  }
  return link_error ? 1 : 0;
}
