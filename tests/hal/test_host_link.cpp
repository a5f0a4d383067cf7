// Host link drivers. Every wait is bounded by a short timeout, so a broken
// driver fails a test instead of hanging it.
#include <fcntl.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#include "hal/host/host_link.hpp"

#include "CppUTest/TestHarness.h"

using namespace gpsatt::hal;
using namespace gpsatt::hal::host;

namespace {

LinkOptions quick() {
  LinkOptions o;
  o.read_timeout_ms = 20;
  o.connect_timeout_ms = 2000;
  return o;
}

std::string temp_path(const char* name) {
  return "/tmp/gpsatt_hal_test_" + std::to_string(getpid()) + "_" + name;
}

// Reads until n bytes arrived or the link ends / a bound of attempts passes.
std::size_t read_n(Link& link, std::uint8_t* buf, std::size_t n) {
  std::size_t got = 0;
  for (int i = 0; i < 200 && got < n; ++i) {
    const IoResult r = link.read(buf + got, n - got);
    if (!r.ok()) {
      break;
    }
    got += r.bytes;
  }
  return got;
}

const std::uint8_t kMsg[] = {0x08, 0x10, 0xC0, 0x00, 0x00, 0x0D,
                             0xFF, 0x00, 0x7F, 0x80, 0x0A, 0x0D};

// Sends kMsg from a to b and checks it arrives intact.
void check_carries(Link& a, Link& b) {
  CHECK_TRUE(write_all(a, kMsg, sizeof(kMsg)));
  std::uint8_t buf[sizeof(kMsg)] = {};
  UNSIGNED_LONGS_EQUAL(sizeof(kMsg), read_n(b, buf, sizeof(buf)));
  MEMCMP_EQUAL(kMsg, buf, sizeof(kMsg));
}

}  // namespace

TEST_GROUP(HostLink){};

TEST(HostLink, FileRecordsAndReplaysBytes) {
  const std::string path = temp_path("file.bin");
  {
    OpenResult w = open_link("file:" + path, Access::Write, quick());
    CHECK_TRUE(w.link != nullptr);
    CHECK_TRUE(write_all(*w.link, kMsg, sizeof(kMsg)));
  }
  OpenResult r = open_link("file:" + path, Access::Read, quick());
  CHECK_TRUE(r.link != nullptr);
  std::uint8_t buf[64] = {};
  const IoResult a = r.link->read(buf, sizeof(buf));
  CHECK_TRUE(a.ok());
  UNSIGNED_LONGS_EQUAL(sizeof(kMsg), a.bytes);
  MEMCMP_EQUAL(kMsg, buf, sizeof(kMsg));
  CHECK(r.link->read(buf, sizeof(buf)).status == HalStatus::EndOfStream);
  (void)std::remove(path.c_str());
}

TEST(HostLink, FdWrapsAPipeAndSeesItsEnd) {
  int p[2];
  LONGS_EQUAL(0, pipe(p));
  OpenResult r = open_link("fd:" + std::to_string(p[0]), Access::Read, quick());
  OpenResult w = open_link("fd:" + std::to_string(p[1]), Access::Write, quick());
  CHECK_TRUE(r.link != nullptr);
  CHECK_TRUE(w.link != nullptr);
  check_carries(*w.link, *r.link);
  std::uint8_t b[4];
  const IoResult idle = r.link->read(b, sizeof(b));  // nothing written: times out empty
  CHECK_TRUE(idle.ok());
  UNSIGNED_LONGS_EQUAL(0, idle.bytes);
  w.link.reset();  // an fd link does not own the descriptor
  close(p[1]);
  CHECK(r.link->read(b, sizeof(b)).status == HalStatus::EndOfStream);
  close(p[0]);
}

TEST(HostLink, PtyCarriesRawBytesBothWays) {
  const std::string path = temp_path("pty");
  ListenResult l = listen_link("pty:" + path, quick());
  CHECK_TRUE(l.listener != nullptr);
  OpenResult c = open_link("pty:" + path, Access::ReadWrite, quick());
  CHECK_TRUE(c.link != nullptr);
  OpenResult s = l.listener->accept();
  CHECK_TRUE(s.link != nullptr);
  check_carries(*c.link, *s.link);  // CR, LF, 0x7F, 0xFF pass untouched
  check_carries(*s.link, *c.link);
  c.link.reset();  // the peer goes away
  std::uint8_t b[4];
  IoResult r{HalStatus::Ok, 0};
  for (int i = 0; i < 50 && r.ok(); ++i) {
    r = s.link->read(b, sizeof(b));
  }
  CHECK(r.status == HalStatus::EndOfStream);
}

TEST(HostLink, UnixSocketConnectsAndCarriesBytes) {
  const std::string path = temp_path("sock");
  ListenResult l = listen_link("unix:" + path, quick());
  CHECK_TRUE(l.listener != nullptr);
  OpenResult c = open_link("unix:" + path, Access::ReadWrite, quick());
  CHECK_TRUE(c.link != nullptr);
  OpenResult s = l.listener->accept();
  CHECK_TRUE(s.link != nullptr);
  check_carries(*c.link, *s.link);
  check_carries(*s.link, *c.link);
  c.link.reset();
  std::uint8_t b[4];
  CHECK(s.link->read(b, sizeof(b)).status == HalStatus::EndOfStream);
  // A write to a closed peer is a status, not a SIGPIPE.
  IoResult w{HalStatus::Ok, 0};
  for (int i = 0; i < 10 && w.ok(); ++i) {
    w = s.link->write(kMsg, sizeof(kMsg));
  }
  CHECK_FALSE(w.ok());
}

TEST(HostLink, TcpOnLoopbackConnectsAndCarriesBytes) {
  ListenResult l = listen_link("tcp:127.0.0.1:0", quick());
  CHECK_TRUE(l.listener != nullptr);
  const std::string spec = l.listener->spec();
  CHECK(spec.rfind("tcp:127.0.0.1:", 0) == 0);
  CHECK(spec != "tcp:127.0.0.1:0");
  OpenResult c = open_link(spec, Access::ReadWrite, quick());
  CHECK_TRUE(c.link != nullptr);
  OpenResult s = l.listener->accept();
  CHECK_TRUE(s.link != nullptr);
  check_carries(*c.link, *s.link);
  check_carries(*s.link, *c.link);
}

TEST(HostLink, AcceptGivesUpWhenNoPeerComes) {
  LinkOptions o = quick();
  o.connect_timeout_ms = 30;
  ListenResult l = listen_link("tcp:127.0.0.1:0", o);
  CHECK_TRUE(l.listener != nullptr);
  OpenResult s = l.listener->accept();
  CHECK_TRUE(s.link == nullptr);
  CHECK(s.error.find("no peer") != std::string::npos);
}

TEST(HostLink, ConnectGivesUpWhenNobodyListens) {
  LinkOptions o = quick();
  o.connect_timeout_ms = 30;
  OpenResult c = open_link("unix:" + temp_path("nobody"), Access::ReadWrite, o);
  CHECK_TRUE(c.link == nullptr);
  CHECK(c.error.find("connect") != std::string::npos);
}

TEST(HostLink, RefusesEveryBadSpecWithOneClearLine) {
  const char* bad[] = {"",
                       "bogus",
                       "serial:/dev/ttyS0",
                       "file:",
                       "fd:",
                       "fd:-1",
                       "fd:abc",
                       "fd:99999",
                       "tcp:10.0.0.1:80",
                       "tcp:localhost:80",
                       "tcp:127.0.0.1:0",
                       "tcp:127.0.0.1:70000",
                       "tcp:127.0.0.1:",
                       "unix:",
                       "file:/nonexistent/dir/x"};
  for (const char* spec : bad) {
    OpenResult r = open_link(spec, Access::Read, quick());
    CHECK_TRUE(r.link == nullptr);
    CHECK_FALSE(r.error.empty());
    CHECK(r.error.find('\n') == std::string::npos);
    CHECK(r.error.find(std::string("'") + spec + "'") != std::string::npos);  // names the spec
  }
  ListenResult l = listen_link("file:/tmp/x", quick());
  CHECK_TRUE(l.listener == nullptr);
  l = listen_link("tcp:192.168.1.1:5000", quick());
  CHECK_TRUE(l.listener == nullptr);
  CHECK(l.error.find("loopback") != std::string::npos);
}
