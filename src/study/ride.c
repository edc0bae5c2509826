/* ride.c: road-input ride analysis and the Den Hartog damper on the study's vehicle. */
#include "study/ride.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* Why a linear random-vibration analysis does not apply, or NULL if it does. */
static const char *ride_obstacle(const stv_modal *md)
{
    if (md->flags & STV_MODAL_UNSTABLE)
        return "the vehicle is unstable: no stationary response to a road";
    if (md->flags & STV_MODAL_UNDAMPED)
        return "an undamped mode makes the RMS response to a road unbounded";
    if (md->flags & STV_MODAL_RIGID)
        return "a rigid-body mode: the body has no static position on the road";
    return NULL;
}

int stv_ride_band_check(const stv_modal *md, double f_min, double f_max, char *note, size_t n)
{
    int count = 0;
    size_t used = 0;
    if (n) note[0] = '\0';
    for (int k = 0; k < md->nmodes; k++) {
        const stv_pole *p = stv_modal_mode(md, k);
        const double f = p->wn / (2 * M_PI);
        if ((p->kind != STV_COORD_BOUNCE && p->kind != STV_COORD_PITCH) ||
            (f >= f_min && f <= f_max))
            continue;
        if (used < n)
            used += (size_t)snprintf(note + used, n - used, "%smode %d (%s, %.3g Hz)",
                                     count ? ", " : "", k + 1, stv_mode_kind_name(p->kind), f);
        count++;
    }
    if (count && used < n)
        snprintf(note + used, n - used, " outside the band %g-%g Hz: its resonance is not counted",
                 f_min, f_max);
    return count;
}

void stv__ride_band_note(const stv_study *s, char *note, size_t n)
{
    if (n) note[0] = '\0';
    if (!ride_obstacle(&s->modal))
        stv_ride_band_check(&s->modal, s->cfg.road.f_min, s->cfg.road.f_max, note, n);
}

int stv__ride_run(stv_study *s, stv_error *err)
{
    stv_ride *r = &s->ride;
    memset(r, 0, sizeof *r);
    const stv_config *c = &s->cfg;
    const char *why = ride_obstacle(&s->modal);
    if (why) {
        snprintf(r->note, sizeof r->note, "%s", why);
        return 0;
    }
    r->road = (stv_road_case){
        .road_class = c->road.road_class,
        .speed = c->road.speeds[0],
        .wheelbase = c->road.wheelbase,
        .rider_position = c->road.rider_position,
        .f_min = c->road.f_min,
        .f_max = c->road.f_max,
    };
    for (int i = 0; i < STV_RIDE_SPEEDS; i++) r->speeds[i] = i + 1.0;
    int rc = stv_road_response_compute(&c->vehicle, NULL, &r->road, &r->response, err);
    /* Each configured speed's a_w and strokes: what a reviewer reads first. */
    for (int i = 0; !rc && i < c->road.nspeeds; i++) {
        stv_road_case at = r->road;
        at.speed = c->road.speeds[i];
        double rms[STV_ROAD_NOUT];
        rc = stv_road_rms(&c->vehicle, NULL, &at, rms, &r->speed_aw[i], err);
        r->speed_stroke[i][0] = rms[STV_ROAD_STROKE_FRONT];
        r->speed_stroke[i][1] = rms[STV_ROAD_STROKE_REAR];
    }
    if (!rc)
        rc = stv_road_sweep_compute(&c->vehicle, NULL, &r->road, r->speeds, STV_RIDE_SPEEDS,
                                    &r->sweep, err);
    /* The damped absorber of the thesis's conclusion: the study's absorber mass
     * and position, Den Hartog's tuning on the first mode. */
    if (!rc && s->absorber.mass > 0) {
        rc = stv_absorber_compare(&c->vehicle, c->excitation.force, s->absorber.mass,
                                  s->absorber.position, s->omega, 0, s->wmax,
                                  (size_t)c->frequency.points, &r->absorber_cmp, err);
        /* No tuning exists (the absorber sits at a node of mode 1, say): the
         * rest of the ride analysis stands; the report says why. */
        if (rc == STV_ERR_NUMERIC) {
            snprintf(r->tmd_note, sizeof r->tmd_note, "no tuned mass damper: %.170s",
                     err ? err->msg : "");
            stv_absorber_comparison_free(&r->absorber_cmp);
            if (err) memset(err, 0, sizeof *err);
            rc = 0;
        } else if (!rc)
            rc = stv_road_response_compute(&c->vehicle, &r->absorber_cmp.tuned.absorber, &r->road,
                                           &r->response_tmd, err);
    }
    if (rc) {
        stv_error_wrap(err, "ride analysis");
        stv__ride_free(r);
        return rc;
    }
    /* Static loads, and the 3σ flags (a Gaussian response exceeds 3σ 0.3 % of the time). */
    const stv_vehicle *v = &c->vehicle;
    stv_road_static_loads(v, NULL, &r->statics);
    const double travel[2] = {v->front_travel, v->rear_travel};
    for (int i = 0; i < 2; i++) {
        r->lift_off[i] = 3 * r->response.rms[STV_ROAD_TYRE_FRONT + i] > r->statics.wheel_load[i];
        r->over_travel[i] =
            travel[i] > 0 && 3 * r->response.rms[STV_ROAD_STROKE_FRONT + i] > travel[i];
    }
    stv__ride_band_note(s, r->band_note, sizeof r->band_note);
    r->ok = 1;
    return 0;
}

void stv__ride_free(stv_ride *r)
{
    if (!r) return;
    stv_road_response_free(&r->response);
    stv_road_response_free(&r->response_tmd);
    stv_road_sweep_free(&r->sweep);
    stv_absorber_comparison_free(&r->absorber_cmp);
    memset(r, 0, sizeof *r);
}

extern const char *const stv__vehicles_text[], *const stv__vehicles_file[];
extern const size_t stv__vehicles_count;

static int same_vehicle(const stv_vehicle *a, const stv_vehicle *b)
{
    return !strcmp(a->name, b->name) && a->mass == b->mass &&
           a->pitch_inertia == b->pitch_inertia && a->front_stiffness == b->front_stiffness &&
           a->rear_stiffness == b->rear_stiffness;
}

static int add_reference(stv_study *s, const char *file, const stv_config *rc_cfg, stv_error *err)
{
    if (s->nreferences >= STV_MAX_REFERENCES || same_vehicle(&rc_cfg->vehicle, &s->cfg.vehicle))
        return 0;
    stv_reference *ref = &s->reference[s->nreferences];
    memset(ref, 0, sizeof *ref);
    snprintf(ref->file, sizeof ref->file, "%s", file);
    ref->cfg = *rc_cfg;
    stv_model m;
    stv_model_vehicle(&m, &ref->cfg.vehicle, s->cfg.excitation.force);
    int rc = stv_modal_analyze(&m, &ref->modal, err);
    if (rc) return rc;
    /* Both vehicles on the study's road and speed, each with its own rider
     * position and wheelbase. */
    stv_road_case road = s->ride.road;
    road.wheelbase = ref->cfg.road.wheelbase;
    road.rider_position = ref->cfg.road.rider_position;
    ref->rms_wk = NAN;
    for (int k = 0; k < STV_ROAD_NOUT; k++) ref->rms[k] = NAN;
    if (s->ride.ok && !ride_obstacle(&ref->modal) &&
        (rc = stv_road_rms(&ref->cfg.vehicle, NULL, &road, ref->rms, &ref->rms_wk, err)))
        return rc;
    s->nreferences++;
    return 0;
}

/* Every number of the in-plane vehicle is the thesis's (the name may differ):
 * a compiled-in file that describes no suspension of its own, such as the
 * out-of-plane-only benchmark bicycle, would repeat the thesis's row. */
static int in_plane_is_thesis(const stv_vehicle *v)
{
    const stv_vehicle t = stv_vehicle_thesis();
    const double a[] = {v->mass,
                        v->pitch_inertia,
                        v->cg_to_front,
                        v->cg_to_rear,
                        v->front_stiffness,
                        v->rear_stiffness,
                        v->front_damping,
                        v->rear_damping,
                        v->front_unsprung_mass,
                        v->rear_unsprung_mass,
                        v->front_tyre_stiffness,
                        v->rear_tyre_stiffness,
                        v->front_tyre_damping,
                        v->rear_tyre_damping,
                        v->front_travel,
                        v->rear_travel};
    const double b[] = {t.mass,
                        t.pitch_inertia,
                        t.cg_to_front,
                        t.cg_to_rear,
                        t.front_stiffness,
                        t.rear_stiffness,
                        t.front_damping,
                        t.rear_damping,
                        t.front_unsprung_mass,
                        t.rear_unsprung_mass,
                        t.front_tyre_stiffness,
                        t.rear_tyre_stiffness,
                        t.front_tyre_damping,
                        t.rear_tyre_damping,
                        t.front_travel,
                        t.rear_travel};
    return !memcmp(a, b, sizeof a);
}

int stv__references_run(stv_study *s, stv_error *err)
{
    stv_config cfg;
    stv_config_default(&cfg);
    snprintf(cfg.source, sizeof cfg.source, "(built-in thesis case)");
    int rc = add_reference(s, "(built-in thesis case)", &cfg, err);
    for (size_t i = 0; !rc && i < stv__vehicles_count; i++) {
        const char *text = stv__vehicles_text[i];
        if ((rc = stv_config_parse(&cfg, text, strlen(text), stv__vehicles_file[i], err))) break;
        if (!in_plane_is_thesis(&cfg.vehicle))
            rc = add_reference(s, stv__vehicles_file[i], &cfg, err);
    }
    if (rc) stv_error_wrap(err, "reference vehicles");
    return rc;
}
