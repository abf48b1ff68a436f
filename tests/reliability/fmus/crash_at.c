/* Test FMU (FMI 2.0 Co-Simulation, C): two double integrators (as error_at.c) whose
 * fmi2DoStep kills or hangs its process from t >= the time given by one parameter [s]
 * (negative = never):
 *   segfault_at  writes through a NULL pointer (SIGSEGV)
 *   exit_at      calls _exit(3) (no FMI status, no clean-up)
 *   hang_at      loops forever without returning (no system call to interrupt)
 *   alloc_at     allocates and touches 64 MiB blocks without bound; a failed malloc
 *                aborts (SIGABRT), as much C code does
 * These kill the process that loaded the FMU, hence tests that run it isolated.
 *
 * String parameter "marker": a file that gets one line per lifecycle call (initialized,
 * <fault> <t>, terminate, free).
 *
 * Value references, Real: 0-1 tau[1..2] (input), 2-3 q, 4-5 dq, 6-7 ddq (outputs),
 * 8 segfault_at, 9 exit_at, 10 hang_at, 11 alloc_at (parameters); String: 0 marker. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "fmi2Functions.h"

#define NR 12

typedef struct {
    fmi2Real r[NR];
    char marker[1024];
    fmi2Real t;
} Inst;

static void note(Inst *c, const char *text) {
    if (!c->marker[0]) return;
    FILE *f = fopen(c->marker, "a");
    if (f) { fputs(text, f); fputc('\n', f); fclose(f); }
}

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }
fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n,
                               const fmi2String cat[]) { return fmi2OK; }

fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid,
                              fmi2String res, const fmi2CallbackFunctions *cb,
                              fmi2Boolean visible, fmi2Boolean logging) {
    Inst *c = (Inst *)calloc(1, sizeof(Inst));
    if (!c) return NULL;
    for (int i = 8; i < NR; i++) c->r[i] = -1.0;
    return c;
}

void fmi2FreeInstance(fmi2Component c) {
    note((Inst *)c, "free");
    free(c);
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tolDef, fmi2Real tol,
                               fmi2Real t0, fmi2Boolean stopDef, fmi2Real tStop) {
    ((Inst *)c)->t = t0;
    return fmi2OK;
}
fmi2Status fmi2EnterInitializationMode(fmi2Component c) { return fmi2OK; }
fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    char text[64];
    snprintf(text, sizeof text, "initialized pid %d", (int)getpid());
    note((Inst *)c, text);
    return fmi2OK;
}
fmi2Status fmi2Terminate(fmi2Component c) { note((Inst *)c, "terminate"); return fmi2OK; }
fmi2Status fmi2Reset(fmi2Component c) { return fmi2Error; }

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                       fmi2Real v[]) {
    for (size_t i = 0; i < n; i++) {
        if (vr[i] >= NR) return fmi2Error;
        v[i] = ((Inst *)c)->r[vr[i]];
    }
    return fmi2OK;
}
fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                       const fmi2Real v[]) {
    for (size_t i = 0; i < n; i++) {
        if (vr[i] >= NR) return fmi2Error;
        ((Inst *)c)->r[vr[i]] = v[i];
    }
    return fmi2OK;
}
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                         fmi2String v[]) {
    for (size_t i = 0; i < n; i++) {
        if (vr[i] != 0) return fmi2Error;
        v[i] = ((Inst *)c)->marker;
    }
    return fmi2OK;
}
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                         const fmi2String v[]) {
    for (size_t i = 0; i < n; i++) {
        if (vr[i] != 0 || strlen(v[i]) >= sizeof(((Inst *)c)->marker)) return fmi2Error;
        strcpy(((Inst *)c)->marker, v[i]);
    }
    return fmi2OK;
}

static int due(Inst *c, int vr, fmi2Real t, const char *what) {
    if (c->r[vr] < 0.0 || t < c->r[vr] - 1e-9) return 0;
    char text[64];
    snprintf(text, sizeof text, "%s %.6f", what, t);
    note(c, text);
    return 1;
}

fmi2Status fmi2DoStep(fmi2Component comp, fmi2Real t, fmi2Real h, fmi2Boolean noPrior) {
    Inst *c = (Inst *)comp;
    static const fmi2Real inertia[2] = {1.0, 1.5};
    if (due(c, 8, t, "segfault")) {
        volatile int *p = NULL;
        *p = 1;
    }
    if (due(c, 9, t, "exit")) _exit(3);
    if (due(c, 10, t, "hang")) {
        volatile unsigned long spin = 0;
        for (;;) spin++;
    }
    if (due(c, 11, t, "alloc")) {
        for (;;) {
            char *block = (char *)malloc((size_t)64 << 20);
            if (!block) abort();
            memset(block, 1, (size_t)64 << 20);
        }
    }
    for (int i = 0; i < 2; i++) {
        fmi2Real acc = c->r[i] / inertia[i];
        c->r[4 + i] += h * acc;
        c->r[2 + i] += h * c->r[4 + i];
        c->r[6 + i] = acc;
    }
    c->t = t + h;
    return fmi2OK;
}

/* not supported: every other FMI 2.0 function answers fmi2Error */
#define UNSUPPORTED(decl) decl { return fmi2Error; }
UNSUPPORTED(fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[],
                                      size_t n, fmi2Integer v[]))
UNSUPPORTED(fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[],
                                      size_t n, fmi2Boolean v[]))
UNSUPPORTED(fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[],
                                      size_t n, const fmi2Integer v[]))
UNSUPPORTED(fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[],
                                      size_t n, const fmi2Boolean v[]))
UNSUPPORTED(fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *s))
UNSUPPORTED(fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate s))
UNSUPPORTED(fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *s))
UNSUPPORTED(fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s,
                                                  size_t *n))
UNSUPPORTED(fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate s, fmi2Byte b[],
                                             size_t n))
UNSUPPORTED(fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte b[],
                                               size_t n, fmi2FMUstate *s))
UNSUPPORTED(fmi2Status fmi2GetDirectionalDerivative(fmi2Component c,
        const fmi2ValueReference u[], size_t nu, const fmi2ValueReference z[], size_t nz,
        const fmi2Real dv[], fmi2Real dz[]))
UNSUPPORTED(fmi2Status fmi2SetRealInputDerivatives(fmi2Component c,
        const fmi2ValueReference vr[], size_t n, const fmi2Integer o[], const fmi2Real v[]))
UNSUPPORTED(fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c,
        const fmi2ValueReference vr[], size_t n, const fmi2Integer o[], fmi2Real v[]))
UNSUPPORTED(fmi2Status fmi2CancelStep(fmi2Component c))
UNSUPPORTED(fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s,
                                     fmi2Status *v))
UNSUPPORTED(fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s,
                                         fmi2Real *v))
UNSUPPORTED(fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s,
                                            fmi2Integer *v))
UNSUPPORTED(fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s,
                                            fmi2Boolean *v))
UNSUPPORTED(fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s,
                                           fmi2String *v))
