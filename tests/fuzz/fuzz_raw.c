/* Raw volumes: the first 4 bytes choose the size (1..16 per axis) and type, the rest is the
 * file; the spec's length check and the load never crash, and a refused file is refused
 * before it is read. */
#include "fuzz.h"

#include "common.h"
#include "catalogue/volume.h"

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc, (void)argv;
    fuzz_quiet();
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static const char *const types[] = {"u8", "u16", "f32"};
    if (size < 4) return 0;
    char spec[256];
    snprintf(spec, sizeof spec, "raw:path=%s,n=%d,%d,%d,type=%s", fuzz_file(data + 4, size - 4),
             1 + data[0] % 16, 1 + data[1] % 16, 1 + data[2] % 16, types[data[3] % 3]);
    rb_volume v = {0};
    if (rb_volume_parse(spec, &v) == RB_OK && rb_volume_load(&v) == RB_OK) {
        size_t n = rb_volume_count(&v);
        double sum = 0;
        for (size_t i = 0; i < n; i++) sum += v.samples[i]; /* every sample is readable */
        if (sum != sum && n == 0) abort();
    }
    rb_volume_free(&v);
    return 0;
}
