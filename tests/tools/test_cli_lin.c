/* Placeholder: being written (issue 4). */
#include "qs_test.h"
int main(void) { return QS_TEST_SKIP; }
