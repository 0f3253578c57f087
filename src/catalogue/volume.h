/* Test volumes (SPEC §5): the Marschner–Lobb signal and the solid cube sampled on a lattice,
 * or a user's raw or NRRD file. Generated in double on the host, stored as float. */
#ifndef RB_VOLUME_H
#define RB_VOLUME_H

#include <stddef.h>

enum { RB_VOLUME_ML, RB_VOLUME_CUBE, RB_VOLUME_RAW, RB_VOLUME_NRRD };
enum { RB_LAYOUT_CELL, RB_LAYOUT_ENDPOINTS, RB_LAYOUT_CORNER };
enum { RB_RAW_U8, RB_RAW_U16, RB_RAW_F32 };

#define RB_VOLUME_MAX_N 512   /* generated lattices: 512^3 floats = 512 MiB */
#define RB_RAW_MAX_N 4096

typedef struct {
    int kind;
    int n[3];          /* samples per axis, x fastest in memory */
    int layout;        /* ml, cube */
    double fm, alpha;  /* ml */
    double side;       /* cube */
    int type;          /* raw */
    char path[4096];   /* raw, nrrd */
    double origin[3];  /* world position of sample (0,0,0) */
    double spacing[3]; /* world distance between samples */
    double iso;        /* the volume's isovalue; NaN where it must be given (raw, nrrd) */
    int lattice_kind;  /* RB_LATTICE_* (catalogue/lattice.h): its cosets, CC grids of n, in turn */
    float *samples;    /* cosets x n[0]*n[1]*n[2] values after rb_volume_load */
} rb_volume;

/* Parses `ml[:n=40,fm=6,alpha=0.25,layout=cell|endpoints|corner,lattice=cc|bcc|fcc]` (a BCC or
 * FCC lattice: n^3 samples a coset, coset c of spacing 2/n shifted from the first by its offset;
 * layout=corner puts the first at -1, as mkvol does),
 * `cube[:n=40,side=1]`,
 * `raw:path=F,n=NX,NY,NZ,type=u8|u16|f32` (a raw file's length is checked here) or
 * `nrrd:path=F` (its header read here: sizes, spacings and the first sample's place). */
int rb_volume_parse(const char *spec, rb_volume *v);

/* Canonical spec of v. */
void rb_volume_format(const rb_volume *v, char *buf, size_t size);

/* Samples the signal (or reads the file) into v->samples. A file's samples must all be finite
 * (as floats): else RB_ERR_INPUT naming the first one's (x, y, z) and how many are not. */
int rb_volume_load(rb_volume *v);

void rb_volume_free(rb_volume *v);

/* Whether the volume has an analytic signal (ml, cube), and its value and world gradient. */
int rb_volume_has_truth(const rb_volume *v);
double rb_volume_truth(const rb_volume *v, double x, double y, double z, double *grad);

/* The analytic signal of an ml or cube volume as the kernels take it: the RB_SIGNAL_* kind
 * (kernels/signals.h), its two parameters into p. */
int rb_volume_signal(const rb_volume *v, double p[2]);

/* World position of sample index i along axis a of the first coset. */
double rb_volume_coord(const rb_volume *v, int a, int i);

/* World position of sample s of v->samples (coset s / n^3, then x fastest). */
void rb_volume_point(const rb_volume *v, size_t s, double x[3]);

/* The samples of every coset. */
size_t rb_volume_count(const rb_volume *v);

/* The ml volume v's signal, box and layout on the lattice `kind` at about its sample count:
 * n per coset the whole number nearest (count / cosets)^(1/3) (ml:n=40, 64 000 samples: BCC
 * n = 32, 65 536; FCC n = 25, 62 500), into out (parsed, not loaded). RB_ERR_INPUT with a
 * message for a volume other than ml (a file has one lattice). */
int rb_volume_on_lattice(const rb_volume *v, int kind, rb_volume *out);

#endif
