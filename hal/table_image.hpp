// The calibration table image (docs/faults.md, "Calibration table"): the
// network in force with its hidden count and training figures, as bytes.
// One format for the non-volatile store, the upload (TABLE_UPLOAD) and the
// download (TM_TABLE). Flight code.
//
// Big-endian:
//   0   u32 magic 0x47435431 ("GCT1")      16  f64 training loss (finite, >= 0)
//   4   u16 format version (1)             24  f64 validation loss (finite, >= 0)
//   6   u8  hidden units H, 1..80          32  u16 LM iterations
//   7   u8  source: 0 known-attitude, 1     34  u16 outer iterations
//           unknown-attitude calibration,  36  u32 reserved, 0
//           2 ground (uploaded)            40  P x f64 parameters (fsw/calib/mlp.hpp
//   8   u16 parameter count P = 5 H + 2        layout), finite, |p| <= 1e6
//  10   u16 reserved, 0                    40+8P u32 CRC-32 of bytes 0 .. 39+8P
//  12   u32 training samples
// The image is exactly 44 + 8 P bytes (at most 3260).
#pragma once

#include "hal/enum_names.hpp"

#include <array>
#include <cstddef>
#include <cstdint>

#include "hal/packets.hpp"

namespace gpsatt::hal {

constexpr std::uint32_t kTableMagic = 0x47435431U;  // "GCT1"
constexpr std::uint16_t kTableFormatVersion = 1;
constexpr std::size_t kTableHeaderBytes = 40;
constexpr std::size_t kMaxTableParameters = 5U * kMaxHiddenUnits + 2U;  // 402
constexpr std::size_t kMaxTableImageBytes = kTableHeaderBytes + 8U * kMaxTableParameters + 4U;
constexpr double kMaxTableParameter = 1.0e6;  // beyond it: corruption, not a network

enum class TableSource : std::uint8_t { KnownAttitude = 0, UnknownAttitude = 1, Ground = 2 };

struct TableImage {
  std::uint8_t hidden = 0;
  TableSource source = TableSource::Ground;
  std::uint32_t samples = 0;
  double loss = 0.0;
  double validation_loss = 0.0;
  std::uint16_t lm_iterations = 0;
  std::uint16_t outer_iterations = 0;
  std::array<double, kMaxTableParameters> params{};  // the first 5 H + 2 used

  constexpr std::size_t parameter_count() const { return 5U * hidden + 2U; }
  constexpr std::size_t image_bytes() const {
    return kTableHeaderBytes + 8U * parameter_count() + 4U;
  }
};

// Why an image was refused, in the order the checks run.
enum class [[nodiscard]] TableStatus : std::uint8_t{
    Ok = 0,
    BadLength,          // shorter than the header and CRC, or longer than the largest image
    BadMagic,           // not a table image
    BadVersion,         // another format version
    BadCrc,             // the CRC-32 does not match
    BadHiddenCount,     // hidden units outside 1..80
    BadParameterCount,  // parameter count not 5 H + 2, or the length not 44 + 8 P
    BadField,   // a reserved field not zero, an unknown source, a loss negative or not finite
    NotFinite,  // a parameter not finite or beyond 1e6
};
inline constexpr const char* kTableStatusNames[] = {
    "ok",        "bad-length",       "bad-magic",           "bad-version",
    "bad-crc",   "bad-hidden-count", "bad-parameter-count", "bad-field",
    "not-finite"};
static_assert(hal::names_cover<TableStatus::NotFinite>(kTableStatusNames),
              "kTableStatusNames: one name a value, in value order");

const char* table_status_name(TableStatus s);

// Writes the image (image_bytes() of them); 0 when cap is too small or the
// table cannot be framed (hidden outside 1..80).
std::size_t encode_table(const TableImage& t, std::uint8_t* out, std::size_t cap);

// Checks and parses an image of exactly n bytes; *out is written only when Ok.
TableStatus parse_table(const std::uint8_t* in, std::size_t n, TableImage* out);

}  // namespace gpsatt::hal
