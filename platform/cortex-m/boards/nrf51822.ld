/* nRF51822 (Cortex-M0, no FPU), as QEMU -M microbit emulates it (the BBC micro:bit):
   256 KiB flash at 0, 16 KiB RAM at 0x20000000. 2 KiB of stack: the fixed-point images'
   deepest step is under 1 KiB (the footprint report). */
STACK_SIZE = 0x800;
MEMORY
{
    FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 256K
    RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 16K
}
INCLUDE common.ld
