/* How the samples are stored (issue 17, first part): as floats, as 8- or 16-bit integers over
 * the volume's range, or compressed by ZFP (libzfp) in one of its modes. A reconstruction
 * reads the decoded samples, so what storage costs in quality shows in every measure. */
#ifndef RB_STORAGE_H
#define RB_STORAGE_H

#include <stddef.h>

enum {
    RB_STORE_F32,
    RB_STORE_U16,
    RB_STORE_U8,
    RB_STORE_ZFP_RATE,      /* fixed rate: value bits per sample */
    RB_STORE_ZFP_ACCURACY,  /* fixed accuracy: value the absolute tolerance */
    RB_STORE_ZFP_PRECISION, /* fixed precision: value uncompressed bits kept */
    RB_STORE_ZFP_REVERSIBLE /* lossless */
};

typedef struct {
    int kind;
    double value;
} rb_storage;

/* Parses f32, u16, u8, zfp:rate=R (0 < R <= 32), zfp:accuracy=T (T > 0),
 * zfp:precision=P (whole, 1..32) or zfp:reversible; RB_ERR_INPUT with a one-line message naming
 * the bad text and what is allowed. */
int rb_storage_parse(const char *text, rb_storage *s);

/* The canonical spec: parse(format(s)) == s. */
void rb_storage_format(const rb_storage *s, char *buf, size_t size);

/* Stores and decodes in place the samples of `grids` grids of n[0] n[1] n[2] samples (x
 * fastest) one after another (a lattice's cosets, rb_volume_count): afterwards they are what a
 * reader of that storage gets back, u8 and u16 over one range, ZFP a field a grid. *bits: the stored size in bits per sample,
 * measured from the encoder's output for ZFP (its stream, header excluded), the integer width
 * for u8/u16 (plus their range, two floats, not counted), 32 for f32. RB_ERR_RUNTIME with a
 * message when memory or the library fails. */
int rb_storage_apply(const rb_storage *s, float *samples, const int n[3], int grids,
                     double *bits);

#endif
