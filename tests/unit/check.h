/*
 * check.h — the few lines of test harness the unit tests share.  Each check
 * prints "PASS name" or "FAIL name: detail"; tests/run.sh counts them.  A
 * test binary exits non-zero if any check failed.
 */
#ifndef CHECK_H
#define CHECK_H

#include <math.h>
#include <stdio.h>

static int check_failures;

#define CHECK(name, cond, ...)                                                  \
    do {                                                                        \
        if (cond) {                                                             \
            printf("PASS %s\n", name);                                          \
        } else {                                                                \
            printf("FAIL %s: ", name);                                          \
            printf(__VA_ARGS__);                                                \
            printf("\n");                                                       \
            check_failures++;                                                   \
        }                                                                       \
        fflush(stdout);                                                         \
    } while (0)

/* |got - want| <= tol * |want| */
#define CHECK_REL(name, got, want, tol)                                         \
    do {                                                                        \
        double g_ = (got), w_ = (want);                                         \
        CHECK(name, fabs(g_ - w_) <= (tol) * fabs(w_),                          \
              "got %.10g, want %.10g (relative error %.3g > %.3g)", g_, w_,     \
              fabs(g_ - w_) / fabs(w_), (double)(tol));                         \
    } while (0)

/* Print a figure for the test log (not a check). */
#define NOTE(...)                                                               \
    do {                                                                        \
        printf("NOTE ");                                                        \
        printf(__VA_ARGS__);                                                    \
        printf("\n");                                                           \
    } while (0)

static inline int check_exit(void) { return check_failures ? 1 : 0; }

/* Relative L2 difference of a from the reference b (n samples). */
static inline double check_rel_l2(const double *a, const double *b, size_t n)
{
    double num = 0.0, den = 0.0;
    size_t k;
    for (k = 0; k < n; k++) {
        num += (a[k] - b[k]) * (a[k] - b[k]);
        den += b[k] * b[k];
    }
    return sqrt(num / den);
}

#endif
