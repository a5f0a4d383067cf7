// Writes the decoder fuzzer's seed corpus: every packet type alone, a
// 12-channel MEASUREMENT, the segments of a table upload (TABLE_UPLOAD) and
// of a dump (TM_TABLE), and mixed streams with garbage, each file prefixed
// with the fuzzer's chunking byte. Deterministic: the committed
// tests/fuzz/corpus/ is exactly this tool's output (checked by a test).
//   gpsatt-fuzz-corpus DIR
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "hal/codec.hpp"
#include "hal/table_image.hpp"
#include "hal/table_transfer.hpp"
#include "tests/hal/samples.hpp"

using namespace gpsatt::hal;

namespace {

void append(std::vector<std::uint8_t>* v, const Packet& p) {
  std::uint8_t b[kMaxPacketBytes];
  const EncodeResult e = encode(p, b, sizeof(b));
  if (!e.ok()) {
    std::fprintf(stderr, "gpsatt-fuzz-corpus: encode failed\n");
    std::exit(1);
  }
  v->insert(v->end(), b, b + e.size);
}

bool save(const std::string& dir, const std::string& name, const std::vector<std::uint8_t>& v) {
  std::ofstream f(dir + "/" + name, std::ios::binary);
  f.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size()));
  return static_cast<bool>(f);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: gpsatt-fuzz-corpus DIR\n");
    return 2;
  }
  const std::string dir = argv[1];
  Packet p;
  bool ok = true;
  for (std::size_t i = 0; i < test::kSampleCount; ++i) {
    test::make_sample(i, 600.0, &p);
    std::vector<std::uint8_t> v{0};  // chunking byte 0: whole input at once
    append(&v, p);
    ok = ok && save(dir, "single_" + std::string(apid_name(p.apid)) + ".bin", v);
  }
  {
    // A 12-unit table image in TABLE_UPLOAD segments (and the same as TM_TABLE).
    static TableImage t;
    t.hidden = 12;
    t.source = TableSource::Ground;
    t.loss = 1.0 / 3.0e5;
    t.validation_loss = 1.0 / 2.0e5;
    for (std::size_t i = 0; i < t.parameter_count(); ++i) {
      t.params[i] = (static_cast<double>(i) - 30.0) / 7.0;
    }
    std::uint8_t image[kMaxTableImageBytes];
    const std::size_t n = encode_table(t, image, sizeof image);
    for (int tm = 0; tm < 2; ++tm) {
      std::vector<std::uint8_t> v{5};
      for (std::size_t i = 0; i < table_segment_count(n); ++i) {
        if (tm == 0) {
          p.apid = Apid::TableUpload;
          ok = ok && table_segment(image, n, 42, i, test::time_at(700.0), &p.body.table_upload);
        } else {
          p.apid = Apid::TmTable;
          ok = ok && table_segment(image, n, 43, i, test::time_at(700.0), &p.body.tm_table);
        }
        p.sequence_count = static_cast<std::uint16_t>(i);
        append(&v, p);
      }
      ok = ok && save(dir, tm == 0 ? "table_upload_segments.bin" : "tm_table_segments.bin", v);
    }
  }
  {
    test::make_measurement(12, 900.0, &p);
    std::vector<std::uint8_t> v{7};
    append(&v, p);
    ok = ok && save(dir, "measurement_12_channels.bin", v);
  }
  {
    // Every type twice, later epoch second, 3-byte garbage between, chunks of 13.
    std::vector<std::uint8_t> v{13};
    test::Rng rng{2024};
    for (int k = 0; k < 2; ++k) {
      for (std::size_t i = 0; i < test::kSampleCount; ++i) {
        test::make_sample(i, 1000.0 + 300.0 * k, &p);
        append(&v, p);
        for (int g = 0; g < 3; ++g)
          v.push_back(static_cast<std::uint8_t>(rng.next() >> 56));
      }
    }
    ok = ok && save(dir, "mixed_stream_with_garbage.bin", v);
  }
  {
    // A receiver-link epoch as the simulator sends it: nav, measurement.
    std::vector<std::uint8_t> v{1};
    test::make_sample(4, 0.0, &p);
    append(&v, p);
    for (int k = 0; k < 3; ++k) {
      test::make_sample(1, 300.0 * k, &p);
      append(&v, p);
      test::make_measurement(static_cast<std::uint8_t>(4 + k), 300.0 * k + 0.5, &p);
      append(&v, p);
    }
    ok = ok && save(dir, "receiver_epochs.bin", v);
  }
  // MEASUREMENT version 2 (ICD section 3.1): formats 1 and 2 alone, the
  // largest packet (12 channels of format 2, 1412 bytes), and a stream of
  // every range's boundary, each value on it (accepted) then just past it
  // (refused), formats 0, 1, 2 interleaved.
  for (std::uint8_t f = kFormatSingleDifferences; f <= kFormatRawPhase; ++f) {
    test::make_measurement_v2(f, 5, 600.0, &p);
    std::vector<std::uint8_t> v{0};
    append(&v, p);
    ok = ok && save(dir, "single_measurement_format" + std::to_string(f) + ".bin", v);
  }
  {
    test::make_measurement_v2(kFormatRawPhase, 12, 900.0, &p);
    std::vector<std::uint8_t> v{11};
    append(&v, p);
    ok = ok && save(dir, "measurement_format2_12_channels.bin", v);
  }
  {
    // Files of at most 1500 bytes (tools/gpsatt fuzz runs with -max_len=1500).
    std::vector<std::uint8_t> v{0};
    int part = 0;
    const auto add = [&]() {
      std::uint8_t b[kMaxPacketBytes];
      const EncodeResult e = encode(p, b, sizeof(b));
      if (!e.ok()) {
        std::fprintf(stderr, "gpsatt-fuzz-corpus: encode failed\n");
        std::exit(1);
      }
      if (v.size() + e.size > 1500) {
        char name[64];
        std::snprintf(name, sizeof name, "measurement_boundaries_%02d.bin", part++);
        ok = ok && save(dir, name, v);
        v.assign(1, 0);
      }
      v.insert(v.end(), b, b + e.size);
    };
    double t = 2000.0;
    const auto next = [&](std::uint8_t format) {
      if (format == kFormatV1) {
        test::make_measurement(3, t, &p);
      } else {
        test::make_measurement_v2(format, 3, t, &p);
      }
      t += 1.0;
      return &p.body.measurement.channels[0];
    };
    const double cn0[4] = {0.0, 100.0, -0.0, 100.00000000000001};
    const double sd[4] = {1e6, -1e6, 1.0000000001e6, -1.0000000001e6};
    const double phase[4] = {1e12, -1e12, 1.0000001e12, -1.0000001e12};
    const double pr[6] = {0.0, kMinPseudorangeM, kMaxPseudorangeM, 1.8999999e7, 3.0000001e7, -2e7};
    for (std::size_t k = 0; k < 4; ++k) {
      next(kFormatV1)->cn0_dbhz[1] = cn0[k];
      add();
      next(kFormatSingleDifferences)->cn0_dbhz[1] = cn0[k];
      add();
      next(kFormatSingleDifferences)->sd_cycles[k % 3] = sd[k];
      add();
      next(kFormatV1)->sd_cycles[k % 3] = sd[k];
      add();
      next(kFormatRawPhase)->phase_cycles[k] = phase[k];
      add();
    }
    for (std::size_t k = 0; k < 6; ++k) {
      next(kFormatRawPhase)->pseudorange_m[k % 4] = pr[k];
      add();
    }
    for (std::uint8_t f = kFormatSingleDifferences; f <= kFormatRawPhase; ++f) {
      MeasurementChannel* c = next(f);
      c->antenna_status = {kAntennaStatusMask, kAntennaTracking, 0x08, kAntennaTracking};
      c->lock_time_s = {65535, 0, 1, 65534};
      c->antenna_slips = {255, 0, 1, 254};
      add();
      next(f)->antenna_status[3] = 0;  // a value from an antenna that does not track
      add();
    }
    char name[64];
    std::snprintf(name, sizeof name, "measurement_boundaries_%02d.bin", part);
    ok = ok && save(dir, name, v);
  }
  if (!ok) {
    std::fprintf(stderr, "gpsatt-fuzz-corpus: cannot write in %s\n", dir.c_str());
    return 1;
  }
  return 0;
}
