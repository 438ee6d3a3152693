/* STM32F405xG (Cortex-M4F; many flight controllers): 1 MiB flash at 0x08000000 (booted
   from there, aliased at 0), 128 KiB SRAM at 0x20000000 (SRAM1 112 K + SRAM2 16 K),
   64 KiB core-coupled RAM at 0x10000000 (no DMA access: fine for stack and state). */
MEMORY
{
    FLASH (rx)  : ORIGIN = 0x08000000, LENGTH = 1024K
    RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 128K
    CCM   (rw)  : ORIGIN = 0x10000000, LENGTH = 64K
}
INCLUDE common.ld
