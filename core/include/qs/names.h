/* Looking a name up in a table of names: the one loop behind every *_by_name function. */
#ifndef QS_NAMES_H
#define QS_NAMES_H

/* Index of name in names[0..count-1] (exact, case-sensitive match), or -1 (also for NULL). */
int qs_name_index(const char *const *names, int count, const char *name);

#endif /* QS_NAMES_H */
