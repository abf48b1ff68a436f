/* What the two minimal native hosts (fmi2_host.c, fmi3_host.c) share: symbol lookup, the
 * status check and the output row. */
#ifndef HOST_COMMON_H
#define HOST_COMMON_H

#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>

/* The function NAME of the library LIB; exit 3 when it lacks it. */
static void *load(void *lib, const char *name) {
    void *f = dlsym(lib, name);
    if (!f) { fprintf(stderr, "missing %s\n", name); exit(3); }
    return f;
}

/* Return 4 from main when CALL's status is worse than a warning (1 in both FMI versions). */
#define CHECK(call) do { if ((int)(call) > 1) { \
    fprintf(stderr, "%s failed\n", #call); return 4; } } while (0)

/* One CSV row "t,y[0],...,y[n-1]" with every double exact (%.17g). */
static void print_row(double t, const double *y, size_t n) {
    printf("%.17g", t);
    for (size_t i = 0; i < n; i++) printf(",%.17g", y[i]);
    putchar('\n');
}

/* dlopen PATH now and locally; exit 2 with dlerror() when it does not load. */
static void *open_library(const char *path) {
    void *lib = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!lib) { fprintf(stderr, "dlopen: %s\n", dlerror()); exit(2); }
    return lib;
}

#endif
