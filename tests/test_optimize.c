/* test_optimize.c: the comfort optimum is a constrained local minimum, start-independent, and
 * consistent with scans. */
#include "check.h"
#include "vehicles.h"
#include "stv/optimize.h"

static stv_opt_problem problem(unsigned mask, double limit_factor)
{
    stv_opt_problem p = {
        .nominal = test_bike(),
        .road_class = 'C',
        .nspeeds = 2,
        .speeds = {12.0, 28.0},
        .weights = {2.0, 1.0},
        .wheelbase = 1.45,
        .rider_position = -0.2,
        .f_min = 0.5,
        .f_max = 80.0,
        .points = 0,
        .free_mask = mask,
        .bound_lo = 0.2,
        .bound_hi = 2.5,
        .stroke_limit = 0,
        .starts = 5,
        .seed = 7,
    };
    stv_opt_eval e;
    if (stv_opt_evaluate(&p, &p.nominal, &e, NULL)) return p;
    /* A limit a little above the nominal's worst stroke: softer springs pay. */
    p.stroke_limit = limit_factor * fmax(e.stroke_rms[0], e.stroke_rms[1]);
    return p;
}

static int holds(const stv_opt_problem *p, const stv_opt_eval *e)
{
    /* The optimizer accepts 1e-8 relative excess (10 nm on 1 cm). */
    double lim = p->stroke_limit * (1 + 1e-8);
    return e->stroke_rms[0] <= lim && e->stroke_rms[1] <= lim;
}

/* At the optimum no freed parameter moved by ±1 % (within bounds) lowers J
 * while the stroke limit holds. */
static void check_local_minimum(const stv_opt_problem *p, const stv_opt_result *r, int *moves_tried)
{
    for (int i = 0; i < STV_OPT_NPARAM; i++) {
        if (!(p->free_mask & (1u << i))) {
            CHECK(r->params[i] == r->params0[i]);
            continue;
        }
        for (int sgn = -1; sgn <= 1; sgn += 2) {
            double x = r->params[i] * (1 + 0.01 * sgn);
            if (x < p->bound_lo * r->params0[i] || x > p->bound_hi * r->params0[i]) continue;
            stv_vehicle v = r->best;
            stv_opt_param_set(&v, i, x);
            stv_opt_eval e;
            CHECK(stv_opt_evaluate(p, &v, &e, NULL) == 0);
            if (!holds(p, &e)) continue;
            (*moves_tried)++;
            CHECK_MSG(e.objective >= r->after.objective * (1 - 1e-12),
                      "%s %+d %%: J %.12g < optimum %.12g", stv_opt_param_name(i), sgn, e.objective,
                      r->after.objective);
        }
    }
}

static void report(const stv_opt_problem *p, const stv_opt_result *r)
{
    fprintf(stderr,
            "  J %.6g -> %.6g m/s² (%.2f %%), strokes %.4g/%.4g -> %.4g/%.4g m (limit %.4g), "
            "%d/%d starts same optimum, %ld evaluations\n",
            r->before.objective, r->after.objective, r->improvement_pct, r->before.stroke_rms[0],
            r->before.stroke_rms[1], r->after.stroke_rms[0], r->after.stroke_rms[1],
            p->stroke_limit, r->same_optimum, r->starts, r->evaluations);
    for (int i = 0; i < STV_OPT_NPARAM; i++)
        fprintf(stderr, "    %-16s %10.4g -> %10.4g (x %.4f)\n", stv_opt_param_name(i),
                r->params0[i], r->params[i], r->params[i] / r->params0[i]);
    for (int k = 0; k < r->starts; k++)
        fprintf(stderr, "    start %d: J %.10g%s\n", k, r->start_objective[k],
                r->start_feasible[k] ? "" : " (infeasible)");
}

static void optimum_should_be_a_constrained_local_minimum_of_all_four(void)
{
    stv_opt_problem p = problem(15, 1.08);
    p.starts = 3;
    stv_opt_result r;
    stv_error err = {0};
    CHECK_MSG(stv_optimize(&p, &r, &err) == 0, "%s", err.msg);
    report(&p, &r);
    CHECK(holds(&p, &r.after));
    CHECK(r.after.objective < r.before.objective);
    CHECK_REL(r.improvement_pct, 100 * (1 - r.after.objective / r.before.objective), 1e-12);
    /* Springs end on their lower bound and both stroke limits are active,
     * so most single moves leave the feasible set: count those that don't. */
    int tried = 0;
    check_local_minimum(&p, &r, &tried);
    fprintf(stderr, "  feasible ±1 %% moves tested: %d\n", tried);
    /* Start independence: every seeded start ends at the same objective. */
    CHECK(r.same_optimum == r.starts);
    for (int k = 0; k < r.starts; k++) CHECK_REL(r.start_objective[k], r.after.objective, 1e-4);
    for (int i = 0; i < STV_OPT_NPARAM; i++) {
        CHECK(r.params[i] >= p.bound_lo * r.params0[i] * (1 - 1e-12));
        CHECK(r.params[i] <= p.bound_hi * r.params0[i] * (1 + 1e-12));
    }
}

static void unconstrained_optimum_of_all_four_should_be_a_local_minimum(void)
{
    stv_opt_problem p = problem(15, 100.0);
    p.starts = 4;
    stv_opt_result r;
    CHECK(stv_optimize(&p, &r, NULL) == 0);
    report(&p, &r);
    int tried = 0;
    check_local_minimum(&p, &r, &tried);
    fprintf(stderr, "  feasible ±1 %% moves tested: %d\n", tried);
    CHECK(tried >= 4); /* the dampers at least are interior */
    CHECK(r.same_optimum == r.starts);
}

static void damping_only_optimum_should_match_a_brute_force_scan(void)
{
    /* Front damper alone, no active limit: the optimum must be no worse than
     * the best of a dense scan and lie within a scan step of its argmin. */
    stv_opt_problem p = problem(STV_OPT_CF, 100.0);
    p.starts = 3;
    stv_opt_result r;
    CHECK(stv_optimize(&p, &r, NULL) == 0);
    report(&p, &r);
    stv_opt_scan s;
    CHECK(stv_opt_scan_param(&p, &p.nominal, 2, 801, &s, NULL) == 0);
    size_t best = 0;
    for (size_t i = 0; i < s.points; i++)
        if (s.objective[i] < s.objective[best]) best = i;
    CHECK(r.after.objective <= s.objective[best] * (1 + 1e-12));
    double step = pow(p.bound_hi / p.bound_lo, 1.0 / 800);
    CHECK(r.params[2] >= s.value[best] / step && r.params[2] <= s.value[best] * step);
    int tried = 0;
    check_local_minimum(&p, &r, &tried);
    CHECK(tried == 2);
    stv_opt_scan_free(&s);
}

static void scan_through_the_optimum_should_pass_through_it(void)
{
    stv_opt_problem p = problem(STV_OPT_KF | STV_OPT_CR, 1.05);
    p.starts = 4;
    stv_opt_result r;
    CHECK(stv_optimize(&p, &r, NULL) == 0);
    report(&p, &r);
    CHECK(r.same_optimum == r.starts);
    int tried = 0;
    check_local_minimum(&p, &r, &tried);
    CHECK(tried > 0);
    CHECK(r.after.margin[0] < 1e-6 * p.stroke_limit || r.after.margin[1] < 1e-6 * p.stroke_limit);
    const int params[2] = {0, 3};
    for (int q = 0; q < 2; q++) {
        stv_opt_scan s;
        CHECK(stv_opt_scan_param(&p, &r.best, params[q], 60, &s, NULL) == 0);
        CHECK(s.points == 61 || s.points == 60);
        CHECK(s.value[s.at_index] == r.params[params[q]]);
        CHECK_REL(s.objective[s.at_index], r.after.objective, 1e-14);
        for (size_t i = 1; i < s.points; i++) CHECK(s.value[i] > s.value[i - 1]);
        /* No feasible scanned point beats the optimum. */
        for (size_t i = 0; i < s.points; i++)
            if (s.stroke_front[i] <= p.stroke_limit && s.stroke_rear[i] <= p.stroke_limit)
                CHECK(s.objective[i] >= r.after.objective * (1 - 1e-12));
        stv_opt_scan_free(&s);
    }
}

static void bad_problems_should_be_refused(void)
{
    stv_opt_problem p = problem(0, 1.1);
    stv_opt_result r;
    stv_error err = {0};
    CHECK(stv_optimize(&p, &r, &err) == STV_ERR_INPUT);
    CHECK_STR_CONTAINS(err.msg, "no parameter");
    p.free_mask = STV_OPT_KF;
    p.bound_lo = 2;
    p.bound_hi = 1;
    CHECK(stv_optimize(&p, &r, &err) == STV_ERR_INPUT);
    p.bound_lo = 0.5;
    p.bound_hi = 2;
    p.nominal.front_stiffness = 0;
    CHECK(stv_optimize(&p, &r, &err) == STV_ERR_INPUT);
    CHECK_STR_CONTAINS(err.msg, "front_stiffness");
    p = problem(STV_OPT_KF, 1.1);
    p.weights[0] = p.weights[1] = 0;
    CHECK(stv_optimize(&p, &r, &err) == STV_ERR_INPUT);
}

int main(void)
{
    stv_gsl_quiet();
    RUN(optimum_should_be_a_constrained_local_minimum_of_all_four);
    RUN(unconstrained_optimum_of_all_four_should_be_a_local_minimum);
    RUN(damping_only_optimum_should_match_a_brute_force_scan);
    RUN(scan_through_the_optimum_should_pass_through_it);
    RUN(bad_problems_should_be_refused);
    return check_finish();
}
