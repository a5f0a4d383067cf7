#include "hal/table_image.hpp"

#include "hal/bytes.hpp"
#include "hal/crc32.hpp"

#include <cmath>

namespace gpsatt::hal {

namespace {

// Finite by bit pattern (no comparison of a NaN, no floating-point exception).
bool finite_bits(std::uint64_t bits) {
  return ((bits >> 52U) & 0x7FFU) != 0x7FFU;
}

}  // namespace

const char* table_status_name(TableStatus s) {
  return hal::enum_name(kTableStatusNames, s);
}

std::size_t encode_table(const TableImage& t, std::uint8_t* out, std::size_t cap) {
  if (t.hidden < kMinHiddenUnits || t.hidden > kMaxHiddenUnits || out == nullptr ||
      cap < t.image_bytes()) {
    return 0;
  }
  const std::size_t p = t.parameter_count();
  detail::Writer w{out, 0};
  w.u32(kTableMagic);
  w.u16(kTableFormatVersion);
  w.u8(t.hidden);
  w.u8(static_cast<std::uint8_t>(t.source));
  w.u16(static_cast<std::uint16_t>(p));
  w.u16(0);
  w.u32(t.samples);
  w.f64(t.loss);
  w.f64(t.validation_loss);
  w.u16(t.lm_iterations);
  w.u16(t.outer_iterations);
  w.u32(0);
  for (std::size_t i = 0; i < p; ++i) {  // bounded by kMaxTableParameters
    w.f64(t.params[i]);
  }
  w.u32(crc32(out, w.pos));
  return w.pos;
}

TableStatus parse_table(const std::uint8_t* in, std::size_t n, TableImage* out) {
  if (in == nullptr || n < kTableHeaderBytes + 4U || n > kMaxTableImageBytes) {
    return TableStatus::BadLength;
  }
  detail::Reader r{in, 0};
  if (r.u32() != kTableMagic) {
    return TableStatus::BadMagic;
  }
  if (r.u16() != kTableFormatVersion) {
    return TableStatus::BadVersion;
  }
  detail::Reader c{in, n - 4U};
  if (c.u32() != crc32(in, n - 4U)) {
    return TableStatus::BadCrc;
  }
  const std::uint8_t hidden = r.u8();
  const std::uint8_t source = r.u8();
  const std::uint16_t count = r.u16();
  const std::uint16_t reserved0 = r.u16();
  (void)r.u32();  // samples
  const std::uint64_t loss_bits = r.u64();
  const std::uint64_t val_bits = r.u64();
  (void)r.u32();  // LM and outer iterations
  const std::uint32_t reserved1 = r.u32();
  if (hidden < kMinHiddenUnits || hidden > kMaxHiddenUnits) {
    return TableStatus::BadHiddenCount;
  }
  const std::size_t p = 5U * hidden + 2U;
  if (count != p || n != kTableHeaderBytes + 8U * p + 4U) {
    return TableStatus::BadParameterCount;
  }
  if (reserved0 != 0U || reserved1 != 0U ||
      source > static_cast<std::uint8_t>(TableSource::Ground) || !finite_bits(loss_bits) ||
      !finite_bits(val_bits)) {
    return TableStatus::BadField;
  }
  detail::Reader lr{in, 16};
  const double loss = lr.f64();
  const double validation_loss = lr.f64();
  if (loss < 0.0 || validation_loss < 0.0) {
    return TableStatus::BadField;
  }
  // Every parameter checked before anything is written (no local image: it
  // would be a 3 KiB stack frame).
  for (std::size_t i = 0; i < p; ++i) {  // p <= kMaxTableParameters (hidden checked above)
    const std::size_t at = r.pos;
    if (!finite_bits(r.u64())) {
      return TableStatus::NotFinite;
    }
    detail::Reader v{in, at};
    if (std::fabs(v.f64()) > kMaxTableParameter) {
      return TableStatus::NotFinite;
    }
  }
  if (out == nullptr) {
    return TableStatus::Ok;
  }
  detail::Reader w{in, 6};
  out->hidden = w.u8();
  out->source = static_cast<TableSource>(w.u8());
  w.pos = 12;
  out->samples = w.u32();
  out->loss = w.f64();
  out->validation_loss = w.f64();
  out->lm_iterations = w.u16();
  out->outer_iterations = w.u16();
  w.pos = kTableHeaderBytes;
  for (std::size_t i = 0; i < kMaxTableParameters; ++i) {
    out->params[i] = i < p ? w.f64() : 0.0;
  }
  return TableStatus::Ok;
}

}  // namespace gpsatt::hal
