#include "semihost.h"

#include <stdint.h>

#define SYS_WRITE0 0x04
#define SYS_EXIT 0x18
/* SYS_EXIT reasons (Arm semihosting spec): QEMU maps ApplicationExit to status 0. */
#define ADP_STOPPED_APPLICATION_EXIT 0x20026u
#define ADP_STOPPED_RUNTIME_ERROR 0x20023u

static uintptr_t call(uintptr_t op, uintptr_t arg)
{
    register uintptr_t r0 __asm__("r0") = op;
    register uintptr_t r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

void cm_semihost_write0(const char *s)
{
    (void)call(SYS_WRITE0, (uintptr_t)s);
}

void cm_semihost_exit(int ok)
{
    /* On 32-bit Arm the reason is passed in r1 itself, not in a parameter block. */
    (void)call(SYS_EXIT, ok ? ADP_STOPPED_APPLICATION_EXIT : ADP_STOPPED_RUNTIME_ERROR);
    for (;;) {
    }
}

char *cm_put_str(char *p, const char *s)
{
    while (*s)
        *p++ = *s++;
    return p;
}

char *cm_put_u32(char *p, uint32_t x)
{
    char tmp[10];
    int n = 0;
    do {
        tmp[n++] = (char)('0' + x % 10u);
        x /= 10u;
    } while (x != 0);
    while (n > 0)
        *p++ = tmp[--n];
    return p;
}
