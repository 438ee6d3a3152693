/*
 * All-or-nothing output files: written to a temporary file beside the target and renamed
 * over it only on success, so a failed run leaves the target neither created nor touched.
 * Standard output (path NULL or "-"), devices and FIFOs are written directly; a symbolic
 * link is followed (the file it names is replaced).
 */
#ifndef POSIX_OUT_FILE_H
#define POSIX_OUT_FILE_H

#include <stdbool.h>
#include <stdio.h>

#include "posix/param_file.h"

typedef struct posix_out {
    FILE *f;          /* write here */
    bool is_stdout;   /* written directly: standard output, a device or a FIFO */
    char path[4096];  /* final name */
    char tmp[4110];   /* temporary name */
} posix_out;

/* Open for path (NULL or "-" = stdout). 0, or -1 with msg. */
int posix_out_open(posix_out *o, const char *path, char msg[POSIX_MSG_MAX]);

/* Flush, check every write, close and rename into place. 0, or -1 with msg (temp removed). */
int posix_out_commit(posix_out *o, char msg[POSIX_MSG_MAX]);

/* Give up: close and remove the temporary file. */
void posix_out_abort(posix_out *o);

#endif /* POSIX_OUT_FILE_H */
