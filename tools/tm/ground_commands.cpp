#include "tools/tm/ground_commands.hpp"

#include <array>
#include <fstream>
#include <iterator>
#include <vector>

#include "hal/codec.hpp"
#include "hal/table_image.hpp"
#include "hal/table_transfer.hpp"

namespace gpsatt::tm {

namespace {

bool write_file(const std::string& path, const std::vector<std::uint8_t>& bytes,
                std::string* error) {
  std::ofstream f(path, std::ios::binary);
  f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  f.close();
  if (!f) {
    *error = "cannot write " + path;
    return false;
  }
  return true;
}

}  // namespace

int write_table_upload(const std::string& image_path, const GroundPacketOptions& o,
                       std::string* error) {
  std::ifstream in(image_path, std::ios::binary);
  if (!in) {
    *error = "cannot read the table image " + image_path;
    return 2;
  }
  const std::vector<std::uint8_t> image((std::istreambuf_iterator<char>(in)),
                                        std::istreambuf_iterator<char>());
  static hal::TableImage parsed;  // large: not on the stack
  const hal::TableStatus st = image.size() <= hal::kMaxTableImageBytes
                                  ? hal::parse_table(image.data(), image.size(), &parsed)
                                  : hal::TableStatus::BadLength;
  if (st != hal::TableStatus::Ok) {
    *error = image_path + ": not a table image the flight module accepts (" +
             hal::table_status_name(st) + ")";
    return 2;
  }
  std::vector<std::uint8_t> out;
  const hal::GpsTime t{o.week, o.tow_ns};
  for (std::size_t i = 0; i < hal::table_segment_count(image.size()); ++i) {
    hal::TableUpload seg;
    if (!hal::table_segment(image.data(), image.size(), o.transaction, i, t, &seg)) {
      *error = "cannot cut segment " + std::to_string(i);
      return 2;
    }
    std::array<std::uint8_t, hal::kMaxPacketBytes> b{};
    const hal::EncodeResult r =
        hal::encode(seg, static_cast<std::uint16_t>(i), b.data(), b.size());
    if (!r.ok()) {
      *error = "cannot encode segment " + std::to_string(i) + " (time tag out of range?)";
      return 2;
    }
    out.insert(out.end(), b.begin(), b.begin() + static_cast<std::ptrdiff_t>(r.size));
  }
  return write_file(o.out, out, error) ? 0 : 2;
}

int write_dump_table(const GroundPacketOptions& o, std::string* error) {
  hal::Telecommand tc;
  tc.time = hal::GpsTime{o.week, o.tow_ns};
  tc.opcode = hal::Opcode::DumpTable;
  std::array<std::uint8_t, hal::kMaxPacketBytes> b{};
  const hal::EncodeResult r = hal::encode(tc, 0, b.data(), b.size());
  if (!r.ok()) {
    *error = "cannot encode DUMP_TABLE (time tag out of range?)";
    return 2;
  }
  return write_file(o.out, std::vector<std::uint8_t>(b.begin(), b.begin() + static_cast<std::ptrdiff_t>(r.size)), error)
             ? 0
             : 2;
}

}  // namespace gpsatt::tm
