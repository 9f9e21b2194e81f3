/*
 * clocked3: a sample-and-hold with event mode (hasEventMode="true") and a triggered input
 * clock `tick`: each tick, set by fmi3SetClock in Event Mode and processed by
 * fmi3UpdateDiscreteStates, samples the input u into the clocked output held and counts
 * itself in the clocked output ticks. Between ticks fmi3DoStep changes nothing.
 */
#include "../fmi3c_core.h"

#include <inttypes.h>
#include <stdlib.h>

enum { VR_time, VR_tick, VR_u, VR_held, VR_ticks };

typedef struct {
    fmi3Float64 u;     /* input [1] */
    fmi3Float64 held;  /* u at the last tick [1] */
    fmi3Int32 ticks;   /* ticks so far */
    bool tick_active;  /* tick set and not yet processed */
} Clocked;

static void *create(Instance *inst) {
    Clocked *m = calloc(1, sizeof *m);
    if (m == NULL) {
        fmi3c_error(inst, "clocked3: out of memory");
    }
    return m;
}

static void destroy(void *model) { free(model); }

static fmi3Status get(Instance *inst, fmi3ValueReference vr, Cursor *c) {
    const Clocked *m = inst->model;
    size_t k;
    if (vr == VR_ticks) {
        if (!fmi3c_claim(inst, c, TYPE_INT32, 1, "ticks", &k)) {
            return fmi3Error;
        }
        ((fmi3Int32 *)c->values)[k] = m->ticks;
        return fmi3OK;
    }
    if (vr != VR_time && vr != VR_u && vr != VR_held) {
        return fmi3c_error(inst, "clocked3 has no Float64 or Int32 variable with value reference %"
                           PRIu32 " (the clock tick is set with fmi3SetClock)", vr);
    }
    if (!fmi3c_claim(inst, c, TYPE_FLOAT64, 1, vr == VR_u ? "u" : vr == VR_held ? "held" : "time", &k)) {
        return fmi3Error;
    }
    ((fmi3Float64 *)c->values)[k] = vr == VR_u ? m->u : vr == VR_held ? m->held : inst->time;
    return fmi3OK;
}

static fmi3Status set(Instance *inst, fmi3ValueReference vr, Cursor *c) {
    Clocked *m = inst->model;
    size_t k;
    if (vr != VR_u) {
        return fmi3c_error(inst, "value reference %" PRIu32 " of clocked3 cannot be set with "
                           "fmi3Set*: only the input u (2) can", vr);
    }
    if (!fmi3c_claim(inst, c, TYPE_FLOAT64, 1, "u", &k) || !fmi3c_settable(inst, KIND_INPUT, "u")) {
        return fmi3Error;
    }
    m->u = ((const fmi3Float64 *)c->values)[k];
    return fmi3OK;
}

static fmi3Status set_clock(Instance *inst, fmi3ValueReference vr, bool active) {
    if (vr != VR_tick) {
        return fmi3c_error(inst, "value reference %" PRIu32 " of clocked3 is no clock: the input "
                           "clock is tick (1)", vr);
    }
    ((Clocked *)inst->model)->tick_active = active;
    return fmi3OK;
}

static fmi3Status update_discrete_states(Instance *inst, bool *needs_update, bool *terminate) {
    Clocked *m = inst->model;
    if (m->tick_active) {
        m->held = m->u;
        m->ticks++;
        m->tick_active = false;
        fmi3c_log(inst, fmi3OK, "tick %" PRId32 " at t = %.17g: held = %.17g", m->ticks,
                  inst->time, m->held);
    }
    *needs_update = false;
    *terminate = false;
    return fmi3OK;
}

static fmi3Status do_step(Instance *inst, fmi3Float64 t, fmi3Float64 h, bool *terminate,
                          bool *early_return, fmi3Float64 *last) {
    (void)t, (void)h, (void)terminate, (void)early_return, (void)last;
    if (((const Clocked *)inst->model)->tick_active) {
        return fmi3c_error(inst, "fmi3DoStep: the tick set in Event Mode was not processed by "
                           "fmi3UpdateDiscreteStates");
    }
    return fmi3OK;
}

const Fixture FIXTURE = {
    .identifier = "clocked3",
    .token = "{9a4e2f10-3c7b-4d1e-8f5a-0c10c4ed0003}",
    .has_event_mode = true,
    .create = create,
    .destroy = destroy,
    .get = get,
    .set = set,
    .do_step = do_step,
    .set_clock = set_clock,
    .update_discrete_states = update_discrete_states,
};
