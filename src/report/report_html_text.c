/* report_html_text.c: the report's computed prose: the thesis's conclusions checked against the
 * numbers, the conventions chosen, and the warnings. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "report/report_tables.h"
#include "stv/freqresp.h"
#include "stv/sensitivity.h"

/* Thresholds for "barely moves" (docs/model.md §5 leaves them to us): a resonance
 * that shifts by less than 2 % is within the spread of the thesis's own
 * rounding of the printed matrices' consequences on a plot; an amplitude
 * change below 10 % is hard to see on the thesis's linear amplitude axes. */
#define BARELY_FREQ 0.02
#define BARELY_AMP  0.10
/* "Cancelled": the primary bounce at ω is below 1e-3 of its value without
 * the absorber (exactly zero in theory for cA = 0, e = 0). */
#define CANCELLED 1e-3
/* Thesis ch. 2: the new resonances lie within 25 % of the primary's frequency. */
#define SPLIT_BAND 0.25

static const char *short_name(stv_param p)
{
    static const char *const n[STV_NPARAMS] = {"m", "I", "a", "b", "kF", "kR", "cF", "cR"};
    return n[p];
}

static void verdict(stv__rpt_table *t, const char *claim, int holds, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));

/* holds: 1 holds, 0 does not hold, -1 the numbers cannot decide (e.g. an
 * unbounded peak has no finite shift). */
static void verdict(stv__rpt_table *t, const char *claim, int holds, const char *fmt, ...)
{
    char shown[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(shown, sizeof shown, fmt, ap);
    va_end(ap);
    stv_tval *r = stv__rpt_table_row(t, "");
    stv__rpt_cell_head(r, claim);
    stv__rpt_cell(r, shown);
    stv__rpt_cell_cls(r,
                      holds > 0    ? "✓ holds"
                      : holds == 0 ? "✗ does not hold"
                                   : "– cannot be judged",
                      holds > 0    ? "pass"
                      : holds == 0 ? "fail"
                                   : "na");
}

/* Max |S_i| of each parameter over the results of the given kind (-1: every
 * result) of the sensitivity set; *count receives how many results that is. */
static void max_abs_S(const stv_sensitivity *se, int kind, double mx[STV_NPARAMS], int *count)
{
    *count = 0;
    for (int p = 0; p < STV_NPARAMS; p++) mx[p] = 0;
    for (int i = 0; i < se->nresults; i++) {
        if (kind >= 0 && se->r[i].kind != kind) continue;
        ++*count;
        for (int p = 0; p < STV_NPARAMS; p++) mx[p] = fmax(mx[p], fabs(se->r[i].S[p]));
    }
}

static void sort_desc(const double v[STV_NPARAMS], int order[STV_NPARAMS])
{
    for (int i = 0; i < STV_NPARAMS; i++) {
        int j = i;
        for (; j > 0 && !(v[order[j - 1]] >= v[i]); j--) order[j] = order[j - 1];
        order[j] = i;
    }
}

static int is_mass(int p)
{
    return p == STV_P_MASS || p == STV_P_INERTIA;
}
static int is_damping(int p)
{
    return p == STV_P_CF || p == STV_P_CR;
}

/* "kF and kR (0.450)": every parameter whose max |S| prints as the value of
 * order[at] (the top or the bottom of the ranking), so that a tie at the shown
 * digits names all who share it rather than whichever sorted first. */
static void tied_names(const double mx[STV_NPARAMS], const int order[STV_NPARAMS], int at,
                       char *buf, size_t n)
{
    char ref[STV__RPT_NUM], v[STV__RPT_NUM], names[128] = "";
    stv__rpt_fmt_num(ref, sizeof ref, mx[order[at]], 3);
    int k = 0;
    for (int i = 0; i < STV_NPARAMS; i++) {
        const int p = order[at == 0 ? i : STV_NPARAMS - 1 - i];
        stv__rpt_fmt_num(v, sizeof v, mx[p], 3);
        if (strcmp(v, ref) != 0) continue;
        size_t len = strlen(names);
        snprintf(names + len, sizeof names - len, "%s%s", k ? " and " : "", short_name(p));
        k++;
    }
    snprintf(buf, n, "%s (%s)", names, ref);
}

/* Conclusion 1: rank the parameters by max |S| over every result. */
static void conclusion_sensitivity(stv__rpt_table *t, const stv_study *s)
{
    const stv_sensitivity *se = &s->sens;
    double mx[STV_NPARAMS];
    int order[STV_NPARAMS], nall;
    max_abs_S(se, -1, mx, &nall);
    sort_desc(mx, order);
    char rank[512] = "";
    for (int k = 0; k < STV_NPARAMS; k++) {
        char v[STV__RPT_NUM];
        size_t len = strlen(rank);
        stv__rpt_fmt_num(v, sizeof v, mx[order[k]], 3);
        snprintf(rank + len, sizeof rank - len, "%s%s %s", k ? ", " : "", short_name(order[k]), v);
    }
    /* The same ranking over the natural frequencies alone (the thesis looked
     * at frequency shifts): every ωn result, whatever its place in the set. */
    double mf[STV_NPARAMS];
    int of[STV_NPARAMS], nfreq;
    max_abs_S(se, STV_RESULT_WN, mf, &nfreq);
    char freq[512] = "";
    if (nfreq > 0) {
        sort_desc(mf, of);
        char hi[160], lo[160];
        tied_names(mf, of, 0, hi, sizeof hi);
        tied_names(mf, of, STV_NPARAMS - 1, lo, sizeof lo);
        snprintf(freq, sizeof freq, " Over the %s alone: most sensitive to %s, least to %s.",
                 nfreq == 1 ? "natural frequency" : "natural frequencies", hi, lo);
    }
    const int holds =
        se->nresults == 0 ? -1 : is_mass(order[0]) && is_damping(order[STV_NPARAMS - 1]);
    char most[160], least[160];
    tied_names(mx, order, 0, most, sizeof most);
    tied_names(mx, order, STV_NPARAMS - 1, least, sizeof least);
    verdict(t, "The system is most sensitive to mass (and inertia), least to damping.", holds,
            "Max |S_i| over the %d results: most sensitive to %s, least to %s. Ranking: %s.%s",
            nall, most, least, rank, freq);
}

/* Conclusion 2: the front damper sweep against the nominal curves. */
static void conclusion_damper(stv__rpt_table *t, const stv_study *s)
{
    const stv_sweep *sw = &s->sweep[STV_SWEEP_FRONT_DAMPING];
    double df = 0, da = 0;
    for (int j = 0; j < 2; j++) {
        double f, a;
        stv__rpt_sweep_peak_shift(sw, &s->frf, j, &f, &a);
        df = isnan(f) || isnan(df) ? NAN : fmax(df, f);
        da = isnan(a) || isnan(da) ? NAN : fmax(da, a);
    }
    const double top = sw->nlevels ? sw->level[sw->nlevels - 1].factor : NAN;
    char f[STV__RPT_NUM], a[STV__RPT_NUM], x[STV__RPT_NUM];
    stv__rpt_fmt_pct(f, sizeof f, df);
    stv__rpt_fmt_pct(a, sizeof a, da);
    stv__rpt_fmt_val(x, sizeof x, top, 3);
    verdict(t, "Damper changes barely move the resonance frequencies.",
            isnan(df) ? -1 : df < BARELY_FREQ,
            "cF × 1 to × %s moves the highest bounce and pitch peaks by at most %s in frequency "
            "(threshold %g %%).",
            x, f + (f[0] == '+'), 100 * BARELY_FREQ);
    verdict(t, "Damper changes barely move the curves except far from resonance.",
            isnan(da) ? -1 : da < BARELY_AMP,
            "Over the same levels the peak amplitudes change by up to %s (threshold %g %%): "
            "damping sets the height of the resonance peaks.",
            a + (a[0] == '+'), 100 * BARELY_AMP);
}

/* Conclusion 3: the absorber at the excitation frequency. */
static void conclusion_absorber(stv__rpt_table *t, const stv_study *s)
{
    if (stv_model_absorber_dof(&s->model_abs) < 0) {
        verdict(t,
                "With the absorber tuned to the excitation, bounce is cancelled at that frequency.",
                0, "This study has no absorber (μ = 0).");
        return;
    }
    const double w = s->omega;
    const double y0 = stv_frf_amplitude(&s->model, RPT_BOUNCE, w);
    const double y1 = stv_frf_amplitude(&s->model_abs, RPT_BOUNCE, w);
    char a[STV__RPT_NUM], b[STV__RPT_NUM], r[STV__RPT_NUM];
    stv__rpt_fmt_num(a, sizeof a, y0, 4);
    stv__rpt_fmt_num(b, sizeof b, y1, 3);
    stv__rpt_fmt_num(r, sizeof r, y1 / y0, 2);
    char fw[STV__RPT_NUM];
    stv__rpt_fmt_num(fw, sizeof fw, stv__rpt_freq(s, w), 5);
    verdict(t, "With the absorber tuned to the excitation, bounce is cancelled at that frequency.",
            isfinite(y0) && y0 > 0 ? y1 / y0 < CANCELLED : -1,
            "Primary bounce amplitude at %s = %s %s: %s m without, %s m with the absorber "
            "(ratio %s; cA = %g N s/m, e = %g m).",
            stv__rpt_freq_sym(s), fw, stv__rpt_freq_unit(s), a, b, r, s->absorber.damping,
            s->absorber.position);
    const stv_peak *lo, *hi;
    stv__rpt_absorber_split(s, &lo, &hi);
    if (!lo || !hi) {
        verdict(t, "Two new resonances appear.", 0,
                "The bounce amplitude with the absorber has %s resonance below ω and %s above it.",
                lo ? "a" : "no", hi ? "a" : "no");
        return;
    }
    const double dl = (lo->omega - w) / w, dh = (hi->omega - w) / w;
    char pl[STV__RPT_NUM], ph[STV__RPT_NUM];
    stv__rpt_fmt_pct(pl, sizeof pl, dl);
    stv__rpt_fmt_pct(ph, sizeof ph, dh);
    char fl[STV__RPT_NUM], fh[STV__RPT_NUM];
    stv__rpt_fmt_num(fl, sizeof fl, stv__rpt_freq(s, lo->omega), 5);
    stv__rpt_fmt_num(fh, sizeof fh, stv__rpt_freq(s, hi->omega), 5);
    verdict(t, "Two new resonances appear.", 1,
            "Bounce resonances at %s %s (%s from %s) and %s %s (%s) replace the one at %s; "
            "%s within the %g %% the thesis (ch. 2) gives.",
            fl, stv__rpt_freq_unit(s), pl, stv__rpt_freq_sym(s), fh, stv__rpt_freq_unit(s), ph,
            stv__rpt_freq_sym(s),
            fabs(dl) <= SPLIT_BAND && fabs(dh) <= SPLIT_BAND ? "both" : "not both",
            100 * SPLIT_BAND);
}

void stv__rpt_sec_conclusions(const stv_report_input *in, stv__rpt_section *sec)
{
    stv__rpt_table t =
        stv__rpt_table_new(sec->tables, "conclusions-table",
                           "The thesis's conclusions (ch. 4 to 7) against the computed numbers");
    stv__rpt_table_col(&t, "the thesis says", 0);
    stv__rpt_table_col(&t, "the numbers show", 0);
    stv__rpt_table_col(&t, "verdict", 0);
    conclusion_sensitivity(&t, in->study);
    conclusion_damper(&t, in->study);
    conclusion_absorber(&t, in->study);
}

void stv__rpt_conventions(const stv_study *s, stv_tval *list)
{
    const stv_config *c = &s->cfg;
    const int L = c->perturbation.levels;
    stv__rpt_para(
        list, "",
        "Coordinates ISO 8855: z up, bounce y positive up, pitch θ positive nose-down; "
        "suspension deflections front y − a θ, rear y + b θ, with a, b > 0 distances from the CG.");
    stv__rpt_para(list, "",
                  "The thesis prints the off-diagonal as −a kF − b kR: that holds with a, b as "
                  "signed coordinates; with distances it is the form above, −a kF + b kR (and "
                  "likewise for C).");
    stv__rpt_para(
        list, "",
        "Poles from the first-order form A = [[0, I], [−M⁻¹K, −M⁻¹C]]. The thesis's "
        "eig([[0,I],[K,0]], [[I,0],[C,M]]) is not a valid first-order form (it gives real poles "
        "for this system); the poles it prints match the correct form.");
    stv__rpt_para(
        list, "",
        "Poles sorted by |s|, then positive imaginary part first; mode k is the k-th pole "
        "with Im s > 0. An over-damped mode has none: its per-mode results are shown as —, not "
        "invented.");
    stv__rpt_para(list, "",
                  "Perturbation levels: %d in equal steps, the nominal included: m × 1 to × %g "
                  "(I scaled alike), kF × 1 to × %g, cF × 1 to × %g, kA × %g to × %g of tuned, μ = "
                  "%g to %g (%s).",
                  L, 1 + c->perturbation.mass, 1 + c->perturbation.front_stiffness,
                  1 + c->perturbation.front_damping, c->perturbation.absorber_stiffness_min,
                  c->perturbation.absorber_stiffness_max, c->perturbation.absorber_mass_ratio_min,
                  c->perturbation.absorber_mass_ratio_max,
                  c->perturbation.absorber_retune ? "kA re-tuned to mA ω²" : "kA held");
    stv__rpt_para(list, "",
                  "Phase φ so that x = |X| sin(ωt + φ), φ = atan2(p, q), in degrees, starting in "
                  "(−180°, 180°] at the first grid point and unwrapped from there.");
    stv__rpt_para(list, "", "The absorber starts unstretched and at rest: xA(0) = y0 − e θ0.");
    stv__rpt_para(
        list, "",
        "Figures 40 and 41 sweep kF and m over 0.5–1.5 × nominal; in the m sweep the "
        "pitch inertia I is held fixed (unlike the perturbation study, where it scales with m).");
    /* How far the analytic θ and the central differences are apart, in the
     * normalized form (each result's largest |S_i| as the scale). */
    double gap = 0;
    for (int i = 0; i < s->sens.nresults; i++) {
        const stv_sens_result *r = &s->sens.r[i];
        double big = 0;
        for (int p = 0; p < STV_NPARAMS; p++) big = fmax(big, fabs(r->S[p]));
        for (int p = 0; p < STV_NPARAMS && big > 0; p++)
            gap = fmax(gap, fabs(r->S[p] - s->sens.x[p] / r->value * r->theta_fd[p]) / big);
    }
    char gs[STV__RPT_NUM];
    stv__rpt_fmt_num(gs, sizeof gs, gap, 2);
    stv__rpt_para(list, "",
                  "Uncertainty u_i = %g %% of every parameter, a and b included; u_R = "
                  "±√Σ(θ_i u_i)². θ_i analytic (eigenvalue derivatives; for the peaks the "
                  "envelope theorem at the exact peak), checked against central differences "
                  "(both shown): they differ by at most %s of each result's largest |S_i|.",
                  100 * c->sensitivity.uncertainty, gs);
    stv__rpt_para(
        list, "", "Forcing F0 = %g N, vertical, at the CG. Excitation frequency %s = %.5g %s (%s).",
        c->excitation.force, stv__rpt_freq_sym(s), stv__rpt_freq(s, s->omega),
        stv__rpt_freq_unit(s),
        !c->excitation.frequency_auto ? "set in the study file"
        : s->omega_fallback ? "fallback: the first undamped natural frequency is not positive"
                            : "the first undamped natural frequency");
    stv__rpt_para(
        list, "",
        "The thesis check compares shape ratios by the mode-shape direction atan(r) in "
        "rad: the printed ratios come from unrounded matrices, which the one-decimal printed "
        "matrices miss by about 1e-3 relative (docs/report.md §2).");
    stv__rpt_para(
        list, "",
        "Frequency axis 0 to %.4g %s; each peak is a root of d|X|²/dω, located to 1e-12 "
        "relative in frequency. "
        "Table amplitudes in m (bounce, wheels, absorber) and rad (pitch), as in the figures.",
        stv__rpt_freq(s, s->wmax), stv__rpt_freq_unit(s));
}

static void flag_warnings(stv_tval *list, const char *what, unsigned flags)
{
    if (flags & STV_MODAL_UNSTABLE)
        stv__rpt_para(list, "",
                      "%s is unstable: a pole has Re s > 0; the steady state and the peaks do not "
                      "describe it.",
                      what);
    if (flags & STV_MODAL_RIGID)
        stv__rpt_para(list, "",
                      "%s has a rigid-body mode (a zero pole, e.g. a zero spring): the response at "
                      "ω = 0 is unbounded.",
                      what);
    if (flags & STV_MODAL_OVERDAMPED)
        stv__rpt_para(list, "",
                      "%s is over-damped in at least one mode (a real pole): that mode has no "
                      "natural frequency and its results are shown as —.",
                      what);
    if (flags & STV_MODAL_UNDAMPED)
        stv__rpt_para(list, "",
                      "%s is undamped in at least one mode (a pole on the imaginary axis): its "
                      "resonance peak is unbounded.",
                      what);
    if (flags & STV_MODAL_REPEATED)
        stv__rpt_para(list, "",
                      "%s has repeated poles: the time response was integrated numerically.", what);
}

/* Short names of the flags, "unstable, over-damped", for the sweep lines. */
static void flag_names(unsigned flags, char *buf, size_t n)
{
    static const struct {
        unsigned bit;
        const char *name;
    } names[] = {{STV_MODAL_UNSTABLE, "unstable"},
                 {STV_MODAL_RIGID, "a rigid-body mode"},
                 {STV_MODAL_OVERDAMPED, "over-damped"},
                 {STV_MODAL_UNDAMPED, "undamped"}};
    buf[0] = '\0';
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++)
        if (flags & names[i].bit) {
            size_t len = strlen(buf);
            snprintf(buf + len, n - len, "%s%s", len ? ", " : "", names[i].name);
        }
}

void stv__rpt_warnings(const stv_study *s, stv_tval *list)
{
    const unsigned shown = STV_MODAL_UNSTABLE | STV_MODAL_RIGID | STV_MODAL_OVERDAMPED |
                           STV_MODAL_UNDAMPED | STV_MODAL_REPEATED;
    flag_warnings(list, "The vehicle", s->modal.flags & shown);
    /* Only what the absorber, or a perturbation level, adds: the nominal
     * system's own flags are said once above. */
    if (stv_model_absorber_dof(&s->model_abs) >= 0)
        flag_warnings(list, "The vehicle with absorber",
                      s->modal_abs.flags & shown & ~s->modal.flags);
    for (int k = 0; k < STV_NSWEEPS; k++) {
        const int abs = k == STV_SWEEP_ABSORBER_STIFFNESS || k == STV_SWEEP_ABSORBER_MASS;
        const unsigned nominal = abs ? s->modal_abs.flags | s->modal.flags : s->modal.flags;
        unsigned f = 0;
        for (int i = 0; i < s->sweep[k].nlevels; i++) f |= s->sweep[k].level[i].modal.flags;
        f &= shown & ~STV_MODAL_REPEATED & ~nominal;
        if (f) {
            char names[128];
            flag_names(f, names, sizeof names);
            stv__rpt_para(list, "", "Some levels of the %s sweep are %s (see its tables).",
                          s->sweep[k].key, names);
        }
    }
    if (s->omega_fallback)
        stv__rpt_para(list, "",
                      "The first undamped natural frequency is not positive: the excitation "
                      "frequency fell back to %.5g %s.",
                      stv__rpt_freq(s, s->omega), stv__rpt_freq_unit(s));
}
