/* Start-up code of the gpsatt Cortex-M7 images (mps2-an500 under QEMU).
 *
 * Vector table, reset handler and fault handlers; the program's exit code
 * leaves QEMU through Arm semihosting. The reset handler copies .data, zeroes
 * .bss, enables the FPU (the code is built for the hard-float ABI: the first
 * floating-point instruction would fault otherwise), opens the semihosting
 * console, runs the static constructors, then calls main() with the command
 * line QEMU passes (-semihosting-config ...,arg=...) and exits with its code.
 * A fault prints its name and exits with code 128 + the exception number, so
 * a crashed test fails instead of hanging. */
#include <stdint.h>
#include <stdlib.h>

extern uint32_t __data_load[];
extern uint32_t __data_start[];
extern uint32_t __data_end[];
extern uint32_t __bss_start[];
extern uint32_t __bss_end[];
extern uint32_t __stack_top[];
extern void (*__preinit_array_start[])(void);
extern void (*__preinit_array_end[])(void);
extern void (*__init_array_start[])(void);
extern void (*__init_array_end[])(void);

extern int main(int argc, char** argv);
extern void initialise_monitor_handles(void);

/* The C++ runtime registers static destructors against this handle; the
 * image is one module (crtbegin.o, which would define it, is not linked). */
void* __dso_handle = 0;

void gpsatt_reset_handler(void);
void gpsatt_fault_handler(void);
void gpsatt_unused_handler(void);

enum {
  SEMIHOST_SYS_WRITE0 = 0x04,
  SEMIHOST_SYS_GET_CMDLINE = 0x15,
  SEMIHOST_SYS_EXIT_EXTENDED = 0x20,
  SEMIHOST_APPLICATION_EXIT = 0x20026,
};

static int semihost(int op, void* arg) {
  register int r0 __asm__("r0") = op;
  register void* r1 __asm__("r1") = arg;
  __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

/* Ends the program with an exact exit code (SYS_EXIT_EXTENDED; the plain
 * SYS_EXIT of 32-bit Arm carries only "success" or "failure"). */
__attribute__((noreturn)) void gpsatt_semihost_exit(int code) {
  uint32_t block[2] = {SEMIHOST_APPLICATION_EXIT, (uint32_t)code};
  for (;;) {
    (void)semihost(SEMIHOST_SYS_EXIT_EXTENDED, block);
  }
}

/* Command line: at most GPSATT_MAX_ARGS words of at most 255 characters in all. */
#define GPSATT_MAX_ARGS 16
static char g_cmdline[256];
static char* g_argv[GPSATT_MAX_ARGS + 1];

static int read_command_line(void) {
  static char fallback[] = "gpsatt";
  struct {
    char* buffer;
    uint32_t length;
  } block = {g_cmdline, sizeof g_cmdline - 1};
  int argc = 0;
  if (semihost(SEMIHOST_SYS_GET_CMDLINE, &block) == 0) {
    g_cmdline[block.length < sizeof g_cmdline ? block.length : sizeof g_cmdline - 1] = '\0';
    char* p = g_cmdline;
    for (unsigned i = 0; i < sizeof g_cmdline && *p != '\0' && argc < GPSATT_MAX_ARGS; ++i) {
      while (*p == ' ') {
        *p++ = '\0';
      }
      if (*p == '\0') {
        break;
      }
      g_argv[argc++] = p;
      while (*p != ' ' && *p != '\0') {
        ++p;
      }
    }
  }
  if (argc == 0) {
    g_argv[argc++] = fallback;
  }
  g_argv[argc] = 0;
  return argc;
}

void gpsatt_reset_handler(void) {
  const uint32_t* src = __data_load;
  for (uint32_t* dst = __data_start; dst < __data_end; ++dst, ++src) {
    *dst = *src;
  }
  for (uint32_t* dst = __bss_start; dst < __bss_end; ++dst) {
    *dst = 0;
  }
  /* CPACR: full access to CP10 and CP11 (the FPU). */
  volatile uint32_t* const cpacr = (volatile uint32_t*)0xE000ED88u;
  *cpacr |= 0xFu << 20;
  __asm__ volatile("dsb\n\tisb" ::: "memory");

#if !defined(GPSATT_STARTUP_NO_STDIO)
  initialise_monitor_handles();
#endif
  for (void (**f)(void) = __preinit_array_start; f < __preinit_array_end; ++f) {
    (*f)();
  }
  for (void (**f)(void) = __init_array_start; f < __init_array_end; ++f) {
    (*f)();
  }
  int argc = read_command_line();
#if defined(GPSATT_STARTUP_NO_STDIO)
  gpsatt_semihost_exit(main(argc, g_argv)); /* the flight image: no stdio to flush */
#else
  exit(main(argc, g_argv)); /* flushes stdio, runs atexit handlers, then _exit */
#endif
}

/* newlib's _exit (librdimon) would report only success or failure: this one
 * keeps the code. */
__attribute__((noreturn)) void _exit(int code) {
  gpsatt_semihost_exit(code);
}

static const char* const g_fault_names[16] = {
    0, 0, "NMI", "HardFault", "MemManage",    "BusFault", "UsageFault", 0,
    0, 0, 0,     "SVCall",    "DebugMonitor", 0,          "PendSV",     "SysTick"};

void gpsatt_fault_handler(void) {
  uint32_t ipsr;
  __asm__ volatile("mrs %0, ipsr" : "=r"(ipsr));
  uint32_t n = ipsr & 0x1FFu;
  const char* name = (n < 16 && g_fault_names[n] != 0) ? g_fault_names[n] : "interrupt";
  (void)semihost(SEMIHOST_SYS_WRITE0, (void*)"\ngpsatt: unexpected exception: ");
  (void)semihost(SEMIHOST_SYS_WRITE0, (void*)name);
  (void)semihost(SEMIHOST_SYS_WRITE0, (void*)"\n");
  gpsatt_semihost_exit(128 + (int)(n < 128 ? n : 127));
}

__attribute__((section(".isr_vector"), used)) void (*const gpsatt_vectors[32])(void) = {
    (void (*)(void))__stack_top,
    gpsatt_reset_handler,
    gpsatt_fault_handler,
    gpsatt_fault_handler,
    gpsatt_fault_handler,
    gpsatt_fault_handler,
    gpsatt_fault_handler,
    0,
    0,
    0,
    0,
    gpsatt_fault_handler,
    gpsatt_fault_handler,
    0,
    gpsatt_fault_handler,
    gpsatt_fault_handler,
    gpsatt_fault_handler,
    gpsatt_fault_handler,
    gpsatt_fault_handler,
    gpsatt_fault_handler,
    gpsatt_fault_handler,
    gpsatt_fault_handler,
    gpsatt_fault_handler,
    gpsatt_fault_handler,
    gpsatt_fault_handler,
    gpsatt_fault_handler,
    gpsatt_fault_handler,
    gpsatt_fault_handler,
    gpsatt_fault_handler,
    gpsatt_fault_handler,
    gpsatt_fault_handler,
    gpsatt_fault_handler};
