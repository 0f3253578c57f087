/* The points file reader (probe --points): any bytes give points or a refusal. */
#include "fuzz.h"

#include "io/csv.h"

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc, (void)argv;
    fuzz_quiet();
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    double *xyz = NULL;
    size_t count = 0;
    if (rb_csv_read_points(fuzz_file(data, size), &xyz, &count) == 0) {
        for (size_t i = 0; i < 3 * count; i++)
            if (xyz[i] != xyz[i]) abort(); /* accepted numbers are finite */
    }
    free(xyz);
    return 0;
}
