// The ground's packets for the flight module's calibration table
// (docs/faults.md, "The table telecommands"), as files of encoded packets:
// gpsatt-tm --table-upload IMAGE --out FILE writes the TABLE_UPLOAD
// segments of a table image (table.bin as gpsatt-tm decodes it from
// TM_TABLE), gpsatt-tm --dump-table --out FILE one TELECOMMAND DUMP_TABLE.
// gpsatt-fsw --ground-first FILE feeds such a file to the module before its
// link. Host code.
#pragma once

#include <cstdint>
#include <string>

namespace gpsatt::tm {

struct GroundPacketOptions {
  std::string out;                // the packet file written
  std::uint16_t week = 1134;      // the packets' time tag
  std::uint64_t tow_ns = 0;
  std::uint16_t transaction = 1;  // TABLE_UPLOAD transaction id
};

// The image is checked first (hal::parse_table): a bad one is not sent.
// 0 on success; 2 and *error (one line) otherwise.
int write_table_upload(const std::string& image_path, const GroundPacketOptions& o,
                       std::string* error);
int write_dump_table(const GroundPacketOptions& o, std::string* error);

}  // namespace gpsatt::tm
