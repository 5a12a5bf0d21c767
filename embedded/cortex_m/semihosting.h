/* ARM semihosting (the debugger's, and QEMU's with -semihosting-config enable=on): the test
 * program's only I/O. */
#ifndef EHS_SEMIHOSTING_H_
#define EHS_SEMIHOSTING_H_

#include <stddef.h>
#include <stdint.h>

static inline int32_t sh_call(int32_t op, void* arg) {
  register int32_t r0 __asm__("r0") = op;
  register void* r1 __asm__("r1") = arg;
  __asm volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

static inline void sh_puts(const char* s) { sh_call(0x04, (void*)s); /* SYS_WRITE0 */ }

static inline int32_t sh_strlen(const char* s) {
  int32_t n = 0;
  while (s[n] != '\0') ++n;
  return n;
}
/* mode: 1 "rb", 5 "wb" (the semihosting's fopen modes). */
static inline int32_t sh_open(const char* path, int32_t mode) {
  uint32_t a[3] = {(uint32_t)path, (uint32_t)mode, (uint32_t)sh_strlen(path)};
  return sh_call(0x01, a);
}
/* The bytes not read (0: all of them). */
static inline int32_t sh_read(int32_t fd, void* buf, uint32_t n) {
  uint32_t a[3] = {(uint32_t)fd, (uint32_t)buf, n};
  return sh_call(0x06, a);
}
static inline int32_t sh_write(int32_t fd, const void* buf, uint32_t n) {
  uint32_t a[3] = {(uint32_t)fd, (uint32_t)buf, n};
  return sh_call(0x05, a);
}
static inline int32_t sh_close(int32_t fd) {
  uint32_t a[1] = {(uint32_t)fd};
  return sh_call(0x02, a);
}
__attribute__((noreturn)) static inline void sh_exit(int code) {
  /* SYS_EXIT_EXTENDED: ADP_Stopped_ApplicationExit with the code. */
  uint32_t a[2] = {0x20026u, (uint32_t)code};
  sh_call(0x20, a);
  for (;;) {
  }
}

#endif
