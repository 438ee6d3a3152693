/* STM32H743xI (Cortex-M7 with double-precision FPU): 2 MiB flash at 0x08000000,
   128 KiB DTCM at 0x20000000 (zero wait state: data and stack), 512 KiB AXI SRAM at
   0x24000000. */
MEMORY
{
    FLASH (rx)  : ORIGIN = 0x08000000, LENGTH = 2048K
    RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 128K
    AXISRAM (rw) : ORIGIN = 0x24000000, LENGTH = 512K
}
INCLUDE common.ld
