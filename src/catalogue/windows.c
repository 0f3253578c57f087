#include "catalogue/windows.h"

#include "common.h"
#include "catalogue/intern.h"
#include "kernels/filters.h" /* RB_WINDOW_* */

#include <math.h>

#define WORDS 6

/* A window: its kind, and for a sum of cosines a_0 + a_1 cos(w u) + a_2 cos(2 w u) +
 * a_3 cos(3 w u), its coefficients and w. */
typedef struct {
    int kind;
    double a[4], omega;
} window;

const char *const rb_window_names[] = {"lanczos", "kaiser", "hann", "hamming", "blackman",
                                       "blackman-harris", "nuttall", "blackman-nuttall", "welch",
                                       "cosine", "box", NULL};

static const window windows[] = {
    {RB_WINDOW_LANCZOS, {0}, 0},
    {RB_WINDOW_KAISER, {0}, 0},
    {RB_WINDOW_COSINES, {0.5, 0.5}, RB_PI},
    {RB_WINDOW_COSINES, {0.54, 0.46}, RB_PI},
    {RB_WINDOW_COSINES, {0.42, 0.5, 0.08}, RB_PI},
    {RB_WINDOW_COSINES, {0.35875, 0.48829, 0.14128, 0.01168}, RB_PI},
    {RB_WINDOW_COSINES, {0.355768, 0.487396, 0.144232, 0.012604}, RB_PI},
    {RB_WINDOW_COSINES, {0.3635819, 0.4891775, 0.1365995, 0.0106411}, RB_PI},
    {RB_WINDOW_WELCH, {0}, 0},
    {RB_WINDOW_COSINES, {0, 1}, RB_PI / 2},
    {RB_WINDOW_COSINES, {1}, RB_PI},
};

size_t rb_window_table(const double *p, const double **values)
{
    const window *w = &windows[(int)p[1]];
    double words[WORDS] = {w->kind};
    if (w->kind == RB_WINDOW_COSINES) {
        /* cos 2t = 2c^2 - 1, cos 3t = 4c^3 - 3c: a polynomial in c = cos(w u) */
        words[1] = w->a[0] - w->a[2];
        words[2] = w->a[1] - 3 * w->a[3];
        words[3] = 2 * w->a[2];
        words[4] = 4 * w->a[3];
        words[5] = w->omega;
    } else if (w->kind == RB_WINDOW_KAISER) {
        /* the profile's own series at u = 0 with the scale 1 is I0(alpha) */
        double dw;
        words[1] = p[2];
        words[2] = 1;
        words[2] = 1 / rb_window(0, words, &dw);
    }
    *values = rb_table_intern(words, WORDS);
    return WORDS;
}

/* Counted as catalogue.h says: a sine and cosine together 12, an FMA 1. */
void rb_window_operations(const double *p, double ops[2])
{
    static const double cost[][2] = {
        [RB_WINDOW_COSINES] = {16, 21},
        [RB_WINDOW_LANCZOS] = {19, 24},
        [RB_WINDOW_WELCH] = {2, 3},
        [RB_WINDOW_KAISER] = {3 + 3 * (RB_KAISER_TERMS - 1), 6 + 5 * (RB_KAISER_TERMS - 1)},
    };
    int kind = windows[(int)p[1]].kind;
    ops[0] = cost[kind][0];
    ops[1] = cost[kind][1];
}
