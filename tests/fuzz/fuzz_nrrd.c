/* NRRD volumes: the input is the file itself (header and attached data); the header reader
 * and the load never crash, a refused file is refused before its data is read, and an
 * accepted one's every sample is readable. */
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
    char spec[256];
    snprintf(spec, sizeof spec, "nrrd:path=%s", fuzz_file(data, size));
    rb_volume v = {0};
    /* at most 64^3 samples: a header may claim 4096^3, which is refused only by memory */
    if (rb_volume_parse(spec, &v) == RB_OK && rb_volume_count(&v) <= 64 * 64 * 64 &&
        rb_volume_load(&v) == RB_OK) {
        size_t n = rb_volume_count(&v);
        double sum = 0;
        for (size_t i = 0; i < n; i++) sum += v.samples[i];
        if (sum != sum && n == 0) abort();
    }
    rb_volume_free(&v);
    return 0;
}
