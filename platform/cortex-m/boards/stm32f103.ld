/* STM32F103xB (Cortex-M3, no FPU; the Naze32-class flight controllers): 128 KiB flash at
   0x08000000, 20 KiB SRAM at 0x20000000. */
STACK_SIZE = 0x1000;
MEMORY
{
    FLASH (rx)  : ORIGIN = 0x08000000, LENGTH = 128K
    RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 20K
}
INCLUDE common.ld
