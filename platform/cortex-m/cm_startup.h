/* What startup.c offers an image. */
#ifndef CM_STARTUP_H
#define CM_STARTUP_H

/*
 * Called by every exception without its own handler (HardFault, NMI, ...), in handler
 * mode. startup.c's weak default parks the core (for a debugger); emulator images
 * override it to report the fault and end the run with a failure.
 */
void cm_fault(void);

#endif /* CM_STARTUP_H */
