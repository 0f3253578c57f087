#include "io/png.h"

#include "common.h"
#include "io/csv.h"

#include <png.h>
#include <setjmp.h>
#include <stdlib.h>

static void on_png_error(png_structp png, png_const_charp message)
{
    rb_error("libpng: %s", message);
    png_longjmp(png, 1);
}

static void on_png_warning(png_structp png, png_const_charp message)
{
    (void)png;
    (void)message;
}

/* The libpng part, separate so that setjmp sees no variables that change after it. */
static int encode(FILE *fp, int width, int height, const unsigned char *grey,
                  const rb_png_text *texts, int ntexts)
{
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, on_png_error,
                                              on_png_warning);
    png_infop info = png ? png_create_info_struct(png) : NULL;
    png_textp text = calloc(ntexts ? (size_t)ntexts : 1, sizeof *text);
    if (!png || !info || !text) {
        png_destroy_write_struct(&png, info ? &info : NULL);
        free(text);
        rb_error("out of memory for a PNG");
        return RB_ERR_RUNTIME;
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        free(text);
        return RB_ERR_RUNTIME;
    }
    png_init_io(png, fp);
    png_set_IHDR(png, info, (png_uint_32)width, (png_uint_32)height, 8, PNG_COLOR_TYPE_GRAY,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    for (int i = 0; i < ntexts; i++) {
        text[i].compression = PNG_TEXT_COMPRESSION_NONE;
        text[i].key = (png_charp)texts[i].key;
        text[i].text = (png_charp)texts[i].text;
    }
    png_set_text(png, info, text, ntexts);
    png_write_info(png, info);
    for (int y = 0; y < height; y++) png_write_row(png, grey + (size_t)y * width);
    png_write_end(png, info);
    png_destroy_write_struct(&png, &info);
    free(text);
    return RB_OK;
}

int rb_png_write(const char *path, int width, int height, const unsigned char *grey,
                 const rb_png_text *texts, int ntexts)
{
    rb_output out;
    int st = rb_output_open(&out, path);
    if (st) return st;
    if (encode(out.fp, width, height, grey, texts, ntexts)) {
        rb_output_abort(&out);
        return RB_ERR_RUNTIME;
    }
    return rb_output_commit(&out);
}
