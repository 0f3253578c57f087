/* Filter and volume specs: never a crash, and a parsed filter's canonical spec parses back to
 * the same filter. */
#include "fuzz.h"

#include "common.h"
#include "catalogue/catalogue.h"
#include "catalogue/volume.h"

#include <string.h>

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc, (void)argv;
    fuzz_quiet();
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char text[1024], canon[512];
    if (size >= sizeof text) return 0;
    memcpy(text, data, size);
    text[size] = '\0';
    rb_filter f, g;
    /* a pass-band spec runs the LP (a third of a second): its parsing is the same as every
     * family's, so the fuzzer keeps to the fast ones */
    if (!strstr(text, "passband") && rb_filter_parse(text, &f) == RB_OK) {
        rb_filter_format(&f, canon, sizeof canon);
        if (rb_filter_parse(canon, &g) != RB_OK || g.family != f.family || g.radius != f.radius ||
            memcmp(g.p, f.p, sizeof f.p) != 0)
            abort();
    }
    rb_volume v;
    if (rb_volume_parse(text, &v) == RB_OK) rb_volume_format(&v, canon, sizeof canon);
    return 0;
}
