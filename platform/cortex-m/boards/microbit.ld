/* QEMU -M microbit: the BBC micro:bit's nRF51822 (its memory map, nrf51822.ld). */
INCLUDE nrf51822.ld
