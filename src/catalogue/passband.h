/* Pass-band optimal discrete filters (paper §4.3 after Hsu & Marzetta and Carlbom, SPEC §3.2):
 * for each offset delta, the N real taps w_k, k = -M..M (N = 2M + 1), used as
 * v(n + delta) = sum_k w_k s[n + k], that minimise max over 0 <= f <= f_m of
 * |sum_k w_k e^{i 2 pi f k} - e^{i 2 pi f delta}| (f in cycles per sample). Solved by GLPK as a
 * linear program: the modulus of the complex error e is linearised as the largest of
 * Re(e e^{-i theta}) over RB_PASSBAND_DIRECTIONS angles theta, on RB_PASSBAND_GRID frequencies;
 * a second program picks one of the minimax designs (there are often many). */
#ifndef RB_PASSBAND_H
#define RB_PASSBAND_H

#define RB_PASSBAND_MAX_TAPS 15
#define RB_PASSBAND_GRID 256       /* frequencies 0 .. f_m, evenly spaced, ends included */
#define RB_PASSBAND_DIRECTIONS 64  /* angles: |e| cos(pi / 64) <= linearised |e| <= |e| */
/* frequencies for the true (unlinearised) error: the design grid refined 16 times */
#define RB_PASSBAND_CHECK_GRID ((RB_PASSBAND_GRID - 1) * 16 + 1)

/* A design: taps w[j * taps + (k + M)] for offset j / offsets, j = 0..offsets, followed by
 * their slopes in the offset, (w_k(j + 1) - w_k(j)) * offsets for j = 0..offsets - 1 (kernels
 * read the slopes rather than difference float taps). */
typedef struct {
    int taps, offsets;
    double fm;
    double *w;
    double lp_error;   /* the largest linearised error over the offsets (the LP optimum) */
    double true_error; /* the largest |error| over the offsets, on the check grid */
} rb_passband;

/* Numbers in w: taps and slopes. */
#define RB_PASSBAND_TABLE(taps, offsets) ((size_t)(2 * (offsets) + 1) * (size_t)(taps))

/* The design of (taps, fm, offsets), computed on first use and kept for the run; NULL
 * (with a message) when the solver fails. */
const rb_passband *rb_passband_design(int taps, double fm, int offsets);

/* The design is unique: among the taps whose linearised error is within t* RB_PASSBAND_SLACK of
 * the minimax error t*, those of least norm sum_k w_k^2 (the white-noise gain). */
#define RB_PASSBAND_SLACK 1e-9
/* One offset's taps into w (taps of them), and the minimax linearised error (reversed: the
 * linear programs' rows built in the opposite order, which must change nothing). */
int rb_passband_solve(int taps, double fm, double delta, int reversed, double *w,
                      double *lp_error);

/* The errors of taps w at offset delta: linearised on the design grid (the LP's objective),
 * and true (|e|) on the check grid. */
double rb_passband_lp_error(int taps, const double *w, double fm, double delta);
double rb_passband_true_error(int taps, const double *w, double fm, double delta);

#endif
