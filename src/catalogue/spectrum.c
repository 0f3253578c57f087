#include "catalogue/spectrum.h"

#include "catalogue/catalogue.h"
#include "catalogue/quad.h"
#include "kernels/transform.h"

#include <math.h>
#include <stdlib.h>

void rb_filter_extent(const rb_filter *f, double *lo, double *hi)
{
    *lo = rb_family_symmetry(f->family) == RB_SPHERICAL ? 0 : f->center - f->radius;
    *hi = f->center + f->radius;
}

/* What the node set must integrate, probed at one frequency: the transform's integrand (the
 * profile, radially times 4 pi r^2) times cos + sin of omega x, which no symmetry of the
 * profile about a panel's middle cancels (a sum-normalised filter's h(x) - 1/2 is odd about
 * the halves, where a rule on the profile alone is exact whatever it resolves). */
typedef struct {
    const rb_filter *f;
    double omega;
} node_probe;

static double probe_integrand(double x, const void *p)
{
    const node_probe *probe = p;
    return rb_transform_mass(probe->f, x, 1) * (cos(probe->omega * x) + sin(probe->omega * x));
}

/* Halved where the rule does not hold the transform at refine cycles per sample to
 * NODE_DENSITY per sample (issue 26: sinc:r=0.6,window=kaiser,alpha=20,norm=sum, steep between
 * its sum's terms, had S 9.5e-7 off on whole panels). */
#define NODE_DENSITY 1e-15
int rb_filter_nodes(const rb_filter *f, int refine, double **x, double **w)
{
    double lo, hi;
    rb_breaks b = rb_filter_breaks(f);
    node_probe probe = {f, 2 * RB_PI * refine};
    b.period /= refine;
    rb_filter_extent(f, &lo, &hi);
    return rb_quad_adaptive_nodes(lo, hi, &b, RB_SPACE_ORDER, probe_integrand, &probe, NODE_DENSITY,
                                  x, w);
}

double rb_filter_transform(const rb_filter *f, double freq, double *im)
{
    double *x, *w;
    int n = rb_filter_nodes(f, 1, &x, &w);
    double re = n < 0 ? NAN : rb_transform(f, freq, x, w, n, im);
    free(x);
    free(w);
    return re;
}
