/* A minimal native FMI 3.0 Co-Simulation host: dlopen the FMU's binary, run fixed steps,
 * print "t,y1,y2,..." per communication point (%.17g) on stdout.
 *
 * usage: fmi3_host SO RESOURCE_DIR TOKEN STOP STEP OUT_VR0 N_OUT_VR N_OUT_VALUES
 *                  IN_VR IN_VALUES PAR_VR PAR_VALUE
 * Outputs are the Float64 variables OUT_VR0 .. OUT_VR0+N_OUT_VR-1 (arrays included,
 * N_OUT_VALUES values in all); IN_VR is one Float64 input (array) held at IN_VALUES
 * (comma-separated); PAR_VR is one scalar Float64 parameter set to PAR_VALUE.
 * Compiled by tests/native/test_c_host.py with gcc and fmpy's FMI 3.0 headers. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi3Functions.h"
#include "host_common.h"

static void logger(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category,
                   fmi3String message) {
    (void)env;
    fprintf(stderr, "[%d] %s: %s\n", (int)status, category ? category : "", message);
}

int main(int argc, char **argv) {
    if (argc != 13) { fprintf(stderr, "usage: see the source\n"); return 1; }
    void *lib = open_library(argv[1]);
    fmi3InstantiateCoSimulationTYPE *instantiate = load(lib, "fmi3InstantiateCoSimulation");
    fmi3EnterInitializationModeTYPE *enter = load(lib, "fmi3EnterInitializationMode");
    fmi3ExitInitializationModeTYPE *exit_init = load(lib, "fmi3ExitInitializationMode");
    fmi3SetFloat64TYPE *set_f64 = load(lib, "fmi3SetFloat64");
    fmi3GetFloat64TYPE *get_f64 = load(lib, "fmi3GetFloat64");
    fmi3DoStepTYPE *do_step = load(lib, "fmi3DoStep");
    fmi3TerminateTYPE *terminate = load(lib, "fmi3Terminate");
    fmi3FreeInstanceTYPE *free_instance = load(lib, "fmi3FreeInstance");

    double stop = atof(argv[4]), h = atof(argv[5]);
    unsigned out0 = (unsigned)atoi(argv[6]), n_vr = (unsigned)atoi(argv[7]);
    size_t n_values = (size_t)atoi(argv[8]);
    fmi3ValueReference in_vr = (unsigned)atoi(argv[9]), par_vr = (unsigned)atoi(argv[11]);
    fmi3Float64 par_value = atof(argv[12]);
    fmi3Float64 in_values[64];
    size_t n_in = 0;
    for (char *tok = strtok(argv[10], ","); tok && n_in < 64; tok = strtok(NULL, ","))
        in_values[n_in++] = atof(tok);

    fmi3Instance c = instantiate("host", argv[3], argv[2], fmi3False, fmi3False, fmi3False,
                                 fmi3False, NULL, 0, NULL, logger, NULL);
    if (!c) { fprintf(stderr, "fmi3InstantiateCoSimulation returned NULL\n"); return 5; }
    CHECK(set_f64(c, &par_vr, 1, &par_value, 1));
    CHECK(enter(c, fmi3False, 0.0, 0.0, fmi3True, stop));
    CHECK(exit_init(c));
    fmi3ValueReference *vrs = malloc(n_vr * sizeof *vrs);
    fmi3Float64 *y = malloc(n_values * sizeof *y);
    for (unsigned i = 0; i < n_vr; i++) vrs[i] = out0 + i;
    long n = (long)(stop / h + 0.5);
    for (long k = 0; k <= n; k++) {
        double t = k * h;
        fmi3Boolean event, term, early;
        fmi3Float64 last;
        CHECK(get_f64(c, vrs, n_vr, y, n_values));
        print_row(t, y, n_values);
        if (k == n) break;
        CHECK(set_f64(c, &in_vr, 1, in_values, n_in));
        CHECK(do_step(c, t, h, fmi3True, &event, &term, &early, &last));
    }
    CHECK(terminate(c));
    free_instance(c);
    free(vrs);
    free(y);
    return 0;  /* the library stays loaded: pythonfmu3's teardown at dlclose is not exercised */
}
