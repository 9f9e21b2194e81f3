/*
 * The shared core of the C test FMUs: one instance type, the FMI 3.0 state machine, pointer
 * checks and logging for all 75 functions (fmi3c_instance.c, fmi3c_values.c,
 * fmi3c_refused.c). Each fixture supplies its model through one `const Fixture FIXTURE`.
 */
#ifndef GUST_FMI3C_CORE_H
#define GUST_FMI3C_CORE_H

#include "fmi3_abi.h"

/* The states of an FMI 3.0 Co-Simulation instance (standard 4.2.5), as bits of a mask. */
typedef enum {
    MODE_INSTANTIATED = 1 << 0,
    MODE_CONFIGURATION = 1 << 1,
    MODE_INITIALIZATION = 1 << 2,
    MODE_STEP = 1 << 3,
    MODE_EVENT = 1 << 4,
    MODE_TERMINATED = 1 << 5
} Mode;

/* The FMI 3.0 variable types a getter or setter carries. */
typedef enum {
    TYPE_FLOAT32,
    TYPE_FLOAT64,
    TYPE_INT8,
    TYPE_UINT8,
    TYPE_INT16,
    TYPE_UINT16,
    TYPE_INT32,
    TYPE_UINT32,
    TYPE_INT64,
    TYPE_UINT64,
    TYPE_BOOLEAN,
    TYPE_STRING,
    TYPE_BINARY
} VarType;

/* What a variable is for fmi3Set*: which states may set it (standard 2.3.6, table of
 * allowed calls). */
typedef enum { KIND_STRUCTURAL, KIND_PARAMETER, KIND_INPUT } SetKind;

/* One instance of a fixture. */
typedef struct {
    char *name;                       /* instanceName, owned */
    fmi3InstanceEnvironment env;      /* passed back to `log` */
    fmi3LogMessageCallback log;       /* NULL: the importer takes no messages */
    bool logging_on;                  /* debug messages wanted */
    bool event_mode_used;             /* eventModeUsed of fmi3InstantiateCoSimulation */
    bool early_return_allowed;        /* earlyReturnAllowed of fmi3InstantiateCoSimulation */
    Mode mode;                        /* current state */
    fmi3Float64 time;                 /* current time of the FMU [s] */
    void *model;                      /* the fixture's variables, owned */
} Instance;

/* The caller's value array of one fmi3Get* / fmi3Set* call, walked variable by variable:
 * `values` holds `n` elements of `type`; `pos` is the next one; `sizes` is the valueSizes
 * array of fmi3GetBinary / fmi3SetBinary (NULL for other types). */
typedef struct {
    VarType type;
    void *values;
    size_t *sizes;
    size_t pos;
    size_t n;
} Cursor;

/* What a fixture supplies. Hooks left NULL make the matching FMI functions return fmi3Error
 * with a log message. */
typedef struct {
    const char *identifier;  /* modelIdentifier */
    const char *token;       /* instantiationToken of modelDescription.xml */
    bool has_event_mode;     /* hasEventMode of modelDescription.xml */
    /* Allocates the variables at their start values; NULL (after logging) on failure. */
    void *(*create)(Instance *inst);
    void (*destroy)(void *model);
    /* Reads (get) or writes (set) the elements of variable `vr` at the cursor. */
    fmi3Status (*get)(Instance *inst, fmi3ValueReference vr, Cursor *c);
    fmi3Status (*set)(Instance *inst, fmi3ValueReference vr, Cursor *c);
    /* Advances from `t` by `h`; the core has set the outputs to "no event, no termination,
     * reached t + h" and sets inst->time to *last afterwards. */
    fmi3Status (*do_step)(Instance *inst, fmi3Float64 t, fmi3Float64 h, bool *terminate,
                          bool *early_return, fmi3Float64 *last);
    /* FMU state: a deep copy of the variables, restored into an instance, freed. */
    void *(*save)(Instance *inst);
    void (*restore)(Instance *inst, const void *saved);
    void (*free_saved)(void *saved);
    /* Event mode: an input clock set, and the discrete states updated at an event. */
    fmi3Status (*set_clock)(Instance *inst, fmi3ValueReference vr, bool active);
    fmi3Status (*update_discrete_states)(Instance *inst, bool *needs_update, bool *terminate);
} Fixture;

/* The fixture linked into this library. */
extern const Fixture FIXTURE;

/* Sends `status` and the printf-formatted message to the importer's logMessage callback:
 * errors always, everything else only when debug logging is on. */
void fmi3c_log(const Instance *inst, fmi3Status status, const char *format, ...)
    __attribute__((format(printf, 3, 4)));

/* Logs the message as an error and returns fmi3Error. */
fmi3Status fmi3c_error(const Instance *inst, const char *format, ...)
    __attribute__((format(printf, 2, 3)));

/* Whether variable `name` of kind `kind` may be set in the current state; logs why not. */
bool fmi3c_settable(const Instance *inst, SetKind kind, const char *name);

/* Claims `count` elements of `type` at the cursor for variable `name`: on success stores
 * the index of the first one in *first and advances; else logs (wrong type, too few values)
 * and returns false. */
bool fmi3c_claim(const Instance *inst, Cursor *c, VarType type, size_t count, const char *name,
                 size_t *first);

/* A copy of the NUL-terminated `s` (NULL when out of memory). */
char *fmi3c_strdup(const char *s);

#endif
