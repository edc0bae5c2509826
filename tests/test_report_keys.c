/* test_report_keys.c: the key-results rows against computations of their own: roots of the
 * characteristic polynomial, a direct complex solve at the peaks, road RMS at each speed. */
#include <complex.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "report/key_results.h"
#include "stv/road.h"
#include "stv/study.h"
#include "stv/thesis_check.h"

static const stv__key_row *find(const stv__key_rows *k, const char *id)
{
    for (int i = 0; i < k->n; i++)
        if (!strcmp(k->row[i].id, id)) return &k->row[i];
    return NULL;
}

/* det(M s² + C s + K) of the 2-DOF model from the config's parts. */
static double complex char_poly(const stv_vehicle *v, double complex s)
{
    const double a = v->cg_to_front, b = v->cg_to_rear;
    const double k11 = v->front_stiffness + v->rear_stiffness;
    const double k12 = -a * v->front_stiffness + b * v->rear_stiffness;
    const double k22 = a * a * v->front_stiffness + b * b * v->rear_stiffness;
    const double c11 = v->front_damping + v->rear_damping;
    const double c12 = -a * v->front_damping + b * v->rear_damping;
    const double c22 = a * a * v->front_damping + b * b * v->rear_damping;
    const double complex d11 = v->mass * s * s + c11 * s + k11;
    const double complex d22 = v->pitch_inertia * s * s + c22 * s + k22;
    const double complex d12 = c12 * s + k12;
    return d11 * d22 - d12 * d12;
}

/* |X| of coordinate j (0 bounce, 1 pitch) under F0 at the CG, by Cramer's rule. */
static double amplitude(const stv_vehicle *v, double force, double w, int j)
{
    const double complex s = I * w;
    const double a = v->cg_to_front, b = v->cg_to_rear;
    const double complex d22 = v->pitch_inertia * s * s +
                               (a * a * v->front_damping + b * b * v->rear_damping) * s +
                               a * a * v->front_stiffness + b * b * v->rear_stiffness;
    const double complex d12 = (-a * v->front_damping + b * v->rear_damping) * s +
                               (-a * v->front_stiffness + b * v->rear_stiffness);
    const double complex det = char_poly(v, s);
    return cabs((j == 0 ? d22 : -d12) * force / det);
}

static void rows_of(const stv_config *cfg, stv__key_rows *k, stv_study *s)
{
    stv_error err = {0};
    CHECK_MSG(stv_study_run(cfg, s, &err) == 0, "%s", err.msg);
    stv_check chk;
    stv_thesis_check(s, &chk);
    stv_report_input in = {.study = s, .check = &chk};
    stv__key_results(&in, k);
}

static void mode_rows_should_be_roots_of_the_characteristic_polynomial(void)
{
    stv_config cfg;
    stv_config_default(&cfg);
    cfg.frequency.unit = STV_UNIT_HZ; /* the box follows [frequency] unit */
    stv_study s;
    stv__key_rows k;
    rows_of(&cfg, &k, &s);
    for (int m = 1; m <= 2; m++) {
        char id[32];
        snprintf(id, sizeof id, "mode%d-f", m);
        const stv__key_row *f = find(&k, id);
        snprintf(id, sizeof id, "mode%d-zeta", m);
        const stv__key_row *z = find(&k, id);
        CHECK(f && z);
        if (!f || !z) continue;
        CHECK(!strcmp(f->unit, "Hz"));
        const double wn = 2 * M_PI * f->value, zeta = z->value;
        const double complex root = wn * (-zeta + I * sqrt(1 - zeta * zeta));
        /* scale: the polynomial's size at |s| = wn, from its leading term */
        const double scale = cfg.vehicle.mass * cfg.vehicle.pitch_inertia * pow(wn, 4);
        CHECK_MSG(cabs(char_poly(&cfg.vehicle, root)) < 1e-9 * scale, "mode %d: |p(s)| = %g", m,
                  cabs(char_poly(&cfg.vehicle, root)));
    }
    stv_study_free(&s);
}

static void peak_rows_should_be_maxima_of_a_direct_solve(void)
{
    stv_config cfg;
    stv_config_default(&cfg);
    stv_study s;
    stv__key_rows k;
    rows_of(&cfg, &k, &s);
    static const char *const id[2] = {"peak-bounce", "peak-pitch"};
    for (int j = 0; j < 2; j++) {
        const stv__key_row *r = find(&k, id[j]);
        CHECK(r);
        if (!r) continue;
        double w = NAN;
        CHECK(sscanf(r->note, "at %lf rad/s", &w) == 1); /* 4 digits: the peak is flat there */
        const double x = amplitude(&cfg.vehicle, cfg.excitation.force, w, j); /* m, rad */
        CHECK_REL(r->value, x, 1e-4);
        /* the global maximum over a fine scan of the axis */
        double best = 0;
        for (int i = 1; i <= 20000; i++)
            best = fmax(best, amplitude(&cfg.vehicle, cfg.excitation.force, i * s.wmax / 20000, j));
        CHECK_REL(r->value, best, 1e-5);
    }
    stv_study_free(&s);
}

static void ride_rows_should_hold_each_speed_and_the_worst_stroke(void)
{
    stv_config cfg;
    stv_config_default(&cfg);
    cfg.road.nspeeds = 3;
    cfg.road.speeds[0] = 8, cfg.road.speeds[1] = 22.5, cfg.road.speeds[2] = 35;
    for (int i = 0; i < 3; i++) cfg.road.speed_weights[i] = 1;
    stv_study s;
    stv__key_rows k;
    rows_of(&cfg, &k, &s);
    double worst[2] = {0, 0};
    for (int i = 0; i < 3; i++) {
        stv_road_case rc = {.road_class = cfg.road.road_class,
                            .speed = cfg.road.speeds[i],
                            .wheelbase = cfg.road.wheelbase,
                            .rider_position = cfg.road.rider_position,
                            .f_min = cfg.road.f_min,
                            .f_max = cfg.road.f_max};
        double rms[STV_ROAD_NOUT], aw = NAN;
        stv_error err = {0};
        CHECK(stv_road_rms(&cfg.vehicle, NULL, &rc, rms, &aw, &err) == 0);
        char id[32];
        snprintf(id, sizeof id, "aw-%g", cfg.road.speeds[i]);
        const stv__key_row *r = find(&k, id);
        CHECK_MSG(r != NULL, "no row %s", id);
        if (r) {
            CHECK_REL(r->value, aw, 1e-12);
            CHECK_STR_CONTAINS(r->note, stv_comfort_reaction(aw));
        }
        worst[0] = fmax(worst[0], rms[STV_ROAD_STROKE_FRONT]);
        worst[1] = fmax(worst[1], rms[STV_ROAD_STROKE_REAR]);
    }
    const stv__key_row *f = find(&k, "stroke-margin-front"), *b = find(&k, "stroke-margin-rear");
    CHECK(f && b);
    if (f && b) {
        CHECK_REL(f->value, (cfg.optimize.stroke_limit - worst[0]) * 1e3, 1e-12);
        CHECK_REL(b->value, (cfg.optimize.stroke_limit - worst[1]) * 1e3, 1e-12);
        CHECK(!strcmp(f->cls, f->value < 0 ? "fail" : "pass"));
    }
    /* every row links somewhere; rows of a group follow each other */
    for (int i = 0; i < k.n; i++) {
        CHECK_MSG(k.row[i].href && k.row[i].href[0] == '#', "%s has no link", k.row[i].id);
        for (int j = i + 2; j < k.n; j++)
            if (!strcmp(k.row[j].group, k.row[i].group))
                CHECK_MSG(!strcmp(k.row[j - 1].group, k.row[i].group), "group %s split",
                          k.row[i].group);
    }
    stv_study_free(&s);
}

static void an_unstable_vehicle_should_say_not_analysed_and_warn(void)
{
    stv_config cfg;
    stv_config_default(&cfg);
    cfg.vehicle.rear_stiffness = -3000;
    stv_study s;
    stv__key_rows k;
    rows_of(&cfg, &k, &s);
    const stv__key_row *aw = find(&k, "aw"), *w = find(&k, "warnings");
    CHECK(aw && !strcmp(aw->text, "not analysed") && !strcmp(aw->cls, "na"));
    CHECK(w && !strcmp(w->cls, "fail"));
    CHECK(!find(&k, "stroke-margin-front"));
    char buf[160];
    if (aw) {
        stv__key_value_text(aw, buf, sizeof buf);
        CHECK(!strcmp(buf, "not analysed"));
    }
    stv_study_free(&s);
}

int main(void)
{
    stv_gsl_quiet();
    RUN(mode_rows_should_be_roots_of_the_characteristic_polynomial);
    RUN(peak_rows_should_be_maxima_of_a_direct_solve);
    RUN(ride_rows_should_hold_each_speed_and_the_worst_stroke);
    RUN(an_unstable_vehicle_should_say_not_analysed_and_warn);
    return check_finish();
}
