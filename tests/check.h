/* check.h: the tiny test harness every tests/test_*.c uses.
 * A test file defines functions `static void name(void)` and lists them in
 * main with RUN(name); CHECK* record failures and go on; main returns
 * check_finish(), non-zero if anything failed. Names read as sentences:
 * RUN(poles_should_match_the_characteristic_quartic). */
#ifndef STV_TEST_CHECK_H
#define STV_TEST_CHECK_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int check_failures_;
static int check_count_;
static const char *check_current_ = "";

#define CHECK(cond)                                                                                \
    do {                                                                                           \
        check_count_++;                                                                            \
        if (!(cond)) {                                                                             \
            check_failures_++;                                                                     \
            fprintf(stderr, "%s:%d: %s: CHECK(%s) failed\n", __FILE__, __LINE__, check_current_,   \
                    #cond);                                                                        \
        }                                                                                          \
    } while (0)

#define CHECK_MSG(cond, ...)                                                                       \
    do {                                                                                           \
        check_count_++;                                                                            \
        if (!(cond)) {                                                                             \
            check_failures_++;                                                                     \
            fprintf(stderr, "%s:%d: %s: CHECK(%s) failed: ", __FILE__, __LINE__, check_current_,   \
                    #cond);                                                                        \
            fprintf(stderr, __VA_ARGS__);                                                          \
            fputc('\n', stderr);                                                                   \
        }                                                                                          \
    } while (0)

/* |a - b| <= tol, printing both on failure (NaN never passes). */
#define CHECK_NEAR(a, b, tol)                                                                      \
    do {                                                                                           \
        double ca_ = (a), cb_ = (b), ct_ = (tol);                                                  \
        check_count_++;                                                                            \
        if (!(fabs(ca_ - cb_) <= ct_)) {                                                           \
            check_failures_++;                                                                     \
            fprintf(stderr, "%s:%d: %s: %s = %.17g vs %s = %.17g (diff %.3g > tol %.3g)\n",        \
                    __FILE__, __LINE__, check_current_, #a, ca_, #b, cb_, fabs(ca_ - cb_), ct_);   \
        }                                                                                          \
    } while (0)

/* Relative: |a - b| <= rel * max(|a|, |b|, tiny). */
#define CHECK_REL(a, b, rel)                                                                       \
    do {                                                                                           \
        double ra_ = (a), rb_ = (b);                                                               \
        double rs_ = fmax(fmax(fabs(ra_), fabs(rb_)), 1e-300);                                     \
        CHECK_NEAR(ra_, rb_, (rel)*rs_);                                                           \
    } while (0)

/* hay goes through a pointer first: an array argument would make a NULL
 * test on it always true (-Waddress). */
#define CHECK_STR_CONTAINS(hay, needle)                                                            \
    do {                                                                                           \
        const char *hay_ = (hay), *needle_ = (needle);                                             \
        CHECK_MSG(hay_ &&strstr(hay_, needle_), "\"%s\" does not contain \"%s\"",                  \
                  hay_ ? hay_ : "(null)", needle_);                                                \
    } while (0)

#define RUN(fn)                                                                                    \
    do {                                                                                           \
        check_current_ = #fn;                                                                      \
        int before_ = check_failures_;                                                             \
        fn();                                                                                      \
        fprintf(stderr, "%s %s\n", check_failures_ == before_ ? "ok  " : "FAIL", #fn);             \
    } while (0)

static inline int check_finish(void)
{
    fprintf(stderr, "%d checks, %d failed\n", check_count_, check_failures_);
    return check_failures_ ? 1 : 0;
}

#endif
