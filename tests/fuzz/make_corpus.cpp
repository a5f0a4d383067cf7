// Writes the decoder fuzzer's seed corpus: every packet type alone, a
// 12-channel MEASUREMENT, and mixed streams with garbage, each file prefixed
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
  if (!ok) {
    std::fprintf(stderr, "gpsatt-fuzz-corpus: cannot write in %s\n", dir.c_str());
    return 1;
  }
  return 0;
}
