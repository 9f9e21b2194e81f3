/*
 * fmi3Get* / fmi3Set* of every variable type (standard 2.3.6): pointer and count checks here,
 * the variables themselves in the fixture's get/set hooks, which claim their elements of the
 * caller's flat value array one variable at a time (arrays row-major).
 */
#include "fmi3c_core.h"

static const char *const TYPE_NAMES[] = {
    "Float32", "Float64", "Int8",   "UInt8",   "Int16",  "UInt16", "Int32",
    "UInt32",  "Int64",   "UInt64", "Boolean", "String", "Binary",
};

bool fmi3c_claim(const Instance *inst, Cursor *c, VarType type, size_t count, const char *name,
                 size_t *first) {
    if (c->type != type) {
        fmi3c_error(inst, "%s is a %s variable, not %s", name, TYPE_NAMES[type], TYPE_NAMES[c->type]);
        return false;
    }
    if (c->n - c->pos < count) {
        fmi3c_error(inst, "%s has %zu elements but only %zu of the nValues = %zu are left", name,
                    count, c->n - c->pos, c->n);
        return false;
    }
    *first = c->pos;
    c->pos += count;
    return true;
}

/* Walks the value references of one call through the fixture's get or set hook. */
static fmi3Status walk(Instance *inst, bool set, VarType type,
                       const fmi3ValueReference valueReferences[], size_t nValueReferences,
                       void *values, size_t *sizes, size_t nValues) {
    const char *verb = set ? "Set" : "Get";
    if (inst == NULL) {
        return fmi3Error;
    }
    if ((nValueReferences > 0 && valueReferences == NULL) || (nValues > 0 && values == NULL) ||
        (type == TYPE_BINARY && nValues > 0 && sizes == NULL)) {
        return fmi3c_error(inst, "fmi3%s%s: valueReferences, values or valueSizes is NULL", verb,
                           TYPE_NAMES[type]);
    }
    if (set && inst->mode == MODE_TERMINATED) {
        return fmi3c_error(inst, "fmi3%s%s is not allowed after fmi3Terminate", verb, TYPE_NAMES[type]);
    }
    Cursor c = {.type = type, .values = values, .sizes = sizes, .pos = 0, .n = nValues};
    for (size_t i = 0; i < nValueReferences; i++) {
        fmi3Status status = set ? FIXTURE.set(inst, valueReferences[i], &c)
                                : FIXTURE.get(inst, valueReferences[i], &c);
        if (status > fmi3Warning) {
            return status;
        }
    }
    if (c.pos != nValues) {
        return fmi3c_error(inst, "fmi3%s%s: nValues = %zu, but the %zu variables have %zu elements",
                           verb, TYPE_NAMES[type], nValues, nValueReferences, c.pos);
    }
    return fmi3OK;
}

#define FMI3C_GETSET(T, TAG)                                                                     \
    fmi3Status fmi3Get##T(fmi3Instance instance, const fmi3ValueReference valueReferences[],     \
                          size_t nValueReferences, fmi3##T values[], size_t nValues) {           \
        return walk(instance, false, TAG, valueReferences, nValueReferences, values, NULL,       \
                    nValues);                                                                    \
    }                                                                                            \
    fmi3Status fmi3Set##T(fmi3Instance instance, const fmi3ValueReference valueReferences[],     \
                          size_t nValueReferences, const fmi3##T values[], size_t nValues) {     \
        return walk(instance, true, TAG, valueReferences, nValueReferences, (void *)values,      \
                    NULL, nValues);                                                              \
    }

FMI3C_GETSET(Float32, TYPE_FLOAT32)
FMI3C_GETSET(Float64, TYPE_FLOAT64)
FMI3C_GETSET(Int8, TYPE_INT8)
FMI3C_GETSET(UInt8, TYPE_UINT8)
FMI3C_GETSET(Int16, TYPE_INT16)
FMI3C_GETSET(UInt16, TYPE_UINT16)
FMI3C_GETSET(Int32, TYPE_INT32)
FMI3C_GETSET(UInt32, TYPE_UINT32)
FMI3C_GETSET(Int64, TYPE_INT64)
FMI3C_GETSET(UInt64, TYPE_UINT64)
FMI3C_GETSET(Boolean, TYPE_BOOLEAN)
FMI3C_GETSET(String, TYPE_STRING)

fmi3Status fmi3GetBinary(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                         size_t nValueReferences, size_t valueSizes[], fmi3Binary values[],
                         size_t nValues) {
    return walk(instance, false, TYPE_BINARY, valueReferences, nValueReferences, values,
                valueSizes, nValues);
}

fmi3Status fmi3SetBinary(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                         size_t nValueReferences, const size_t valueSizes[],
                         const fmi3Binary values[], size_t nValues) {
    return walk(instance, true, TYPE_BINARY, valueReferences, nValueReferences, (void *)values,
                (size_t *)valueSizes, nValues);
}

fmi3Status fmi3GetClock(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                        size_t nValueReferences, fmi3Clock values[]) {
    (void)valueReferences;
    (void)values;
    Instance *inst = instance;
    if (inst == NULL) {
        return fmi3Error;
    }
    if (nValueReferences == 0) {
        return fmi3OK;
    }
    return fmi3c_error(inst, "fmi3GetClock: %s has no output clocks (input clocks are set, not got)",
                       FIXTURE.identifier);
}

fmi3Status fmi3SetClock(fmi3Instance instance, const fmi3ValueReference valueReferences[],
                        size_t nValueReferences, const fmi3Clock values[]) {
    Instance *inst = instance;
    if (inst == NULL) {
        return fmi3Error;
    }
    if (nValueReferences > 0 && (valueReferences == NULL || values == NULL)) {
        return fmi3c_error(inst, "fmi3SetClock: valueReferences or values is NULL");
    }
    if (FIXTURE.set_clock == NULL) {
        return fmi3c_error(inst, "fmi3SetClock: %s has no clocks", FIXTURE.identifier);
    }
    if (inst->mode != MODE_EVENT) {
        return fmi3c_error(inst, "fmi3SetClock: input clocks are set in Event Mode only");
    }
    for (size_t i = 0; i < nValueReferences; i++) {
        fmi3Status status = FIXTURE.set_clock(inst, valueReferences[i], values[i]);
        if (status > fmi3Warning) {
            return status;
        }
    }
    return fmi3OK;
}
