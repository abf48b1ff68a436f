/* A minimal native FMI 2.0 Co-Simulation host: dlopen the FMU's binary, run fixed steps,
 * print "t,y1,y2,..." per communication point (%.17g) on stdout.
 *
 * usage: fmi2_host SO RESOURCE_URI GUID STOP STEP OUT_VR0 N_OUT IN_VR IN_VALUE PAR_VR PAR_VALUE
 * Outputs are the Reals OUT_VR0 .. OUT_VR0+N_OUT-1; IN_VR is one Real input held at IN_VALUE;
 * PAR_VR is one Real parameter set to PAR_VALUE before initialisation.
 * Compiled by tests/native/test_c_host.py with gcc and fmpy's FMI 2.0 headers. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

#include "fmi2Functions.h"
#include "host_common.h"

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    (void)env;
    va_list ap;
    va_start(ap, message);
    fprintf(stderr, "[%d] %s %s: ", (int)status, name, category ? category : "");
    vfprintf(stderr, message, ap);
    fputc('\n', stderr);
    va_end(ap);
}

int main(int argc, char **argv) {
    if (argc != 12) { fprintf(stderr, "usage: see the source\n"); return 1; }
    void *lib = open_library(argv[1]);
    fmi2InstantiateTYPE *instantiate = load(lib, "fmi2Instantiate");
    fmi2SetupExperimentTYPE *setup = load(lib, "fmi2SetupExperiment");
    fmi2EnterInitializationModeTYPE *enter = load(lib, "fmi2EnterInitializationMode");
    fmi2ExitInitializationModeTYPE *exit_init = load(lib, "fmi2ExitInitializationMode");
    fmi2SetRealTYPE *set_real = load(lib, "fmi2SetReal");
    fmi2GetRealTYPE *get_real = load(lib, "fmi2GetReal");
    fmi2DoStepTYPE *do_step = load(lib, "fmi2DoStep");
    fmi2TerminateTYPE *terminate = load(lib, "fmi2Terminate");
    fmi2FreeInstanceTYPE *free_instance = load(lib, "fmi2FreeInstance");

    double stop = atof(argv[4]), h = atof(argv[5]);
    unsigned out0 = (unsigned)atoi(argv[6]), n_out = (unsigned)atoi(argv[7]);
    fmi2ValueReference in_vr = (unsigned)atoi(argv[8]), par_vr = (unsigned)atoi(argv[10]);
    fmi2Real in_value = atof(argv[9]), par_value = atof(argv[11]);

    fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};
    fmi2Component c = instantiate("host", fmi2CoSimulation, argv[3], argv[2], &cb, fmi2False,
                                  fmi2False);
    if (!c) { fprintf(stderr, "fmi2Instantiate returned NULL\n"); return 5; }
    CHECK(setup(c, fmi2False, 0.0, 0.0, fmi2True, stop));
    CHECK(set_real(c, &par_vr, 1, &par_value));
    CHECK(enter(c));
    CHECK(exit_init(c));
    fmi2ValueReference *vrs = malloc(n_out * sizeof *vrs);
    fmi2Real *y = malloc(n_out * sizeof *y);
    for (unsigned i = 0; i < n_out; i++) vrs[i] = out0 + i;
    long n = (long)(stop / h + 0.5);
    for (long k = 0; k <= n; k++) {
        double t = k * h;
        CHECK(get_real(c, vrs, n_out, y));
        print_row(t, y, n_out);
        if (k == n) break;
        CHECK(set_real(c, &in_vr, 1, &in_value));
        CHECK(do_step(c, t, h, fmi2True));
    }
    CHECK(terminate(c));
    free_instance(c);
    free(vrs);
    free(y);
    return 0;  /* the library stays loaded: pythonfmu's teardown at dlclose is not exercised */
}
