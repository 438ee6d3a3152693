/*
 * Arm semihosting, for emulator images only (QEMU -semihosting-config enable=on): a BKPT
 * 0xAB hands a request to the debugger or emulator. On a real board with no debugger
 * attached BKPT escalates to HardFault, so board images never link this (CI checks that
 * their disassembly has no bkpt).
 */
#ifndef CM_SEMIHOST_H
#define CM_SEMIHOST_H

#include <stdint.h>

/* Write the NUL-terminated string s to the emulator's console (SYS_WRITE0). */
void cm_semihost_write0(const char *s);

/* End the emulation: QEMU exits with status 0 for ok, 1 otherwise (SYS_EXIT). */
void cm_semihost_exit(int ok) __attribute__((noreturn));

/* Console-line building without printf (newlib's is large): copy s, or x in decimal, to p;
   return the end. The caller's buffer must have room. */
char *cm_put_str(char *p, const char *s);
char *cm_put_u32(char *p, uint32_t x);

#endif /* CM_SEMIHOST_H */
