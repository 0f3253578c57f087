/* The study file reader (reconbench bench): any bytes give jobs or a refusal. */
#include "fuzz.h"

#include "study/study.h"

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc, (void)argv;
    fuzz_quiet();
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    rb_study s = {0};
    if (rb_study_read(fuzz_file(data, size), &s) == 0)
        for (int i = 0; i < s.count; i++)
            if (s.jobs[i].argc < 1 || !s.jobs[i].argv[0]) abort();
    rb_study_free(&s);
    return 0;
}
