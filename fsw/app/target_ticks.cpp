// The cortex-m7 flight image's tick sources (target_ticks.hpp).
#include "fsw/app/target_ticks.hpp"

namespace gpsatt::app::target {

namespace {

volatile std::uint32_t& reg(std::uintptr_t address) {
  return *reinterpret_cast<volatile std::uint32_t*>(address);
}

std::uint64_t clock_ticks(Clock* c) {
  const std::uint32_t now = reg(c->value_reg);
  c->ticks +=
      c->up ? static_cast<std::uint32_t>(now - c->last) : static_cast<std::uint32_t>(c->last - now);
  c->last = now;
  if (c->logged < c->log.size()) {
    c->log[c->logged] = c->ticks;
  }
  ++c->logged;
  return c->ticks;
}

// Whether the counter moves over a short busy loop; the count starts there.
bool clock_counts(Clock* c) {
  const std::uint32_t a = reg(c->value_reg);
  for (std::uint32_t i = 0; i < 1000U; ++i) {
    __asm__ volatile("nop");
  }
  const std::uint32_t b = reg(c->value_reg);
  c->last = b;
  c->ticks = 0;
  return b != a;
}

// The DWT cycle counter: CYCCNT at the core clock, the mps2-an500's 25 MHz
// SYSCLK (DEMCR.TRCENA, the M7 lock access register unlocked).
constexpr std::uintptr_t kDemcr = 0xE000EDFCU;    // Debug Exception and Monitor Control
constexpr std::uint32_t kDemcrTrcena = 1U << 24;  // enables the DWT and ITM
constexpr std::uintptr_t kDwtCtrl = 0xE0001000U;
constexpr std::uint32_t kDwtCtrlCyccntena = 1U;
constexpr std::uint32_t kDwtCtrlNocyccnt = 1U << 25;  // no cycle counter implemented
constexpr std::uintptr_t kDwtCyccnt = 0xE0001004U;
constexpr std::uintptr_t kDwtLar = 0xE0001FB0U;  // lock access (Cortex-M7)
constexpr std::uint32_t kDwtUnlock = 0xC5ACCE55U;

// Enables CYCCNT and reports whether it counts (QEMU 7.2: its registers read 0).
bool start_cycle_counter(Clock* c) {
  reg(kDemcr) = reg(kDemcr) | kDemcrTrcena;
  reg(kDwtLar) = kDwtUnlock;
  if ((reg(kDwtCtrl) & kDwtCtrlNocyccnt) != 0U) {
    return false;
  }
  reg(kDwtCyccnt) = 0U;
  reg(kDwtCtrl) = reg(kDwtCtrl) | kDwtCtrlCyccntena;
  *c = Clock{};
  c->value_reg = kDwtCyccnt;
  c->up = true;
  return clock_counts(c);
}

// CMSDK APB timer 0 (0x40000000; its PCLK is the 25 MHz SYSCLK on the
// mps2-an500, as QEMU 7.2 models it: `info qtree`): a 32-bit down counter,
// reloaded with 0xFFFFFFFF, so a wrap every 171.8 s. QEMU drives it from its
// virtual clock.
constexpr std::uintptr_t kTimer0Ctrl = 0x40000000U;
constexpr std::uintptr_t kTimer0Value = 0x40000004U;
constexpr std::uintptr_t kTimer0Reload = 0x40000008U;
constexpr std::uint32_t kCtrlEnable = 1U;  // internal clock, no interrupt

bool start_apb_timer(Clock* c) {
  reg(kTimer0Ctrl) = 0U;
  reg(kTimer0Reload) = 0xFFFFFFFFU;
  reg(kTimer0Value) = 0xFFFFFFFFU;
  reg(kTimer0Ctrl) = kCtrlEnable;
  *c = Clock{};
  c->value_reg = kTimer0Value;
  c->up = false;
  return clock_counts(c);
}

}  // namespace

TickKind start_ticks(Clock* c) {
  if (start_cycle_counter(c)) {
    return TickKind::Cycles;
  }
  if (start_apb_timer(c)) {
    return TickKind::ApbTimer;
  }
  *c = Clock{};
  return TickKind::None;
}

std::uint64_t clock_ticks_us(void* context) {
  Clock* c = static_cast<Clock*>(context);
  return clock_ticks(c) / Clock::kTicksPerUs;
}

std::uint64_t million_instructions_ticks(Clock* c) {
  // From a tick edge, found by polling the register (a few instructions a
  // poll): the count then does not depend on the timer's phase against the
  // instructions the boot ran before, which change with the module.
  const std::uint32_t first = reg(c->value_reg);
  for (std::uint32_t i = 0; i < 1000U && reg(c->value_reg) == first; ++i) {  // a tick: 40
  }
  const std::uint64_t t0 = clock_ticks(c);
  std::uint32_t n = 500000U;
  __asm__ volatile(
      "1: subs %0, %0, #1\n"
      "   bne 1b\n"
      : "+r"(n)
      :
      : "cc");
  return clock_ticks(c) - t0;
}

const char* tick_kind_text(TickKind k) {
  switch (k) {
    case TickKind::Cycles:
      return "; ticks: DWT CYCCNT at 25 MHz (task times in us)";
    case TickKind::ApbTimer:
      return "; ticks: CMSDK APB timer 0 at 25 MHz (DWT CYCCNT does not count; task times in us "
             "of QEMU's virtual clock)";
    case TickKind::None:
      break;
  }
  return "; ticks: none (neither DWT CYCCNT nor APB timer 0 counts: timings read 0)";
}

}  // namespace gpsatt::app::target
