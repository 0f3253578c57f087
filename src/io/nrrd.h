/* NRRD volumes in (Teem's format, as 3D Slicer, ParaView and `reconbench resample` write it):
 * NRRD0001 to NRRD0005, three axes, Teem's ten scalar types (1- to 8-byte integers, float,
 * double) by any of Teem's names for them, raw, gzip or ascii encoding, either endianness, the
 * data attached or in one detached file, the geometry from spacings or axis-aligned space
 * directions and axis mins or a space origin. Anything else is refused with a one-line message
 * naming the field. A BCC or FCC volume (issue 28) says so by the key/value pair `lattice:=bcc`
 * (or fcc; cc the same as none): its cosets, CC grids of nx ny nz samples, stored one after
 * another along the third axis (sizes nx ny cosets*nz), the geometry fields those of the first
 * coset; coset c lies shifted from it by the lattice's offset c times the spacings. */
#ifndef RB_NRRD_H
#define RB_NRRD_H

#include <stddef.h>

/* The sample types, in Teem's order (signed char ... double). */
enum {
    RB_NRRD_I8, RB_NRRD_U8, RB_NRRD_I16, RB_NRRD_U16, RB_NRRD_I32, RB_NRRD_U32, RB_NRRD_I64,
    RB_NRRD_U64, RB_NRRD_F32, RB_NRRD_F64
};
enum { RB_NRRD_RAW, RB_NRRD_GZIP, RB_NRRD_ASCII };

typedef struct {
    int type, encoding, big_endian;
    int n[3];          /* sizes as stored: the third axis holds every coset */
    int lattice_kind;  /* RB_LATTICE_* (catalogue/lattice.h) from lattice:=, CC without */
    double origin[3];  /* world position of sample (0,0,0) */
    double spacing[3]; /* world distance between samples */
    char data_path[4096]; /* the file holding the data: the header's own, or a detached one */
    long data_offset;     /* where the data starts in it */
} rb_nrrd;

/* Reads the header of the NRRD file at path (sizes at most max_n per axis); checks that the
 * data's length can hold the samples (raw: exactly their bytes). RB_ERR_INPUT with a message. */
int rb_nrrd_open(const char *path, int max_n, rb_nrrd *h);

/* Reads the samples (x fastest) as floats into out (n[0] n[1] n[2] of them); ascii data must
 * hold exactly that many numbers, each in the type's range. */
int rb_nrrd_read(const rb_nrrd *h, float *out);

#endif
