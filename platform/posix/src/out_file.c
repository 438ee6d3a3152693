#include "posix/out_file.h"

#include <errno.h>
#include <limits.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

int posix_out_open(posix_out *o, const char *path, char msg[POSIX_MSG_MAX])
{
    memset(o, 0, sizeof *o);
    if (path == NULL || strcmp(path, "-") == 0) {
        o->f = stdout;
        o->is_stdout = true;
        return 0;
    }
    if (strlen(path) >= sizeof o->path) {
        snprintf(msg, POSIX_MSG_MAX, "%s: path too long", path);
        return -1;
    }
    struct stat st;
    char resolved[PATH_MAX];
    const bool is_link = lstat(path, &st) == 0 && S_ISLNK(st.st_mode);
    const bool exists = stat(path, &st) == 0;
    if ((exists && !S_ISREG(st.st_mode)) || (is_link && !exists)) {
        /* A device or FIFO cannot be replaced by a renamed file, and a dangling link should
           create its target: write these directly. */
        o->f = fopen(path, "w");
        if (o->f == NULL) {
            snprintf(msg, POSIX_MSG_MAX, "%s: cannot open: %s", path, strerror(errno));
            return -1;
        }
        o->is_stdout = true; /* no temporary file, no rename */
        strcpy(o->path, path);
        return 0;
    }
    /* A symbolic link: replace the file it points to, not the link. */
    if (is_link && realpath(path, resolved) != NULL && strlen(resolved) < sizeof o->path)
        path = resolved;
    strcpy(o->path, path);
    snprintf(o->tmp, sizeof o->tmp, "%s.tmpXXXXXX", path);
    int fd = mkstemp(o->tmp);
    if (fd < 0) {
        snprintf(msg, POSIX_MSG_MAX, "%s: cannot create: %s", path, strerror(errno));
        return -1;
    }
    /* mkstemp makes 0600; give the file the mode a plain fopen would. */
    mode_t mask = umask(0);
    umask(mask);
    (void)fchmod(fd, (mode_t)(0666 & ~mask));
    o->f = fdopen(fd, "w");
    if (o->f == NULL) {
        snprintf(msg, POSIX_MSG_MAX, "%s: cannot open: %s", path, strerror(errno));
        close(fd);
        unlink(o->tmp);
        return -1;
    }
    return 0;
}

int posix_out_commit(posix_out *o, char msg[POSIX_MSG_MAX])
{
    const char *name = o->path[0] != '\0' ? o->path : "standard output";
    int err = 0;
    errno = 0;
    if (fflush(o->f) != 0 || ferror(o->f))
        err = errno != 0 ? errno : EIO;
    if (o->is_stdout) {
        if (o->f != stdout && fclose(o->f) != 0 && err == 0)
            err = errno != 0 ? errno : EIO;
        if (err != 0)
            snprintf(msg, POSIX_MSG_MAX, "%s: write error: %s", name, strerror(err));
        return err != 0 ? -1 : 0;
    }
    errno = 0;
    if (fclose(o->f) != 0 && err == 0)
        err = errno != 0 ? errno : EIO;
    o->f = NULL;
    if (err == 0 && rename(o->tmp, o->path) != 0)
        err = errno;
    if (err != 0) {
        unlink(o->tmp);
        snprintf(msg, POSIX_MSG_MAX, "%s: write error: %s", name, strerror(err));
        return -1;
    }
    return 0;
}

void posix_out_abort(posix_out *o)
{
    if (o->f == NULL || o->f == stdout)
        return;
    if (o->is_stdout) {
        fclose(o->f);
        o->f = NULL;
        return;
    }
    fclose(o->f);
    o->f = NULL;
    unlink(o->tmp);
}
