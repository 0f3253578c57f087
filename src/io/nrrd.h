/* NRRD volumes in (Teem's format, as 3D Slicer, ParaView and `reconbench resample` write it):
 * NRRD0001 to NRRD0005, three axes, types u8, i16, u16, f32, f64, raw or gzip encoding, either
 * endianness, the data attached or in one detached file, the geometry from spacings or axis-
 * aligned space directions and axis mins or a space origin. Anything else is refused with a
 * one-line message naming the field. */
#ifndef RB_NRRD_H
#define RB_NRRD_H

#include <stddef.h>

enum { RB_NRRD_U8, RB_NRRD_I16, RB_NRRD_U16, RB_NRRD_F32, RB_NRRD_F64 };

typedef struct {
    int type, gzip, big_endian;
    int n[3];
    double origin[3];  /* world position of sample (0,0,0) */
    double spacing[3]; /* world distance between samples */
    char data_path[4096]; /* the file holding the data: the header's own, or a detached one */
    long data_offset;     /* where the data starts in it */
} rb_nrrd;

/* Reads the header of the NRRD file at path (sizes at most max_n per axis); with raw encoding
 * also checks that the data has exactly the samples' bytes. RB_ERR_INPUT with a message. */
int rb_nrrd_open(const char *path, int max_n, rb_nrrd *h);

/* Reads the samples (x fastest) as floats into out (n[0] n[1] n[2] of them). */
int rb_nrrd_read(const rb_nrrd *h, float *out);

#endif
