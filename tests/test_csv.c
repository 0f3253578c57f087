/* CSV (SPEC §8, §10): RFC 4180 fields, points files, outputs that are all or nothing. */
#include "testutil.h"

#include "common.h"
#include "io/csv.h"
#include "io/number.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static char dir[] = "/tmp/rb_test_csvXXXXXX";

static int make_dir(void **state)
{
    (void)state;
    return mkdtemp(dir) ? 0 : -1;
}

static int remove_dir(void **state)
{
    (void)state;
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    return system(cmd);
}

static void path_in_dir(char *buf, size_t size, const char *name)
{
    snprintf(buf, size, "%s/%s", dir, name);
}

static void write_text(const char *path, const char *text)
{
    FILE *fp = fopen(path, "wb");
    assert_non_null(fp);
    fputs(text, fp);
    fclose(fp);
}

static char *read_text(const char *path)
{
    static char buf[4096];
    FILE *fp = fopen(path, "rb");
    if (!fp) return NULL;
    size_t n = fread(buf, 1, sizeof buf - 1, fp);
    buf[n] = '\0';
    fclose(fp);
    return buf;
}

static void test_fields_quoted_per_rfc4180(void **state)
{
    (void)state;
    char path[256];
    path_in_dir(path, sizeof path, "fields.csv");
    FILE *fp = fopen(path, "w");
    assert_non_null(fp);
    rb_csv_field(fp, "cubic:B=1,C=0");
    fputc(',', fp);
    rb_csv_field(fp, "say \"hi\"");
    fputc(',', fp);
    rb_csv_field(fp, "tent");
    fputc(',', fp);
    rb_csv_number(fp, 0.1);
    fclose(fp);
    assert_string_equal(read_text(path), "\"cubic:B=1,C=0\",\"say \"\"hi\"\"\",tent,0.1");
}

/* Numbers as their shortest exact text: whole numbers plainly (20, not 2e+01), an exponent only
 * where it is shorter, the fewest digits that read back. */
static void test_numbers_are_their_shortest_exact_text(void **state)
{
    (void)state;
    static const struct {
        double v;
        const char *text;
    } cases[] = {{20, "20"},         {420, "420"},     {256000, "256000"}, {1024000, "1024000"},
                 {1123128, "1123128"}, {-40, "-40"},   {1e-05, "1e-05"},   {1e20, "1e+20"},
                 {0.1, "0.1"},        {-0.0, "0"},     {0.25, "0.25"},     {1.5e-300, "1.5e-300"},
                 {1.0 / 3, "0.3333333333333333"},      {123456789012, "123456789012"}};
    char buf[64];
    for (size_t i = 0; i < sizeof cases / sizeof *cases; i++) {
        rb_format_double(buf, sizeof buf, cases[i].v);
        assert_string_equal(buf, cases[i].text);
    }
    rb_format_float(buf, sizeof buf, 3e2f);
    assert_string_equal(buf, "300");
    rb_format_float(buf, sizeof buf, 0.1f);
    assert_string_equal(buf, "0.1");
}

/* A number to the places its computation holds: rounded there, then the shortest text that
 * reads back (no trailing zeros); what rounds to 0 is 0, of either sign (issue 26: ripples of
 * 4.5e-17 and 9e-50 were rounding noise printed as values). */
static void test_rounded_numbers_print_only_their_places(void **state)
{
    (void)state;
    const struct {
        double v;
        int places;
        const char *text;
    } cases[] = {
        {0.8418645453402908, 12, "0.84186454534"}, /* the twelfth place is 0 */
        {0.04999999999999938, 12, "0.05"},
        {1.4731176209592522e-05, 12, "1.4731176e-05"},
        {4.484263396115749e-17, 12, "0"},
        {-3e-17, 12, "0"},
        {0.8418645453402908, 5, "0.84186"},
        {-0.0004755041995393, 5, "-0.00048"},
        {21.5, 12, "21.5"},
        {2, 0, "2"},
    };
    char path[256];
    path_in_dir(path, sizeof path, "rounded.csv");
    for (size_t i = 0; i < RB_COUNT(cases); i++) {
        FILE *fp = fopen(path, "w");
        assert_non_null(fp);
        rb_csv_rounded(fp, cases[i].v, cases[i].places);
        fclose(fp);
        assert_string_equal(read_text(path), cases[i].text);
    }
}

static void test_reads_points_with_crlf_and_bom(void **state)
{
    (void)state;
    char path[256];
    double *xyz;
    size_t n;
    path_in_dir(path, sizeof path, "good.csv");
    write_text(path, "\xEF\xBB\xBFx,y,z\r\n0.5,-1,2e-1\r\n\r\n3,4,5\r\n");
    assert_int_equal(rb_csv_read_points(path, &xyz, &n), RB_OK);
    assert_int_equal(n, 2);
    assert_true(xyz[0] == 0.5 && xyz[1] == -1 && xyz[2] == 0.2 && xyz[5] == 5);
    free(xyz);
}

static void test_refuses_bad_points_files(void **state)
{
    (void)state;
    const char *bad[] = {"", "x,y,z\n", "a,b,c\n1,2,3\n", "x,y\n1,2\n", "x,y,z\n1,2\n",
                         "x,y,z\n1,abc,3\n", "x,y,z\n1,2,3,4\n", "x,y,z\n1,2,nan\n",
                         "x,y,z\n1,2,inf\n", "x,y,z\n1,,3\n", "x,y,z\n1,2,3x\n"};
    char path[256];
    path_in_dir(path, sizeof path, "bad.csv");
    for (size_t i = 0; i < RB_COUNT(bad); i++) {
        double *xyz = NULL;
        size_t n;
        write_text(path, bad[i]);
        if (rb_csv_read_points(path, &xyz, &n) != RB_ERR_INPUT) fail_msg("accepted '%s'", bad[i]);
        assert_null(xyz);
    }
    path_in_dir(path, sizeof path, "missing.csv");
    double *xyz;
    size_t n;
    assert_int_equal(rb_csv_read_points(path, &xyz, &n), RB_ERR_INPUT);
}

static void test_output_replaces_target_only_on_commit(void **state)
{
    (void)state;
    char path[256];
    rb_output o;
    path_in_dir(path, sizeof path, "out.csv");
    write_text(path, "old\n");
    assert_int_equal(rb_output_open(&o, path), RB_OK);
    fputs("new\n", o.fp);
    assert_string_equal(read_text(path), "old\n");
    rb_output_abort(&o);
    assert_string_equal(read_text(path), "old\n");
    assert_int_equal(rb_output_open(&o, path), RB_OK);
    fputs("new\n", o.fp);
    assert_int_equal(rb_output_commit(&o), RB_OK);
    assert_string_equal(read_text(path), "new\n");
    /* no temporaries left beside it */
    char cmd[512];
    snprintf(cmd, sizeof cmd, "ls '%s' | grep -q tmp", dir);
    assert_int_not_equal(system(cmd), 0);
}

static void test_output_into_missing_folder_fails(void **state)
{
    (void)state;
    char path[256];
    rb_output o;
    path_in_dir(path, sizeof path, "no/such/folder/out.csv");
    assert_int_equal(rb_output_open(&o, path), RB_ERR_RUNTIME);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fields_quoted_per_rfc4180),
        cmocka_unit_test(test_numbers_are_their_shortest_exact_text),
        cmocka_unit_test(test_rounded_numbers_print_only_their_places),
        cmocka_unit_test(test_reads_points_with_crlf_and_bom),
        cmocka_unit_test(test_refuses_bad_points_files),
        cmocka_unit_test(test_output_replaces_target_only_on_commit),
        cmocka_unit_test(test_output_into_missing_folder_fails),
    };
    return cmocka_run_group_tests(tests, make_dir, remove_dir);
}
