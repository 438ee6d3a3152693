/* QEMU -M mps2-an385 (Arm MPS2 FPGA image AN385, Cortex-M3): ZBT SSRAM1 4 MiB at 0 holds
   code and the vector table (VTOR resets to 0), ZBT SSRAM2/3 4 MiB at 0x20000000 data. */
MEMORY
{
    FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
    RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}
INCLUDE common.ld
