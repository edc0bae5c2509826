/* cmd_optimize.c: `stv optimize`: the suspension optimization of [optimize] (docs/ride.md §5),
 * as text or --json. */
#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "cli/commands.h"
#include "stv/optimize.h"
#include "stv/progress.h"
#include "stv/results_json.h"
#include "stv/study.h"

static int print_json(const stv_opt_problem *p, const stv_opt_result *r, const char *name)
{
    cJSON *o = stv_opt_result_to_json(p, r);
    if (o) cJSON_AddStringToObject(o, "vehicle", name);
    char *txt = o ? cJSON_Print(o) : NULL;
    cJSON_Delete(o);
    if (!txt) {
        fprintf(stderr, "stv optimize: out of memory\n");
        return 1;
    }
    printf("%s\n", txt);
    free(txt);
    return 0;
}

static void print_eval_row(const char *name, double a, double b, const char *unit)
{
    printf("  %-34s %12.5g %12.5g  %s\n", name, a, b, unit);
}

int stv_cmd_optimize(int argc, char **argv)
{
    stv_cli_opts o;
    stv_config cfg;
    int rc = stv_cli_parse(argc, argv, &o);
    if (rc || o.help || (rc = stv_cli_config(&o, &cfg))) return rc;
    stv_opt_problem p;
    stv_study_opt_problem(&cfg, NULL, &p);
    p.on_start = stv_progress_opt_start;
    stv_progress("optimize: %d starts, road class %c", p.starts, p.road_class);
    stv_opt_result r;
    stv_error err = {0};
    int orc = stv_optimize(&p, &r, &err);
    stv_progress_end();
    if (orc) {
        fprintf(stderr, "stv optimize: %s\n", err.msg);
        return 1;
    }
    if (o.json) {
        if (print_json(&p, &r, cfg.vehicle.name)) return 1;
        return r.feasible ? 0 : 1;
    }
    printf("Suspension optimization for %s (%s model)\n", cfg.vehicle.name,
           stv_vehicle_has_wheels(&p.nominal) ? "4-DOF, wheels on tyres" : "2-DOF");
    printf("  road class %c (ISO 8608, geometric-mean Gd(n0)), speeds:", p.road_class);
    for (int i = 0; i < p.nspeeds; i++)
        printf(" %.3g m/s (weight %.3g)", p.speeds[i], p.weights[i]);
    printf("\n  objective: %s", stv_opt_objective_name(p.objective));
    if (p.objective == STV_OPT_WEIGHTED) printf(" (comfort weight %.3g)", p.comfort_weight);
    printf("; rider %.3g m from the CG; band %g-%g Hz\n\n", p.rider_position, p.f_min, p.f_max);
    printf("  %-16s %14s %14s %9s %s\n", "parameter", "nominal", "optimum", "change", "");
    for (int i = 0; i < STV_OPT_NPARAM; i++) {
        int freed = p.free_mask & (1u << i);
        double a = r.params0[i], b = r.params[i];
        const char *bound = r.at_bound[i] < 0   ? "  ON LOWER BOUND"
                            : r.at_bound[i] > 0 ? "  ON UPPER BOUND"
                                                : "";
        printf("  %-16s %14.6g %14.6g %+8.1f%% %s%s%s\n", stv_opt_param_name(i), a, b,
               a != 0 ? 100 * (b / a - 1) : 0.0, stv_opt_param_unit(i), freed ? "" : "  (held)",
               bound);
    }
    printf("\n  %-34s %12s %12s\n", "", "nominal", "optimum");
    print_eval_row("objective J", r.before.objective, r.after.objective,
                   p.objective == STV_OPT_COMFORT ? "m/s^2" : "-");
    printf("  %-34s %25s  (%.1f %% %s)\n", "", "", fabs(r.improvement_pct),
           r.improvement_pct >= 0 ? "better" : "worse");
    print_eval_row("comfort a_w (speed-weighted)", r.before.comfort, r.after.comfort, "m/s^2");
    print_eval_row("road holding (RMS/static tyre load)", r.before.holding, r.after.holding, "-");
    for (int i = 0; i < p.nspeeds; i++) {
        char name[48];
        snprintf(name, sizeof name, "a_w at %.3g m/s", p.speeds[i]);
        print_eval_row(name, r.before.aw[i], r.after.aw[i], "m/s^2");
    }
    printf("\n  %-34s %12s %12s %12s  %s\n", "constraint (worst over speeds)", "value", "limit",
           "margin", "");
    for (int k = 0; k < STV_OPT_NCON; k++) {
        if (!r.after.con_on[k]) continue;
        const char *state = r.after.g[k] > 1e-6 ? "VIOLATED" : r.active[k] ? "active" : "";
        printf("  %-34s %12.5g %12.5g %12.5g  %s %s\n", stv_opt_constraint_name(k),
               r.after.con_value[k], r.after.con_limit[k], stv_opt_margin(&r.after, k),
               stv_opt_constraint_unit(k), state);
    }
    printf("\n  %d starts, %d reached the same optimum (within 1e-4 of J), best from start %d;"
           " %ld evaluations\n",
           r.starts, r.same_optimum, r.best_start + 1, r.evaluations);
    if (r.budget_exhausted)
        printf("  note: stopped at the %s budget after %d of %d starts (the best point "
               "found so far is shown)\n",
               r.time_exhausted ? "time" : "evaluation", r.starts, p.starts);
    if (r.starts_abandoned)
        printf("  note: %d start%s left early: still infeasible after three multiplier rounds\n",
               r.starts_abandoned, r.starts_abandoned == 1 ? "" : "s");
    int bounded = 0;
    for (int i = 0; i < STV_OPT_NPARAM; i++) bounded += r.at_bound[i] != 0;
    if (bounded)
        printf("  bound-limited: %d parameter%s on a bound; wider bounds would move the optimum\n",
               bounded, bounded == 1 ? "" : "s");
    else
        printf("  interior optimum: no parameter on a bound\n");
    if (!r.feasible) {
        printf("  no point within the bounds meets every constraint\n");
        return 1;
    }
    return 0;
}
