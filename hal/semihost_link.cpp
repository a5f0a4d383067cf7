#include "hal/semihost_link.hpp"

namespace gpsatt::hal {

HalStatus SemihostFileLink::open(SemihostOps* ops, const char* path, Access access) {
  if (ops == nullptr || path == nullptr || is_open()) {
    return HalStatus::InvalidArgument;
  }
  std::size_t len = 0;
  while (len <= kMaxPath && path[len] != '\0') {  // bounded by kMaxPath
    ++len;
  }
  if (len == 0 || len > kMaxPath) {
    return HalStatus::InvalidArgument;
  }
  const std::int32_t mode =
      (access == Access::Read) ? kSemihostModeReadBinary : kSemihostModeWriteBinary;
  const std::int32_t h = ops->open(path, len, mode);
  if (h < 0) {
    return HalStatus::IoError;
  }
  ops_ = ops;
  handle_ = h;
  access_ = access;
  eof_ = false;
  return HalStatus::Ok;
}

HalStatus SemihostFileLink::close() {
  if (!is_open()) {
    return HalStatus::NotReady;
  }
  const std::int32_t rc = ops_->close(handle_);
  handle_ = -1;
  return rc == 0 ? HalStatus::Ok : HalStatus::IoError;
}

IoResult SemihostFileLink::read(std::uint8_t* buf, std::size_t cap) {
  if (!is_open() || access_ != Access::Read || buf == nullptr) {
    return IoResult{HalStatus::NotReady, 0};
  }
  if (eof_) {
    return IoResult{HalStatus::EndOfStream, 0};
  }
  if (cap == 0) {
    return IoResult{HalStatus::Ok, 0};
  }
  const std::int32_t not_read = ops_->read(handle_, buf, cap);
  if (not_read < 0 || static_cast<std::size_t>(not_read) > cap) {
    return IoResult{HalStatus::IoError, 0};
  }
  const std::size_t got = cap - static_cast<std::size_t>(not_read);
  if (got == 0) {
    eof_ = true;
    return IoResult{HalStatus::EndOfStream, 0};
  }
  return IoResult{HalStatus::Ok, got};
}

IoResult SemihostFileLink::write(const std::uint8_t* buf, std::size_t n) {
  if (!is_open() || access_ != Access::Write || (buf == nullptr && n != 0)) {
    return IoResult{HalStatus::NotReady, 0};
  }
  if (n == 0) {
    return IoResult{HalStatus::Ok, 0};
  }
  const std::int32_t not_written = ops_->write(handle_, buf, n);
  if (not_written != 0) {
    return IoResult{HalStatus::IoError, 0};
  }
  return IoResult{HalStatus::Ok, n};
}

}  // namespace gpsatt::hal
