/* test_compare.c: the rows of `stv compare` in-process: the study-file keys that differ, the
 * key results of two lists paired by id (a row one side lacks shown as "—"), the ranking by
 * |Δ%| computed here from the values, and a frequency in the other unit converted. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "report/compare.h"

static stv__key_row *row(stv__key_rows *k, const char *group, const char *id, double value,
                         const char *unit, const char *text)
{
    stv__key_row *r = &k->row[k->n++];
    memset(r, 0, sizeof *r);
    snprintf(r->id, sizeof r->id, "%s", id);
    snprintf(r->group, sizeof r->group, "%s", group);
    snprintf(r->label, sizeof r->label, "label of %s", id);
    snprintf(r->unit, sizeof r->unit, "%s", unit);
    snprintf(r->text, sizeof r->text, "%s", text ? text : "");
    r->value = value;
    r->sig = 4;
    return r;
}

static const stv__cmp_row *find(const stv__compare *c, const char *id, int *index)
{
    for (int i = 0; i < c->nrows; i++)
        if (!strcmp(c->rows[i].id, id)) {
            if (index) *index = i;
            return &c->rows[i];
        }
    return NULL;
}

static void inputs_are_the_keys_that_differ(void)
{
    static stv__compare c;
    stv_config a, b;
    stv_config_default(&a);
    stv_config_default(&b);
    stv__key_rows none = {0};
    CHECK(stv__compare_build(&a, &b, &none, &none, &c, NULL) == 0);
    CHECK(c.ninputs == 0 && c.nrows == 0 && c.nchanged == 0);

    b.vehicle.rear_damping *= 1.5; /* +50 % */
    b.vehicle.mass *= 0.9;         /* −10 % */
    b.road.road_class = 'D';       /* words */
    CHECK(stv__compare_build(&a, &b, &none, &none, &c, NULL) == 0);
    CHECK(c.ninputs == 3);
    if (c.ninputs != 3) return;
    /* Ranked: |+50 %| before |−10 %|, the class (no relative size) last. */
    CHECK(!strcmp(c.inputs[0].id, "vehicle.rear_damping"));
    CHECK(!strcmp(c.inputs[1].id, "vehicle.mass"));
    CHECK(!strcmp(c.inputs[2].id, "road.class"));
    CHECK_REL(c.inputs[0].rel, 0.5, 1e-12);
    CHECK_REL(c.inputs[1].delta, -0.1 * a.vehicle.mass, 1e-12);
    CHECK(!strcmp(c.inputs[0].unit, "N s/m"));
    CHECK(!strcmp(c.inputs[2].text[0], "C") && !strcmp(c.inputs[2].text[1], "D"));
    CHECK(isnan(c.inputs[2].delta) && c.inputs[2].changed);

    /* A key only one file gives (the wheels of a 4-DOF vehicle): "—" on the other side. */
    b = a;
    b.vehicle.front_unsprung_mass = 15;
    CHECK(stv__compare_build(&a, &b, &none, &none, &c, NULL) == 0);
    CHECK(c.ninputs == 1 && !c.inputs[0].has[0] && c.inputs[0].has[1]);
    CHECK(!strcmp(c.inputs[0].text[0], "—") && c.inputs[0].changed);
}

static void rows_pair_by_id_and_rank_by_size(void)
{
    static stv__compare c;
    static stv__key_rows kb, kp;
    stv_config a;
    stv_config_default(&a);
    kb.n = kp.n = 0;
    /* Base: 2 modes; proposal: 3 (a wheel hop), a stability speed (a detail row), and a
     * group of its own. */
    row(&kb, "Modes", "mode1-f", 2.0, "rad/s", NULL);
    row(&kb, "Modes", "mode2-f", 3.0, "rad/s", NULL);
    row(&kb, "Peaks", "peak", 10.0, "mm", NULL);
    row(&kb, "Peaks", "same", 7.0, "mm", NULL);
    row(&kb, "Verdicts", "check", NAN, "", "✓ 15 of 15");
    row(&kp, "Modes", "mode1-f", 2.2, "rad/s", NULL);  /* +10 % */
    row(&kp, "Modes", "mode2-f", 2.4, "rad/s", NULL);  /* −20 % */
    row(&kp, "Modes", "mode3-f", 90.0, "rad/s", NULL); /* proposal only */
    row(&kp, "Peaks", "peak", 10.5, "mm", NULL);       /* +5 % */
    row(&kp, "Peaks", "same", 7.0, "mm", NULL);
    row(&kp, "Verdicts", "check", NAN, "", "n/a");
    row(&kp, "Stability", "weave-speed", 4.3, "m/s", NULL)->detail = 1;
    CHECK(stv__compare_build(&a, &a, &kb, &kp, &c, NULL) == 0);
    CHECK(c.nrows == 7);
    int i3 = -1, i2 = -1, ip = -1, iw = -1;
    const stv__cmp_row *m3 = find(&c, "mode3-f", &i3);
    find(&c, "mode2-f", &i2);
    find(&c, "peak", &ip);
    const stv__cmp_row *w = find(&c, "weave-speed", &iw);
    /* The proposal-only mode right after the base's modes, before the next group. */
    CHECK(m3 && i3 == i2 + 1 && ip == i3 + 1);
    CHECK(m3 && !m3->has[0] && !strcmp(m3->text[0], "—") && m3->changed && isnan(m3->delta));
    CHECK(w && iw == c.nrows - 1 && !w->has[0]);
    const stv__cmp_row *same = find(&c, "same", NULL);
    CHECK(same && !same->changed && same->rank == 0 && same->delta == 0);

    /* Ranked: numbers by |Δ%| (20, 10, 5 %), then the changes without a size in box order. */
    static const char *const want[] = {"mode2-f", "mode1-f", "peak",
                                       "mode3-f", "check",   "weave-speed"};
    CHECK(c.nchanged == 6);
    for (int i = 0; i < c.nchanged && i < 6; i++)
        CHECK_MSG(!strcmp(c.rows[c.order[i]].id, want[i]), "rank %d: %s, expected %s", i + 1,
                  c.rows[c.order[i]].id, want[i]);
    const stv__cmp_row *m2 = find(&c, "mode2-f", NULL);
    CHECK(m2 && m2->rank == 1);
    CHECK_REL(m2->rel, (2.4 - 3.0) / 3.0, 1e-12);
    char d[64], p[64];
    stv__cmp_delta_text(m2, d, sizeof d);
    stv__cmp_rel_text(m2, p, sizeof p);
    CHECK(strstr(d, "rad/s") != NULL);
    CHECK(strstr(p, "20") != NULL);
}

static void a_frequency_in_the_other_unit_is_converted(void)
{
    static stv__compare c;
    static stv__key_rows kb, kp;
    stv_config a;
    stv_config_default(&a);
    kb.n = kp.n = 0;
    row(&kb, "Modes", "mode1-f", 0.5, "Hz", NULL);
    row(&kp, "Modes", "mode1-f", 2 * M_PI * 0.55, "rad/s", NULL);
    CHECK(stv__compare_build(&a, &a, &kb, &kp, &c, NULL) == 0);
    CHECK(c.nrows == 1);
    CHECK_REL(c.rows[0].v[1], 0.55, 1e-12);
    CHECK_REL(c.rows[0].rel, 0.1, 1e-12);
    CHECK(!strcmp(c.rows[0].unit, "Hz"));
}

int main(void)
{
    RUN(inputs_are_the_keys_that_differ);
    RUN(rows_pair_by_id_and_rank_by_size);
    RUN(a_frequency_in_the_other_unit_is_converted);
    return check_finish();
}
