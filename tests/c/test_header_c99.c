/* The header compiles as strict C99 (built with -std=c99 -pedantic -Werror) and twice. */
#include "houle.h"
#include "houle.h"

#include <stdio.h>

int main(void)
{
    houle_status s = HOULE_OK;
    houle_sim *sim = NULL;
    int32_t n = 0;
    s = houle_probe_count(sim, &n);
    printf("houle %s (header %s): houle_probe_count(NULL) -> %s\n", houle_version(),
           HOULE_VERSION_STRING, houle_status_name(s));
    return s == HOULE_ERR_NULL_ARGUMENT ? 0 : 1;
}
