// Non-volatile storage behind the HAL (docs/faults.md, "Non-volatile store").
//
// A device (NvDevice: a file on the host, a linker-placed memory region on
// the targets) holds a fixed table of records; each record has two slots
// and every commit writes the slot that does not hold the newest valid copy:
// the payload first, the header last. A reset during a commit therefore
// leaves the previous copy valid (the torn slot fails its CRC).
//
// Slot header (32 bytes, big-endian):
//   0  u32 magic 0x47535631 ("GSV1")     16 u32 payload length
//   4  u16 store format version (1)      20 u32 CRC-32 of the payload
//   6  u16 record id                     24 u32 layout CRC (the record table)
//   8  u32 payload version (the owner's) 28 u32 CRC-32 of bytes 0..27
//  12  u32 sequence number (+1 a commit, serial arithmetic)
// A slot whose 32 header bytes are all 0x00 or all 0xFF is empty (never
// written); anything else that fails a check is corrupt; a sound slot of
// another layout, record or payload version is foreign. Neither is ever
// used, and open() says which (for the owner's event).
//
// Flight code: no heap, bounded loops (payload passes in kScratch chunks).
#pragma once

#include "hal/enum_names.hpp"

#include <cstddef>
#include <cstdint>

namespace gpsatt::hal {

enum class [[nodiscard]] NvStatus : std::uint8_t{
    Ok = 0,
    Empty,          // no copy was ever written
    Corrupt,        // no valid copy: bad magic, header or payload CRC, length
    Foreign,        // a sound copy of another layout, record or payload version
    TooLarge,       // commit beyond the record's capacity
    DeviceError,    // the device refused a read or write
    NotConfigured,  // no device, or the layout does not fit it
    BadRecord,      // record index out of range / no commit in progress / a commit open
};
inline constexpr const char* kNvStatusNames[] = {
    "ok",        "empty",        "corrupt",        "foreign",
    "too-large", "device-error", "not-configured", "bad-record"};
static_assert(hal::names_cover<NvStatus::BadRecord>(kNvStatusNames),
              "kNvStatusNames: one name a value, in value order");

const char* nv_status_name(NvStatus s);

// Byte-addressed non-volatile memory. Non-virtual protected destructor:
// devices are static objects (flight) or owned by their concrete type (host).
class NvDevice {
 public:
  virtual std::size_t size() const = 0;
  virtual NvStatus read(std::size_t offset, std::uint8_t* buf, std::size_t n) = 0;
  virtual NvStatus write(std::size_t offset, const std::uint8_t* buf, std::size_t n) = 0;
  // Everything written so far is durable (a file: fsync; memory: nothing).
  virtual NvStatus sync() = 0;

 protected:
  NvDevice() = default;
  NvDevice(const NvDevice&) = default;
  NvDevice& operator=(const NvDevice&) = default;
  ~NvDevice() = default;
};

// A region of memory (the target's linker-placed .nvstore, or a test buffer).
class MemoryNvDevice final : public NvDevice {
 public:
  MemoryNvDevice(std::uint8_t* base, std::size_t size) : base_(base), size_(size) {}
  std::size_t size() const override { return size_; }
  NvStatus read(std::size_t offset, std::uint8_t* buf, std::size_t n) override;
  NvStatus write(std::size_t offset, const std::uint8_t* buf, std::size_t n) override;
  NvStatus sync() override { return NvStatus::Ok; }

 private:
  std::uint8_t* base_;
  std::size_t size_;
};

struct NvRecordSpec {
  std::uint16_t id = 0;        // distinct within the table
  std::uint32_t version = 0;   // the payload's format version (the owner's)
  std::uint32_t capacity = 0;  // largest payload, bytes
};

// What open() found (both slots), for the owner's report.
struct NvOpenInfo {
  NvStatus status = NvStatus::Empty;  // Ok: a valid copy is open
  std::uint32_t length = 0;           // its payload length
  std::uint32_t sequence = 0;         // its sequence number
  std::uint8_t slot = 0;              // 0 or 1
  NvStatus slot_status[2] = {NvStatus::Empty, NvStatus::Empty};
};

class NvStore {
 public:
  static constexpr std::size_t kMaxRecords = 8;
  static constexpr std::size_t kHeaderBytes = 32;
  static constexpr std::uint32_t kMagic = 0x47535631U;  // "GSV1"
  static constexpr std::uint16_t kFormatVersion = 1;
  static constexpr std::size_t kScratch = 256;  // CRC passes read this much at a time

  // Bytes a layout needs: per record two slots of header + capacity, each
  // rounded up to 8 bytes.
  static std::size_t required_bytes(const NvRecordSpec* specs, std::size_t n);
  static std::size_t slot_bytes(const NvRecordSpec& spec);

  // NotConfigured when the table is empty, too long, has a duplicate id or a
  // zero capacity, or does not fit the device.
  NvStatus configure(NvDevice* device, const NvRecordSpec* specs, std::size_t n);

  // Validates both slots of `record` and opens the newest valid copy for
  // read(). Ok, or why there is none (Empty, Corrupt, Foreign, DeviceError).
  NvStatus open(std::size_t record, NvOpenInfo* info);
  // Reads from the copy open() found (offset + n within its length).
  NvStatus read(std::size_t record, std::size_t offset, std::uint8_t* buf, std::size_t n);

  // A commit: begin(), append() the payload in any pieces, commit() writes
  // the header. Only one commit at a time. abort() leaves the slot torn
  // (invalid), exactly like a reset would.
  NvStatus begin(std::size_t record);
  NvStatus append(const std::uint8_t* data, std::size_t n);
  NvStatus commit();
  void abort();

  // One-piece forms.
  NvStatus save(std::size_t record, const std::uint8_t* data, std::size_t n);
  NvStatus load(std::size_t record, std::uint8_t* buf, std::size_t cap, NvOpenInfo* info);

  std::size_t record_count() const { return n_; }
  std::uint32_t layout_crc() const { return layout_crc_; }

 private:
  struct Slot {
    NvStatus status = NvStatus::Empty;
    std::uint32_t sequence = 0;
    std::uint32_t length = 0;
    std::uint32_t payload_crc = 0;
  };
  std::size_t slot_offset(std::size_t record, std::size_t slot) const;
  Slot check_slot(std::size_t record, std::size_t slot);
  Slot check_header(std::size_t record, const std::uint8_t* h) const;
  NvStatus payload_crc(std::size_t offset, std::uint32_t length, std::uint32_t* crc);

  NvDevice* device_ = nullptr;
  NvRecordSpec specs_[kMaxRecords] = {};
  std::size_t offsets_[kMaxRecords] = {};
  std::size_t n_ = 0;
  std::uint32_t layout_crc_ = 0;
  // The copy open() found, per record: slot + 1 (0: none), its length.
  std::uint8_t open_slot_[kMaxRecords] = {};
  std::uint32_t open_length_[kMaxRecords] = {};
  // The newest valid copy as this store last saw it (open() or commit()):
  // slot + 1 (0: none valid), sequence; known_ false until then.
  bool known_[kMaxRecords] = {};
  std::uint8_t newest_slot_[kMaxRecords] = {};
  std::uint32_t newest_sequence_[kMaxRecords] = {};
  // The commit in progress.
  bool committing_ = false;
  std::size_t c_record_ = 0;
  std::size_t c_slot_ = 0;
  std::uint32_t c_sequence_ = 0;
  std::uint32_t c_length_ = 0;
  std::uint32_t c_crc_ = 0;
};

}  // namespace gpsatt::hal
