/* 8-bit grey PNG output through libpng, with tEXt chunks, written atomically (named rb_png.h
 * so that <png.h> stays libpng's). */
#ifndef RB_PNG_H
#define RB_PNG_H

typedef struct {
    const char *key, *text;
} rb_png_text;

/* Writes width x height grey bytes (row-major, top row first) to path (temporary + rename).
 * RB_ERR_RUNTIME with a message if libpng or the file system fails. */
int rb_png_write(const char *path, int width, int height, const unsigned char *grey,
                 const rb_png_text *texts, int ntexts);

#endif
