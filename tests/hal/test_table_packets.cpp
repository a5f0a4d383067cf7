// TABLE_UPLOAD and TM_TABLE (hal/ICD.md 4.3, 5.6) and DUMP_TABLE through the
// codec and the field checks: a round trip of every segment of an image, the
// refusals (length field against the packet, a segment inconsistent in
// itself, DUMP_TABLE with an argument), the flight decoder refusing TM_TABLE
// and gpsatt-tm writing the image it puts together. Host (ground checks).
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <unistd.h>
#include <string>
#include <vector>

#include "hal/codec.hpp"
#include "hal/crc16.hpp"
#include "hal/decoder.hpp"
#include "hal/table_image.hpp"
#include "hal/table_transfer.hpp"
#include "hal/tm_checks.hpp"
#include "tests/hal/samples.hpp"
#include "tools/tm/ground_commands.hpp"
#include "tools/tm/tm_csv.hpp"

#include "CppUTest/TestHarness.h"

using namespace gpsatt::hal;

namespace {

TableImage g_t;
std::uint8_t g_image[kMaxTableImageBytes];
std::uint8_t g_b[kMaxPacketBytes];
Packet g_p;

std::size_t make_image() {
  g_t = TableImage{};
  g_t.hidden = 40;
  g_t.source = TableSource::Ground;
  g_t.loss = 1e-6;
  g_t.validation_loss = 2e-6;
  for (std::size_t i = 0; i < g_t.parameter_count(); ++i) {
    g_t.params[i] = std::cos(0.1 * static_cast<double>(i));
  }
  return encode_table(g_t, g_image, sizeof g_image);
}

// Re-seals a packet's CRC-16 after a change of its bytes.
void reseal(std::size_t n) {
  const std::uint16_t c = crc16(g_b, n - 2);
  g_b[n - 2] = static_cast<std::uint8_t>(c >> 8U);
  g_b[n - 1] = static_cast<std::uint8_t>(c & 0xFFU);
}

}  // namespace

TEST_GROUP(TablePackets){};

TEST(TablePackets, EverySegmentOfAnImageRoundTripsAsTableUploadAndTmTable) {
  const std::size_t n = make_image();
  for (std::size_t i = 0; i < table_segment_count(n); ++i) {
    TableUpload up;
    CHECK_TRUE(table_segment(g_image, n, 9, i, test::time_at(60.0), &up));
    EncodeResult e = encode(up, static_cast<std::uint16_t>(i), g_b, sizeof g_b);
    CHECK_TRUE(e.ok());
    UNSIGNED_LONGS_EQUAL(16 + 8 + up.length + 2, e.size);
    CHECK(parse_packet(g_b, e.size, &g_p) == DecodeStatus::Accepted);  // the flight's checks
    CHECK(g_p.apid == Apid::TableUpload);
    UNSIGNED_LONGS_EQUAL(up.length, g_p.body.table_upload.length);
    MEMCMP_EQUAL(up.data.data(), g_p.body.table_upload.data.data(), up.length);

    TmTable down;
    CHECK_TRUE(table_segment(g_image, n, 10, i, test::time_at(60.0), &down));
    e = encode(down, static_cast<std::uint16_t>(i), g_b, sizeof g_b);
    CHECK_TRUE(e.ok());
    CHECK(parse_packet(g_b, e.size, &g_p) == DecodeStatus::UnknownApid);  // not on the uplink
    CHECK(parse_packet(g_b, e.size, &g_p, kGroundChecks) == DecodeStatus::Accepted);
    UNSIGNED_LONGS_EQUAL(10, g_p.body.tm_table.transaction);
    MEMCMP_EQUAL(down.data.data(), g_p.body.tm_table.data.data(), down.length);
  }
}

TEST(TablePackets, ASegmentThatDisagreesWithItselfOrItsPacketIsRefused) {
  const std::size_t n = make_image();
  TableUpload up;
  CHECK_TRUE(table_segment(g_image, n, 9, 0, test::time_at(60.0), &up));
  const EncodeResult e = encode(up, 0, g_b, sizeof g_b);
  CHECK_TRUE(e.ok());
  // The segment length field (user data offset 6) one short of the bytes sent.
  g_b[16 + 7] = static_cast<std::uint8_t>(g_b[16 + 7] - 1U);
  reseal(e.size);
  CHECK(parse_packet(g_b, e.size, &g_p) == DecodeStatus::BadLength);
  // A count that does not match the image length (offset 3).
  (void)encode(up, 0, g_b, sizeof g_b);
  g_b[16 + 3] = 2;
  reseal(e.size);
  CHECK(parse_packet(g_b, e.size, &g_p) == DecodeStatus::ValueOutOfRange);
  // DUMP_TABLE takes no argument.
  Telecommand tc;
  tc.time = test::time_at(60.0);
  tc.opcode = Opcode::DumpTable;
  EncodeResult t = encode(tc, 0, g_b, sizeof g_b);
  CHECK(parse_packet(g_b, t.size, &g_p) == DecodeStatus::Accepted);
  tc.arg = 1;
  t = encode(tc, 0, g_b, sizeof g_b);
  CHECK(parse_packet(g_b, t.size, &g_p) == DecodeStatus::ValueOutOfRange);
}

TEST(TablePackets, TheGroundToolsWriteTheUploadAndReadTheDump) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("gpsatt_table_packets_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::size_t n = make_image();
  {
    std::ofstream f(dir / "in.bin", std::ios::binary);
    f.write(reinterpret_cast<const char*>(g_image), static_cast<std::streamsize>(n));
  }
  gpsatt::tm::GroundPacketOptions o;
  o.out = (dir / "upload.bin").string();
  std::string error;
  LONGS_EQUAL(0, gpsatt::tm::write_table_upload((dir / "in.bin").string(), o, &error));
  // The upload's packets, turned into TM_TABLE (the APID and type bits), as
  // the flight's dump would carry them: gpsatt-tm writes the same image.
  std::ifstream in(o.out, std::ios::binary);
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                  std::istreambuf_iterator<char>());
  std::vector<std::uint8_t> tm;
  std::size_t at = 0;
  int packets = 0;
  while (at < bytes.size()) {
    const std::size_t len = 7U + (static_cast<std::size_t>(bytes[at + 4]) << 8U) + bytes[at + 5];
    CHECK(parse_packet(bytes.data() + at, len, &g_p) == DecodeStatus::Accepted);
    TmTable seg;
    static_cast<TableSegment&>(seg) = g_p.body.table_upload;
    const EncodeResult e = encode(seg, static_cast<std::uint16_t>(packets), g_b, sizeof g_b);
    tm.insert(tm.end(), g_b, g_b + e.size);
    at += len;
    ++packets;
  }
  LONGS_EQUAL(4, packets);
  {
    std::ofstream f(dir / "tm.bin", std::ios::binary);
    f.write(reinterpret_cast<const char*>(tm.data()), static_cast<std::streamsize>(tm.size()));
  }
  gpsatt::tm::TmOptions opt;
  opt.input = (dir / "tm.bin").string();
  opt.out_dir = (dir / "dec").string();
  gpsatt::tm::TmSummary summary;
  std::ostringstream report;
  LONGS_EQUAL(0, gpsatt::tm::decode_telemetry_file(opt, report, &summary, &error));
  std::ifstream back(dir / "dec" / "table.bin", std::ios::binary);
  std::vector<std::uint8_t> image((std::istreambuf_iterator<char>(back)),
                                  std::istreambuf_iterator<char>());
  UNSIGNED_LONGS_EQUAL(n, image.size());
  MEMCMP_EQUAL(g_image, image.data(), n);
  // A bad image is not sent.
  g_image[100] ^= 0x01;
  {
    std::ofstream f(dir / "bad.bin", std::ios::binary);
    f.write(reinterpret_cast<const char*>(g_image), static_cast<std::streamsize>(n));
  }
  LONGS_EQUAL(2, gpsatt::tm::write_table_upload((dir / "bad.bin").string(), o, &error));
  CHECK(error.find("bad-crc") != std::string::npos);
  std::filesystem::remove_all(dir);
}
