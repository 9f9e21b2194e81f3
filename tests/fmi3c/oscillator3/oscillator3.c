/*
 * oscillator3: the harmonic oscillator x'' = -omega^2 x, x(t0) = x0, x'(t0) = v0, integrated
 * inside fmi3DoStep by the classical Runge-Kutta method (RK4; Hairer, Norsett & Wanner,
 * Solving ODEs I, section II.1, table 1.2) with the fixed internal step DT = 0.01 s: a
 * communication step of length H takes floor(H / DT) steps of DT and one last step of the
 * remainder when it is not a multiple. Outputs x [m], v [m/s], the energy per unit mass
 * E = (v^2 + omega^2 x^2) / 2 [J/kg] and x as Float32. At t = stop_at the FMU ends the
 * simulation (terminateSimulation, lastSuccessfulTime = stop_at). The FMU state (get, set,
 * free) is supported; serialization is not.
 */
#include "../fmi3c_core.h"

#include <inttypes.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { VR_time, VR_omega, VR_x0, VR_v0, VR_stop_at, VR_x, VR_v, VR_energy, VR_x_f32 };

/* fixedInternalStepSize of modelDescription.xml [s]. */
#define DT 0.01

typedef struct {
    fmi3Float64 omega, x0, v0, stop_at; /* parameters [rad/s], [m], [m/s], [s] */
    fmi3Float64 x, v;                   /* state [m], [m/s] */
    bool ended;                         /* stop_at reached: no more steps */
} Oscillator;

static void *create(Instance *inst) {
    Oscillator *m = calloc(1, sizeof *m);
    if (m == NULL) {
        fmi3c_error(inst, "oscillator3: out of memory");
        return NULL;
    }
    m->omega = 2.0;
    m->x0 = m->x = 1.0;
    m->v0 = m->v = 0.0;
    m->stop_at = 1e9;
    return m;
}

static void destroy(void *model) { free(model); }

/* One RK4 step of length h of (x, v)' = (v, -omega^2 x). */
static void rk4(Oscillator *m, fmi3Float64 h) {
    fmi3Float64 w2 = m->omega * m->omega, x = m->x, v = m->v;
    fmi3Float64 k1x = v, k1v = -w2 * x;
    fmi3Float64 k2x = v + 0.5 * h * k1v, k2v = -w2 * (x + 0.5 * h * k1x);
    fmi3Float64 k3x = v + 0.5 * h * k2v, k3v = -w2 * (x + 0.5 * h * k2x);
    fmi3Float64 k4x = v + h * k3v, k4v = -w2 * (x + h * k3x);
    m->x = x + h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
    m->v = v + h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
}

/* Integrates over `span` seconds: whole internal steps of DT, then the remainder (a
 * remainder below 1e-9 DT is rounding of a whole multiple and is not taken). */
static void advance(Oscillator *m, fmi3Float64 span) {
    fmi3Float64 whole = floor(span / DT + 1e-9);
    for (long i = 0; i < (long)whole; i++) {
        rk4(m, DT);
    }
    fmi3Float64 rest = span - whole * DT;
    if (rest > 1e-9 * DT) {
        rk4(m, rest);
    }
}

static fmi3Status do_step(Instance *inst, fmi3Float64 t, fmi3Float64 h, bool *terminate,
                          bool *early_return, fmi3Float64 *last) {
    Oscillator *m = inst->model;
    if (m->ended) {
        return fmi3c_error(inst, "fmi3DoStep at t = %.17g: the simulation ended at stop_at = %.17g",
                           t, m->stop_at);
    }
    if (m->stop_at < t + h) {
        fmi3Float64 end = fmax(m->stop_at, t);
        advance(m, end - t);
        m->ended = true;
        *terminate = true;
        *early_return = inst->early_return_allowed;
        *last = end;
        fmi3c_log(inst, fmi3OK, "stop_at = %.17g reached: simulation ends", end);
        return fmi3OK;
    }
    advance(m, h);
    if (m->stop_at == t + h) {
        m->ended = true;
        *terminate = true;
    }
    return fmi3OK;
}

static fmi3Status get(Instance *inst, fmi3ValueReference vr, Cursor *c) {
    const Oscillator *m = inst->model;
    size_t k;
    if (vr == VR_x_f32) {
        if (!fmi3c_claim(inst, c, TYPE_FLOAT32, 1, "x_f32", &k)) {
            return fmi3Error;
        }
        ((fmi3Float32 *)c->values)[k] = (fmi3Float32)m->x;
        return fmi3OK;
    }
    fmi3Float64 value;
    switch (vr) {
    case VR_time: value = inst->time; break;
    case VR_omega: value = m->omega; break;
    case VR_x0: value = m->x0; break;
    case VR_v0: value = m->v0; break;
    case VR_stop_at: value = m->stop_at; break;
    case VR_x: value = m->x; break;
    case VR_v: value = m->v; break;
    case VR_energy: value = 0.5 * (m->v * m->v + m->omega * m->omega * m->x * m->x); break;
    default:
        return fmi3c_error(inst, "oscillator3 has no variable with value reference %" PRIu32, vr);
    }
    if (!fmi3c_claim(inst, c, TYPE_FLOAT64, 1, "a Float64 variable of oscillator3", &k)) {
        return fmi3Error;
    }
    ((fmi3Float64 *)c->values)[k] = value;
    return fmi3OK;
}

static fmi3Status set(Instance *inst, fmi3ValueReference vr, Cursor *c) {
    Oscillator *m = inst->model;
    static const char *const NAMES[] = {"time", "omega", "x0", "v0", "stop_at"};
    if (vr < VR_omega || vr > VR_stop_at) {
        return fmi3c_error(inst, "value reference %" PRIu32 " of oscillator3 is no parameter: "
                           "only omega (1), x0 (2), v0 (3) and stop_at (4) can be set", vr);
    }
    size_t k;
    if (!fmi3c_claim(inst, c, TYPE_FLOAT64, 1, NAMES[vr], &k) ||
        !fmi3c_settable(inst, KIND_PARAMETER, NAMES[vr])) {
        return fmi3Error;
    }
    fmi3Float64 value = ((const fmi3Float64 *)c->values)[k];
    if (!isfinite(value) || (vr == VR_omega && value < 0.0)) {
        return fmi3c_error(inst, "%s = %g: must be finite%s", NAMES[vr], value,
                           vr == VR_omega ? " and >= 0" : "");
    }
    switch (vr) {
    case VR_omega: m->omega = value; break;
    case VR_x0: m->x0 = m->x = value; break;
    case VR_v0: m->v0 = m->v = value; break;
    default: m->stop_at = value; break;
    }
    return fmi3OK;
}

static void *save(Instance *inst) {
    Oscillator *copy = malloc(sizeof *copy);
    if (copy != NULL) {
        memcpy(copy, inst->model, sizeof *copy);
    }
    return copy;
}

static void restore(Instance *inst, const void *saved) {
    memcpy(inst->model, saved, sizeof(Oscillator));
}

const Fixture FIXTURE = {
    .identifier = "oscillator3",
    .token = "{2d9b7c41-8e3a-4f5c-b6d2-05c111a70003}",
    .has_event_mode = false,
    .create = create,
    .destroy = destroy,
    .get = get,
    .set = set,
    .do_step = do_step,
    .save = save,
    .restore = restore,
    .free_saved = free,
};
