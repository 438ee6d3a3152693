#include "qs/names.h"

#include <stddef.h>
#include <string.h>

int qs_name_index(const char *const *names, int count, const char *name)
{
    if (names == NULL || name == NULL)
        return -1;
    for (int i = 0; i < count; i++) {
        if (names[i] != NULL && strcmp(names[i], name) == 0)
            return i;
    }
    return -1;
}
