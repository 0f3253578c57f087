#include "catalogue/lattice.h"

#include "common.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* SPEC §17. BCC: h Z^3 and h (Z^3 + (1/2, 1/2, 1/2)) (the offsets: kernels/lattices.h), nearest neighbours at (h/2)(±1, ±1, ±1);
 * its dual is FCC, whose Voronoi cell is the rhombic dodecahedron. FCC: (h/2){m : m_x + m_y +
 * m_z even}, the four cosets of kernels/lattices.h, nearest neighbours at (h/2)(±1, ±1, 0); its dual is BCC,
 * whose Voronoi cell is the truncated octahedron. */
static const rb_lattice_kind kinds[RB_LATTICE_KINDS] = {
    [RB_LATTICE_CC] = {"cc", 1, {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, RB_LATTICE_CC,
                       "cube"},
    [RB_LATTICE_BCC] = {"bcc", 2, {{1, 0, 0}, {0, 1, 0}, {0.5, 0.5, 0.5}}, RB_LATTICE_FCC,
                        "rhombic dodecahedron"},
    [RB_LATTICE_FCC] = {"fcc", 4, {{0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}}, RB_LATTICE_BCC,
                        "truncated octahedron"},
};

const rb_lattice_kind *rb_lattice(int kind) { return &kinds[kind]; }

int rb_lattice_find(const char *text)
{
    for (int k = 0; k < RB_LATTICE_KINDS; k++)
        if (strcmp(text, kinds[k].name) == 0) return k;
    return -1;
}

int rb_lattice_parse(const char *text, const char *key, const char *spec, int *kind)
{
    int found = rb_lattice_find(text);
    if (found >= 0) {
        *kind = found;
        return RB_OK;
    }
    rb_error("bad value '%s' for %s in '%s' (allowed: cc, bcc, fcc)", text, key, spec);
    return RB_ERR_INPUT;
}

double rb_lattice_density(int kind, double h) { return kinds[kind].cosets / (h * h * h); }

double rb_lattice_spacing(int kind, double samples, double side)
{
    return side * cbrt(kinds[kind].cosets / samples);
}

void rb_lattice_point(int kind, double h, const double origin[3], int c, int i, int j, int k,
                      double x[3])
{
    const double index[3] = {i, j, k};
    for (int a = 0; a < 3; a++) x[a] = origin[a] + h * (index[a] + rb_coset_offset(kind, c, a));
}

void rb_lattice_dual_basis(int kind, double h, double dual[3][3])
{
    const double(*b)[3] = kinds[kind].basis;
    /* the inverse transpose by cofactors: dual_i = (b_j x b_k) / (b_i . (b_j x b_k)) / h */
    for (int i = 0; i < 3; i++) {
        const double *u = b[(i + 1) % 3], *v = b[(i + 2) % 3];
        double cross[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
                           u[0] * v[1] - u[1] * v[0]};
        double det = b[i][0] * cross[0] + b[i][1] * cross[1] + b[i][2] * cross[2];
        for (int a = 0; a < 3; a++) dual[i][a] = cross[a] / (det * h);
    }
}
