// Host link drivers selected by a spec string (host code only: heap and
// std::string allowed here, never linked into a flight image).
//
//   file:PATH             read an existing file / create (truncate) one for writing
//   fd:N                  an already open file descriptor (N >= 0), e.g. a pipe end
//   pty:PATH              listen: create a pseudo-terminal, link its slave name at PATH
//                         connect: open PATH (the slave), retried until the timeout
//   unix:PATH             listen: bind a stream socket at PATH; connect: connect to it
//   tcp:127.0.0.1:PORT    loopback only; listen may use port 0 (see Listener::spec())
//
// By the project's convention the flight side (gpsatt-fsw) listens and the
// simulator connects; files and fds need no listener.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "hal/link.hpp"

namespace gpsatt::hal::host {

enum class Access : std::uint8_t { Read, Write, ReadWrite };

struct LinkOptions {
  int read_timeout_ms = 200;       // read() waits at most this for the first byte
  int connect_timeout_ms = 10000;  // connect / accept retry bound
};

class HostLink : public Link {
 public:
  virtual ~HostLink();
  HostLink(const HostLink&) = delete;
  HostLink& operator=(const HostLink&) = delete;
  int fd() const { return fd_; }

  IoResult read(std::uint8_t* buf, std::size_t cap) override;
  IoResult write(const std::uint8_t* buf, std::size_t n) override;

  // Builds a link around fd (own = close it in the destructor).
  HostLink(int fd, bool own, const LinkOptions& options);

 private:
  int fd_;
  bool own_;
  bool is_socket_ = false;  // send() with MSG_NOSIGNAL: a closed peer is a status, not SIGPIPE
  LinkOptions options_;
};

struct OpenResult {
  std::unique_ptr<HostLink> link;  // null on error
  std::string error;               // one line, names the spec
};

// file, fd, and the connecting side of pty, unix, tcp.
OpenResult open_link(const std::string& spec, Access access, const LinkOptions& options = {});

class Listener {
 public:
  virtual ~Listener();
  // Waits at most options.connect_timeout_ms for the peer.
  virtual OpenResult accept() = 0;
  // The spec a peer connects with (tcp port 0 replaced by the real port).
  virtual std::string spec() const = 0;
};

struct ListenResult {
  std::unique_ptr<Listener> listener;
  std::string error;
};

// pty, unix, tcp.
ListenResult listen_link(const std::string& spec, const LinkOptions& options = {});

// Writes all n bytes (loops over partial writes, bounded); false on error.
bool write_all(Link& link, const std::uint8_t* buf, std::size_t n);

}  // namespace gpsatt::hal::host
