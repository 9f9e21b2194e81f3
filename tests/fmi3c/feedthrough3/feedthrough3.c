/*
 * feedthrough3: a parameter p_T, an input u_T and an output y_T of every FMI 3.0 variable
 * type T except Clock, outputs computed from them, from the time t [s] of the FMU and from
 * the number of completed steps k (all listed in modelDescription.xml):
 *   Float32, Float64:  y = p u + t            (Float32 in single precision, t rounded first)
 *   integer types:     y = u + p + k          (in the type's own width)
 *   Boolean:           y = u xor p xor (k odd)
 *   String:            y = p + "/" + u + "/" + decimal(k)
 *   Binary:            y = reversed(u) ++ p ++ [k mod 256]
 *   Enumeration Color: y = 1 + ((u - 1) + (p - 1) + k) mod 3
 * and Float64 arrays sized by the structural parameter n: y_vec[i] = (i+1) u_vec[i] + t
 * (i = 0 .. n-1), y_mat[i][j] = (i+1) t + (j+1) (2 x 3, row-major), steps = k.
 */
#include "../fmi3c_core.h"

#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Value references of modelDescription.xml. */
enum {
    VR_time = 0,
    VR_p_Float32 = 1, VR_u_Float32, VR_y_Float32,
    VR_p_Float64, VR_u_Float64, VR_y_Float64,
    VR_p_Int8, VR_u_Int8, VR_y_Int8,
    VR_p_UInt8, VR_u_UInt8, VR_y_UInt8,
    VR_p_Int16, VR_u_Int16, VR_y_Int16,
    VR_p_UInt16, VR_u_UInt16, VR_y_UInt16,
    VR_p_Int32, VR_u_Int32, VR_y_Int32,
    VR_p_UInt32, VR_u_UInt32, VR_y_UInt32,
    VR_p_Int64, VR_u_Int64, VR_y_Int64,
    VR_p_UInt64, VR_u_UInt64, VR_y_UInt64,
    VR_p_Boolean, VR_u_Boolean, VR_y_Boolean,
    VR_p_String, VR_u_String, VR_y_String,
    VR_p_Binary, VR_u_Binary, VR_y_Binary,
    VR_p_Enumeration, VR_u_Enumeration, VR_y_Enumeration,
    VR_n = 50, VR_u_vec, VR_y_vec, VR_y_mat, VR_steps
};

/* Largest n accepted: the arrays stay small test data. */
#define MAX_N 1000u
/* Number of items of the enumeration type Color (values 1 .. 3). */
#define N_COLORS 3

/* An owned byte string. */
typedef struct {
    fmi3Byte *data;
    size_t size;
} Bytes;

typedef struct {
    fmi3Float32 p_Float32, u_Float32;
    fmi3Float64 p_Float64, u_Float64;
    fmi3Int8 p_Int8, u_Int8;
    fmi3UInt8 p_UInt8, u_UInt8;
    fmi3Int16 p_Int16, u_Int16;
    fmi3UInt16 p_UInt16, u_UInt16;
    fmi3Int32 p_Int32, u_Int32;
    fmi3UInt32 p_UInt32, u_UInt32;
    fmi3Int64 p_Int64, u_Int64;
    fmi3UInt64 p_UInt64, u_UInt64;
    fmi3Boolean p_Boolean, u_Boolean;
    char *p_String, *u_String;
    Bytes p_Binary, u_Binary;
    fmi3Int64 p_Enumeration, u_Enumeration;
    fmi3UInt64 n;
    fmi3Float64 *u_vec;       /* n elements */
    fmi3UInt32 steps;         /* completed fmi3DoStep calls */
    char *y_String;           /* built on demand: valid until the next change */
    Bytes y_Binary;
    bool stale;               /* y_String and y_Binary need rebuilding */
} Feedthrough;

static bool copy_bytes(Bytes *to, const fmi3Byte *data, size_t size) {
    fmi3Byte *copy = malloc(size > 0 ? size : 1);
    if (copy == NULL) {
        return false;
    }
    if (size > 0) {
        memcpy(copy, data, size);
    }
    free(to->data);
    to->data = copy;
    to->size = size;
    return true;
}

/* u_vec at its start values for n elements: 1.5, 2.5, 3.5, ... */
static bool resize(Feedthrough *m, fmi3UInt64 n) {
    fmi3Float64 *u = malloc(n * sizeof *u);
    if (u == NULL) {
        return false;
    }
    for (fmi3UInt64 i = 0; i < n; i++) {
        u[i] = (fmi3Float64)i + 1.5;
    }
    free(m->u_vec);
    m->u_vec = u;
    m->n = n;
    return true;
}

static void destroy(void *model) {
    Feedthrough *m = model;
    if (m == NULL) {
        return;
    }
    free(m->p_String);
    free(m->u_String);
    free(m->y_String);
    free(m->p_Binary.data);
    free(m->u_Binary.data);
    free(m->y_Binary.data);
    free(m->u_vec);
    free(m);
}

static void *create(Instance *inst) {
    Feedthrough *m = calloc(1, sizeof *m);
    static const fmi3Byte p_bin[] = {0xca, 0xfe}, u_bin[] = {0x01, 0x02, 0x03};
    if (m == NULL || (m->p_String = fmi3c_strdup("p")) == NULL ||
        (m->u_String = fmi3c_strdup("u")) == NULL || !copy_bytes(&m->p_Binary, p_bin, 2) ||
        !copy_bytes(&m->u_Binary, u_bin, 3) || !resize(m, 3)) {
        destroy(m);
        fmi3c_error(inst, "feedthrough3: out of memory");
        return NULL;
    }
    m->p_Float32 = 2.0f, m->u_Float32 = 0.5f;
    m->p_Float64 = 2.0, m->u_Float64 = 0.5;
    m->p_Int8 = 3, m->u_Int8 = -5;
    m->p_UInt8 = 3, m->u_UInt8 = 5;
    m->p_Int16 = -300, m->u_Int16 = 7;
    m->p_UInt16 = 300, m->u_UInt16 = 7;
    m->p_Int32 = -70000, m->u_Int32 = 11;
    m->p_UInt32 = 70000, m->u_UInt32 = 11;
    m->p_Int64 = -5000000000, m->u_Int64 = 13;
    m->p_UInt64 = 5000000000u, m->u_UInt64 = 13;
    m->p_Boolean = false, m->u_Boolean = true;
    m->p_Enumeration = 1, m->u_Enumeration = 2;
    m->stale = true;
    return m;
}

/* Rebuilds y_String and y_Binary from the current p, u and steps. */
static bool rebuild(Instance *inst, Feedthrough *m) {
    if (!m->stale) {
        return true;
    }
    size_t n = strlen(m->p_String) + strlen(m->u_String) + 24;
    char *s = malloc(n);
    Bytes b = {malloc(m->u_Binary.size + m->p_Binary.size + 1), m->u_Binary.size + m->p_Binary.size + 1};
    if (s == NULL || b.data == NULL) {
        free(s);
        free(b.data);
        fmi3c_error(inst, "feedthrough3: out of memory");
        return false;
    }
    snprintf(s, n, "%s/%s/%" PRIu32, m->p_String, m->u_String, m->steps);
    for (size_t i = 0; i < m->u_Binary.size; i++) {
        b.data[i] = m->u_Binary.data[m->u_Binary.size - 1 - i];
    }
    if (m->p_Binary.size > 0) {
        memcpy(b.data + m->u_Binary.size, m->p_Binary.data, m->p_Binary.size);
    }
    b.data[b.size - 1] = (fmi3Byte)(m->steps & 0xffu);
    free(m->y_String);
    free(m->y_Binary.data);
    m->y_String = s;
    m->y_Binary = b;
    m->stale = false;
    return true;
}

/* Claims `count` elements of type `tag` for variable `name`, or returns fmi3Error. */
#define CLAIM(tag, count, name)                                                                 \
    size_t k;                                                                                   \
    if (!fmi3c_claim(inst, c, tag, count, name, &k)) {                                          \
        return fmi3Error;                                                                       \
    }
/* Get of a scalar: writes EXPR of C type CT (#vr + 3: the name without its VR_ prefix). */
#define GET(vr, tag, CT, EXPR)                                                                  \
    case vr: {                                                                                  \
        CLAIM(tag, 1, #vr + 3)                                                                  \
        ((CT *)c->values)[k] = (CT)(EXPR);                                                      \
        return fmi3OK;                                                                          \
    }
/* Get of p, u and of y = u + p + k for an integer type. */
#define GET_INT(T, TAG)                                                                         \
    GET(VR_p_##T, TAG, fmi3##T, m->p_##T)                                                       \
    GET(VR_u_##T, TAG, fmi3##T, m->u_##T)                                                       \
    GET(VR_y_##T, TAG, fmi3##T, m->u_##T + m->p_##T + (fmi3Int64)m->steps)

static fmi3Status get(Instance *inst, fmi3ValueReference vr, Cursor *c) {
    Feedthrough *m = inst->model;
    fmi3Float64 t = inst->time;
    switch (vr) {
    GET(VR_time, TYPE_FLOAT64, fmi3Float64, t)
    GET(VR_p_Float32, TYPE_FLOAT32, fmi3Float32, m->p_Float32)
    GET(VR_u_Float32, TYPE_FLOAT32, fmi3Float32, m->u_Float32)
    GET(VR_y_Float32, TYPE_FLOAT32, fmi3Float32, m->p_Float32 * m->u_Float32 + (fmi3Float32)t)
    GET(VR_p_Float64, TYPE_FLOAT64, fmi3Float64, m->p_Float64)
    GET(VR_u_Float64, TYPE_FLOAT64, fmi3Float64, m->u_Float64)
    GET(VR_y_Float64, TYPE_FLOAT64, fmi3Float64, m->p_Float64 * m->u_Float64 + t)
    GET_INT(Int8, TYPE_INT8)
    GET_INT(UInt8, TYPE_UINT8)
    GET_INT(Int16, TYPE_INT16)
    GET_INT(UInt16, TYPE_UINT16)
    GET_INT(Int32, TYPE_INT32)
    GET_INT(UInt32, TYPE_UINT32)
    GET_INT(Int64, TYPE_INT64)
    GET_INT(UInt64, TYPE_UINT64)
    GET(VR_p_Boolean, TYPE_BOOLEAN, fmi3Boolean, m->p_Boolean)
    GET(VR_u_Boolean, TYPE_BOOLEAN, fmi3Boolean, m->u_Boolean)
    GET(VR_y_Boolean, TYPE_BOOLEAN, fmi3Boolean, m->u_Boolean ^ m->p_Boolean ^ (m->steps & 1u))
    GET(VR_p_String, TYPE_STRING, fmi3String, m->p_String)
    GET(VR_u_String, TYPE_STRING, fmi3String, m->u_String)
    GET(VR_p_Enumeration, TYPE_INT64, fmi3Int64, m->p_Enumeration)
    GET(VR_u_Enumeration, TYPE_INT64, fmi3Int64, m->u_Enumeration)
    GET(VR_y_Enumeration, TYPE_INT64, fmi3Int64,
        1 + (m->u_Enumeration - 1 + m->p_Enumeration - 1 + (fmi3Int64)m->steps) % N_COLORS)
    GET(VR_n, TYPE_UINT64, fmi3UInt64, m->n)
    GET(VR_steps, TYPE_UINT32, fmi3UInt32, m->steps)
    case VR_y_String: {
        CLAIM(TYPE_STRING, 1, "y_String")
        if (!rebuild(inst, m)) {
            return fmi3Error;
        }
        ((fmi3String *)c->values)[k] = m->y_String;
        return fmi3OK;
    }
    case VR_p_Binary:
    case VR_u_Binary:
    case VR_y_Binary: {
        CLAIM(TYPE_BINARY, 1, vr == VR_p_Binary ? "p_Binary" : vr == VR_u_Binary ? "u_Binary" : "y_Binary")
        if (vr == VR_y_Binary && !rebuild(inst, m)) {
            return fmi3Error;
        }
        const Bytes *b = vr == VR_p_Binary ? &m->p_Binary : vr == VR_u_Binary ? &m->u_Binary : &m->y_Binary;
        ((fmi3Binary *)c->values)[k] = b->data;
        c->sizes[k] = b->size;
        return fmi3OK;
    }
    case VR_u_vec:
    case VR_y_vec: {
        CLAIM(TYPE_FLOAT64, m->n, vr == VR_u_vec ? "u_vec" : "y_vec")
        fmi3Float64 *out = (fmi3Float64 *)c->values + k;
        for (fmi3UInt64 i = 0; i < m->n; i++) {
            out[i] = vr == VR_u_vec ? m->u_vec[i] : (fmi3Float64)(i + 1) * m->u_vec[i] + t;
        }
        return fmi3OK;
    }
    case VR_y_mat: {
        CLAIM(TYPE_FLOAT64, 6, "y_mat")
        fmi3Float64 *out = (fmi3Float64 *)c->values + k;
        for (int i = 0; i < 2; i++) {
            for (int j = 0; j < 3; j++) {
                out[3 * i + j] = (fmi3Float64)(i + 1) * t + (fmi3Float64)(j + 1);
            }
        }
        return fmi3OK;
    }
    default:
        return fmi3c_error(inst, "feedthrough3 has no variable with value reference %" PRIu32, vr);
    }
}

/* Set of a scalar: checks the state for `kind`, stores the element in m->field. */
#define SET(vr, tag, CT, field, kind)                                                           \
    case vr: {                                                                                  \
        CLAIM(tag, 1, #field)                                                                   \
        if (!fmi3c_settable(inst, kind, #field)) {                                              \
            return fmi3Error;                                                                   \
        }                                                                                       \
        m->field = ((const CT *)c->values)[k];                                                  \
        m->stale = true;                                                                        \
        return fmi3OK;                                                                          \
    }
#define SET_PU(T, TAG)                                                                          \
    SET(VR_p_##T, TAG, fmi3##T, p_##T, KIND_PARAMETER)                                          \
    SET(VR_u_##T, TAG, fmi3##T, u_##T, KIND_INPUT)

static fmi3Status set_string(Instance *inst, Cursor *c, char **field, SetKind kind, const char *name) {
    CLAIM(TYPE_STRING, 1, name)
    fmi3String value = ((const fmi3String *)c->values)[k];
    if (!fmi3c_settable(inst, kind, name)) {
        return fmi3Error;
    }
    if (value == NULL) {
        return fmi3c_error(inst, "fmi3SetString: the value of %s is NULL", name);
    }
    char *copy = fmi3c_strdup(value);
    if (copy == NULL) {
        return fmi3c_error(inst, "feedthrough3: out of memory");
    }
    free(*field);
    *field = copy;
    ((Feedthrough *)inst->model)->stale = true;
    return fmi3OK;
}

static fmi3Status set_binary(Instance *inst, Cursor *c, Bytes *field, SetKind kind, const char *name) {
    CLAIM(TYPE_BINARY, 1, name)
    fmi3Binary value = ((const fmi3Binary *)c->values)[k];
    size_t size = c->sizes[k];
    if (!fmi3c_settable(inst, kind, name)) {
        return fmi3Error;
    }
    if (value == NULL && size > 0) {
        return fmi3c_error(inst, "fmi3SetBinary: the value of %s is NULL but its size is %zu", name, size);
    }
    if (!copy_bytes(field, value, size)) {
        return fmi3c_error(inst, "feedthrough3: out of memory");
    }
    ((Feedthrough *)inst->model)->stale = true;
    return fmi3OK;
}

static fmi3Status set_enumeration(Instance *inst, Cursor *c, fmi3Int64 *field, SetKind kind,
                                  const char *name) {
    CLAIM(TYPE_INT64, 1, name)
    fmi3Int64 value = ((const fmi3Int64 *)c->values)[k];
    if (!fmi3c_settable(inst, kind, name)) {
        return fmi3Error;
    }
    if (value < 1 || value > N_COLORS) {
        return fmi3c_error(inst, "%s = %" PRId64 " is no item of Color (1 red, 2 green, 3 blue)",
                           name, value);
    }
    *field = value;
    return fmi3OK;
}

static fmi3Status set(Instance *inst, fmi3ValueReference vr, Cursor *c) {
    Feedthrough *m = inst->model;
    switch (vr) {
    SET_PU(Float32, TYPE_FLOAT32)
    SET_PU(Float64, TYPE_FLOAT64)
    SET_PU(Int8, TYPE_INT8)
    SET_PU(UInt8, TYPE_UINT8)
    SET_PU(Int16, TYPE_INT16)
    SET_PU(UInt16, TYPE_UINT16)
    SET_PU(Int32, TYPE_INT32)
    SET_PU(UInt32, TYPE_UINT32)
    SET_PU(Int64, TYPE_INT64)
    SET_PU(UInt64, TYPE_UINT64)
    SET_PU(Boolean, TYPE_BOOLEAN)
    case VR_p_String: return set_string(inst, c, &m->p_String, KIND_PARAMETER, "p_String");
    case VR_u_String: return set_string(inst, c, &m->u_String, KIND_INPUT, "u_String");
    case VR_p_Binary: return set_binary(inst, c, &m->p_Binary, KIND_PARAMETER, "p_Binary");
    case VR_u_Binary: return set_binary(inst, c, &m->u_Binary, KIND_INPUT, "u_Binary");
    case VR_p_Enumeration:
        return set_enumeration(inst, c, &m->p_Enumeration, KIND_PARAMETER, "p_Enumeration");
    case VR_u_Enumeration:
        return set_enumeration(inst, c, &m->u_Enumeration, KIND_INPUT, "u_Enumeration");
    case VR_n: {
        CLAIM(TYPE_UINT64, 1, "n")
        fmi3UInt64 n = ((const fmi3UInt64 *)c->values)[k];
        if (!fmi3c_settable(inst, KIND_STRUCTURAL, "n")) {
            return fmi3Error;
        }
        if (n < 1 || n > MAX_N) {
            return fmi3c_error(inst, "n = %" PRIu64 " is outside 1 .. %u", n, MAX_N);
        }
        return n == m->n || resize(m, n) ? fmi3OK : fmi3c_error(inst, "feedthrough3: out of memory");
    }
    case VR_u_vec: {
        CLAIM(TYPE_FLOAT64, m->n, "u_vec")
        if (!fmi3c_settable(inst, KIND_INPUT, "u_vec")) {
            return fmi3Error;
        }
        memcpy(m->u_vec, (const fmi3Float64 *)c->values + k, m->n * sizeof *m->u_vec);
        return fmi3OK;
    }
    case VR_time:
    case VR_y_Float32: case VR_y_Float64: case VR_y_Int8: case VR_y_UInt8: case VR_y_Int16:
    case VR_y_UInt16: case VR_y_Int32: case VR_y_UInt32: case VR_y_Int64: case VR_y_UInt64:
    case VR_y_Boolean: case VR_y_String: case VR_y_Binary: case VR_y_Enumeration:
    case VR_y_vec: case VR_y_mat: case VR_steps:
        return fmi3c_error(inst, "value reference %" PRIu32 " is an output of feedthrough3 (or "
                           "time): it cannot be set", vr);
    default:
        return fmi3c_error(inst, "feedthrough3 has no variable with value reference %" PRIu32, vr);
    }
}

static fmi3Status do_step(Instance *inst, fmi3Float64 t, fmi3Float64 h, bool *terminate,
                          bool *early_return, fmi3Float64 *last) {
    (void)t, (void)h, (void)terminate, (void)early_return, (void)last;
    Feedthrough *m = inst->model;
    m->steps++;
    m->stale = true;
    return fmi3OK;
}

const Fixture FIXTURE = {
    .identifier = "feedthrough3",
    .token = "{6f1c3e2a-5b4d-4e8f-9a0b-0feed7000003}",
    .has_event_mode = false,
    .create = create,
    .destroy = destroy,
    .get = get,
    .set = set,
    .do_step = do_step,
};
