#include "hal/nv_store.hpp"

#include "hal/bytes.hpp"
#include "hal/crc32.hpp"

#include <cstring>

namespace gpsatt::hal {

namespace {

constexpr std::size_t align8(std::size_t n) {
  return (n + 7U) & ~static_cast<std::size_t>(7U);
}

// a is newer than b in serial-number arithmetic (32 bits).
constexpr bool newer(std::uint32_t a, std::uint32_t b) {
  return a != b && ((a - b) & 0x80000000U) == 0U;
}

}  // namespace

const char* nv_status_name(NvStatus s) {
  return hal::enum_name(kNvStatusNames, s);
}

NvStatus MemoryNvDevice::read(std::size_t offset, std::uint8_t* buf, std::size_t n) {
  if (offset > size_ || n > size_ - offset) {
    return NvStatus::DeviceError;
  }
  std::memcpy(buf, base_ + offset, n);
  return NvStatus::Ok;
}

NvStatus MemoryNvDevice::write(std::size_t offset, const std::uint8_t* buf, std::size_t n) {
  if (offset > size_ || n > size_ - offset) {
    return NvStatus::DeviceError;
  }
  std::memcpy(base_ + offset, buf, n);
  return NvStatus::Ok;
}

std::size_t NvStore::slot_bytes(const NvRecordSpec& spec) {
  return align8(kHeaderBytes + spec.capacity);
}

std::size_t NvStore::required_bytes(const NvRecordSpec* specs, std::size_t n) {
  std::size_t total = 0;
  for (std::size_t i = 0; i < n && i < kMaxRecords; ++i) {
    total += 2U * slot_bytes(specs[i]);
  }
  return total;
}

NvStatus NvStore::configure(NvDevice* device, const NvRecordSpec* specs, std::size_t n) {
  device_ = nullptr;
  n_ = 0;
  committing_ = false;
  if (device == nullptr || specs == nullptr || n == 0 || n > kMaxRecords) {
    return NvStatus::NotConfigured;
  }
  std::uint32_t crc = kCrc32Start;
  std::size_t offset = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (specs[i].capacity == 0 || specs[i].capacity > 0x7FFFFFFFU) {
      return NvStatus::NotConfigured;
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (specs[j].id == specs[i].id) {
        return NvStatus::NotConfigured;
      }
    }
    std::uint8_t b[10];
    detail::Writer w{b, 0};
    w.u16(specs[i].id);
    w.u32(specs[i].version);
    w.u32(specs[i].capacity);
    crc = crc32_update(crc, b, sizeof b);
    offsets_[i] = offset;
    offset += 2U * slot_bytes(specs[i]);
  }
  if (offset > device->size()) {
    return NvStatus::NotConfigured;
  }
  for (std::size_t i = 0; i < n; ++i) {
    specs_[i] = specs[i];
    open_slot_[i] = 0;
    open_length_[i] = 0;
    known_[i] = false;
    newest_slot_[i] = 0;
    newest_sequence_[i] = 0;
  }
  layout_crc_ = crc32_finish(crc);
  device_ = device;
  n_ = n;
  return NvStatus::Ok;
}

std::size_t NvStore::slot_offset(std::size_t record, std::size_t slot) const {
  return offsets_[record] + slot * slot_bytes(specs_[record]);
}

NvStore::Slot NvStore::check_header(std::size_t record, const std::uint8_t* h) const {
  Slot s;
  bool all_zero = true;
  bool all_ones = true;
  for (std::size_t i = 0; i < kHeaderBytes; ++i) {
    all_zero = all_zero && h[i] == 0x00U;
    all_ones = all_ones && h[i] == 0xFFU;
  }
  if (all_zero || all_ones) {
    s.status = NvStatus::Empty;
    return s;
  }
  detail::Reader r{h, 0};
  const std::uint32_t magic = r.u32();
  const std::uint16_t format = r.u16();
  const std::uint16_t id = r.u16();
  const std::uint32_t version = r.u32();
  s.sequence = r.u32();
  s.length = r.u32();
  s.payload_crc = r.u32();
  const std::uint32_t layout = r.u32();
  const std::uint32_t header_crc = r.u32();
  if (magic != kMagic || header_crc != crc32(h, kHeaderBytes - 4U)) {
    s.status = NvStatus::Corrupt;
    return s;
  }
  if (format != kFormatVersion || id != specs_[record].id || version != specs_[record].version ||
      layout != layout_crc_) {
    s.status = NvStatus::Foreign;
    return s;
  }
  if (s.length > specs_[record].capacity) {
    s.status = NvStatus::Corrupt;  // a sound header cannot claim this: not ours to trust
    return s;
  }
  s.status = NvStatus::Ok;
  return s;
}

NvStatus NvStore::payload_crc(std::size_t offset, std::uint32_t length, std::uint32_t* crc) {
  std::uint8_t chunk[kScratch];
  std::uint32_t c = kCrc32Start;
  std::size_t done = 0;
  // Bounded: length <= capacity, kScratch bytes a pass.
  while (done < length) {
    const std::size_t k = (length - done < kScratch) ? (length - done) : kScratch;
    if (device_->read(offset + done, chunk, k) != NvStatus::Ok) {
      return NvStatus::DeviceError;
    }
    c = crc32_update(c, chunk, k);
    done += k;
  }
  *crc = crc32_finish(c);
  return NvStatus::Ok;
}

NvStore::Slot NvStore::check_slot(std::size_t record, std::size_t slot) {
  std::uint8_t h[kHeaderBytes];
  const std::size_t off = slot_offset(record, slot);
  if (device_->read(off, h, kHeaderBytes) != NvStatus::Ok) {
    Slot s;
    s.status = NvStatus::DeviceError;
    return s;
  }
  Slot s = check_header(record, h);
  if (s.status != NvStatus::Ok) {
    return s;
  }
  std::uint32_t crc = 0;
  if (payload_crc(off + kHeaderBytes, s.length, &crc) != NvStatus::Ok) {
    s.status = NvStatus::DeviceError;
  } else if (crc != s.payload_crc) {
    s.status = NvStatus::Corrupt;
  }
  return s;
}

NvStatus NvStore::open(std::size_t record, NvOpenInfo* info) {
  NvOpenInfo local;
  NvOpenInfo& o = info != nullptr ? *info : local;
  o = NvOpenInfo{};
  if (device_ == nullptr) {
    o.status = NvStatus::NotConfigured;
    return o.status;
  }
  if (record >= n_ || (committing_ && c_record_ == record)) {
    o.status = NvStatus::BadRecord;
    return o.status;
  }
  open_slot_[record] = 0;
  const Slot a = check_slot(record, 0);
  const Slot b = check_slot(record, 1);
  o.slot_status[0] = a.status;
  o.slot_status[1] = b.status;
  const Slot* pick = nullptr;
  std::uint8_t which = 0;
  if (a.status == NvStatus::Ok && (b.status != NvStatus::Ok || !newer(b.sequence, a.sequence))) {
    pick = &a;
    which = 0;
  } else if (b.status == NvStatus::Ok) {
    pick = &b;
    which = 1;
  }
  known_[record] = a.status != NvStatus::DeviceError && b.status != NvStatus::DeviceError;
  if (pick == nullptr) {
    newest_slot_[record] = 0;
    newest_sequence_[record] = 0;
    // The most telling reason: a device error, then foreign, corrupt, empty.
    const NvStatus order[] = {NvStatus::DeviceError, NvStatus::Foreign, NvStatus::Corrupt};
    o.status = NvStatus::Empty;
    for (const NvStatus s : order) {
      if (a.status == s || b.status == s) {
        o.status = s;
        break;
      }
    }
    return o.status;
  }
  newest_slot_[record] = static_cast<std::uint8_t>(which + 1U);
  newest_sequence_[record] = pick->sequence;
  open_slot_[record] = static_cast<std::uint8_t>(which + 1U);
  open_length_[record] = pick->length;
  o.status = NvStatus::Ok;
  o.length = pick->length;
  o.sequence = pick->sequence;
  o.slot = which;
  return o.status;
}

NvStatus NvStore::read(std::size_t record, std::size_t offset, std::uint8_t* buf, std::size_t n) {
  if (device_ == nullptr) {
    return NvStatus::NotConfigured;
  }
  if (record >= n_ || open_slot_[record] == 0 || buf == nullptr) {
    return NvStatus::BadRecord;
  }
  const std::uint32_t len = open_length_[record];
  if (offset > len || n > len - offset) {
    return NvStatus::TooLarge;
  }
  const std::size_t slot = open_slot_[record] - 1U;
  return device_->read(slot_offset(record, slot) + kHeaderBytes + offset, buf, n);
}

NvStatus NvStore::begin(std::size_t record) {
  if (device_ == nullptr) {
    return NvStatus::NotConfigured;
  }
  if (record >= n_ || committing_) {
    return NvStatus::BadRecord;
  }
  if (!known_[record]) {
    NvOpenInfo info;
    (void)open(record, &info);  // only to learn which copy is the newest valid one
    if (!known_[record]) {
      return NvStatus::DeviceError;
    }
  }
  // Write the slot that does not hold the newest valid copy.
  c_slot_ = newest_slot_[record] == 1U ? 1U : 0U;
  c_sequence_ = newest_slot_[record] == 0U ? 1U : newest_sequence_[record] + 1U;
  c_record_ = record;
  c_length_ = 0;
  c_crc_ = kCrc32Start;
  committing_ = true;
  open_slot_[record] = 0;  // read() must not see a slot being written
  // The slot's old header stays until commit(): its payload CRC no longer
  // matches once a byte of the new payload lands, so a torn slot is invalid.
  return NvStatus::Ok;
}

NvStatus NvStore::append(const std::uint8_t* data, std::size_t n) {
  if (!committing_) {
    return NvStatus::BadRecord;
  }
  const std::uint32_t cap = specs_[c_record_].capacity;
  if (n > cap - c_length_) {
    abort();
    return NvStatus::TooLarge;
  }
  if (n == 0) {
    return NvStatus::Ok;
  }
  const std::size_t off = slot_offset(c_record_, c_slot_) + kHeaderBytes + c_length_;
  if (device_->write(off, data, n) != NvStatus::Ok) {
    abort();
    return NvStatus::DeviceError;
  }
  c_crc_ = crc32_update(c_crc_, data, n);
  c_length_ += static_cast<std::uint32_t>(n);
  return NvStatus::Ok;
}

NvStatus NvStore::commit() {
  if (!committing_) {
    return NvStatus::BadRecord;
  }
  committing_ = false;
  std::uint8_t h[kHeaderBytes];
  detail::Writer w{h, 0};
  w.u32(kMagic);
  w.u16(kFormatVersion);
  w.u16(specs_[c_record_].id);
  w.u32(specs_[c_record_].version);
  w.u32(c_sequence_);
  w.u32(c_length_);
  w.u32(crc32_finish(c_crc_));
  w.u32(layout_crc_);
  w.u32(crc32(h, kHeaderBytes - 4U));
  const std::size_t off = slot_offset(c_record_, c_slot_);
  // The payload is durable before the header claims it.
  if (device_->sync() != NvStatus::Ok || device_->write(off, h, kHeaderBytes) != NvStatus::Ok ||
      device_->sync() != NvStatus::Ok) {
    known_[c_record_] = false;  // learn the truth again on the next begin()
    return NvStatus::DeviceError;
  }
  newest_slot_[c_record_] = static_cast<std::uint8_t>(c_slot_ + 1U);
  newest_sequence_[c_record_] = c_sequence_;
  known_[c_record_] = true;
  return NvStatus::Ok;
}

void NvStore::abort() {
  committing_ = false;
}

NvStatus NvStore::save(std::size_t record, const std::uint8_t* data, std::size_t n) {
  NvStatus s = begin(record);
  if (s != NvStatus::Ok) {
    return s;
  }
  s = append(data, n);
  if (s != NvStatus::Ok) {
    return s;
  }
  return commit();
}

NvStatus NvStore::load(std::size_t record, std::uint8_t* buf, std::size_t cap, NvOpenInfo* info) {
  NvOpenInfo local;
  NvOpenInfo& o = info != nullptr ? *info : local;
  const NvStatus s = open(record, &o);
  if (s != NvStatus::Ok) {
    return s;
  }
  if (o.length > cap) {
    return NvStatus::TooLarge;
  }
  return read(record, 0, buf, o.length);
}

}  // namespace gpsatt::hal
