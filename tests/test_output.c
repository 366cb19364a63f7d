/* Tests of the output module (src/output.c). */
#include <cjson/cJSON.h>
#include <dirent.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#include "bumpsim/output.h"
#include "bumpsim/scenario.h"
#include "bumpsim/study.h"

/* bs_format_number(v) against printf's "%.9g" (glibc: correctly rounded
 * from the exact binary value, ties to even), with the one documented
 * difference: -0 is written "0". Returns 1 when they agree; checks the
 * length returned. */
static int same_as_printf(double v)
{
    char a[64], b[64];
    memset(a, 'x', sizeof a);
    int n = bs_format_number(a, v);
    snprintf(b, sizeof b, "%.9g", v);
    if (v == 0)
        strcpy(b, "0");
    if (n != (int)strlen(a) || strcmp(a, b) != 0) {
        print_error("%a: bs_format_number \"%s\" (%d), %%.9g \"%s\"\n", v, a, n, b);
        return 0;
    }
    return 1;
}

static uint64_t xorshift64(uint64_t *x)
{
    *x ^= *x << 13;
    *x ^= *x >> 7;
    *x ^= *x << 17;
    return *x;
}

/* Chosen values: the three layouts and their borders (1e-4 fixed, below it
 * an exponent; 9 integer digits fixed, 10 an exponent), the carries to the
 * next power of ten (999999999.5 and 9.999999995e-5 round up, a little less
 * does not), the edges of the exact path (2^-63 and 2^30 and their
 * neighbours), exact ties at the ninth digit (rounded to even by printf:
 * 2^-14 = 6.103515625e-05 down to ...562, 12345678.25, 617283943.5,
 * 1234567885; and near ties that are not: 1.0000000005), subnormals, the
 * extremes, the edge of the exact path at 2^-61 (below it snprintf), the
 * carry from 8 to 9 integer digits and ties among 9 integer digits,
 * signed zeros, NaN and infinities. */
static void test_format_number(void **state)
{
    (void)state;
    const double vals[] = {
        1e-4, 9.99999999e-5, 9.999999995e-5, 9.9999999949e-5, 1e9, 999999999.4, 999999999.5,
        999999999.49999994, 999999999, 1e8, 99999999.95, 99999999.949999988, 1.5, 0.1, 100,
        123456789, 1234567890, 1234567885, 1234567895, 617283942.5, 617283943.5, 12345678.25,
        12345678.75, 0.001220703125, 6.103515625e-05, 3.0517578125e-05, 1.52587890625e-05,
        7.62939453125e-06, 1.0000000005, 1.0000000015, 2.5000000005, 1e-23, -2.5e-13, 7651.8,
        0.0369188179, 5e-324, 2.2250738585072009e-308, 2.2250738585072014e-308, 1e300,
        -1e-300, 1.7976931348623157e308, 0.30000000000000004, 1, -1, 10, 2.5e-5, 3e8,
        0x1p-63, 0x1.fffffffffffffp-64, 0x1.0000000000001p-63, 0x1p30, 0x1.fffffffffffffp29,
        1e-19, 1.08420217e-19, 1e-20, 1073741823.5, 536870912, 0x1.fffffffffffffp-1,
        0x1p-61, 0x1.fffffffffffffp-62, 0x1.0000000000001p-61, 0x1.fffffffffffffp-61, 0x1p-60,
        99999999.5, 99999999.4, 12345678, 100000000, 123456789.5, 123456788.5, 10000000.5,
        0.0,
        -0.0, NAN, -NAN, INFINITY, -INFINITY};
    for (size_t i = 0; i < sizeof vals / sizeof vals[0]; i++) {
        assert_true(same_as_printf(vals[i]));
        assert_true(same_as_printf(-vals[i]));
    }
    char a[64];
    bs_format_number(a, -0.0);
    assert_string_equal(a, "0");
    /* the ties above are ties: printf rounds them to even, so a formatter
     * rounding half away from zero (as this one did before) fails here */
    bs_format_number(a, 6.103515625e-05);
    assert_string_equal(a, "6.10351562e-05");
    bs_format_number(a, 1234567885);
    assert_string_equal(a, "1.23456788e+09");
    bs_format_number(a, 617283943.5);
    assert_string_equal(a, "617283944");
    bs_format_number(a, 12345678.25);
    assert_string_equal(a, "12345678.2");
}

/* Random doubles: 10^6 from random bit patterns (every exponent, subnormals,
 * NaNs and infinities included), 10^6 uniform in the exact path's binades
 * 2^-63 .. 2^30 (where the text is computed, not delegated), 10^6 of the
 * form printf used to write numbers in the series (a decimal of 1 to 12
 * significant digits times a power of ten), and 126 000 exact ties at the ninth
 * digit of every decimal magnitude the exact path can hold (dyadic numbers
 * with 10 significant digits, the tenth a 5) and their neighbours: the text
 * is %.9g's every time, and reads back within half a unit of the ninth
 * digit. */
static void test_format_number_random(void **state)
{
    (void)state;
    uint64_t x = 0x9E3779B97F4A7C15u;
    for (long i = 0; i < 1000000; i++) {
        uint64_t b = xorshift64(&x);
        double v;
        memcpy(&v, &b, sizeof v);
        assert_true(same_as_printf(v));
    }
    for (long i = 0; i < 1000000; i++) {
        uint64_t b = xorshift64(&x);
        int be = 960 + (int)((b >> 52) % 93); /* 2^-63 .. 2^30 */
        b = (b & 0x800FFFFFFFFFFFFFu) | ((uint64_t)be << 52);
        double v;
        memcpy(&v, &b, sizeof v);
        assert_true(same_as_printf(v));
        char a[64];
        bs_format_number(a, v);
        double unit = pow(10, floor(log10(fabs(v))) - 8);
        assert_true(fabs(strtod(a, NULL) - v) <= 0.5000001 * unit);
    }
    for (long i = 0; i < 1000000; i++) {
        uint64_t b = xorshift64(&x);
        int digits = 1 + (int)(b % 12);
        double mant = (double)((b >> 8) % (uint64_t)pow(10, digits));
        double v = mant * pow(10, (int)((b >> 50) % 50) - 30 - digits);
        assert_true(same_as_printf(v));
    }
    /* ties: v = (10 q + 5) 10^j with q of nine digits. For j < 0, 10 q + 5 =
     * 5 o (o = 2 q + 1 odd) and 10^j = 2^j 5^j, so v = o 5^(j+1) 2^j is a
     * double when 5^(-j-1) divides o: v = (2 t + 1) 2^j with o = (2 t + 1)
     * 5^(-j-1) (possible for -14 <= j <= -1, decimal exponents -5 .. 8).
     * For j >= 0 they are integers. */
    long ties = 0;
    for (int j = -14; j <= 3; j++) {
        uint64_t p5 = 1;
        for (int i = 0; i < -j - 1; i++)
            p5 *= 5;
        uint64_t lo = (200000001 + p5 - 1) / p5, hi = 1999999999 / p5; /* 2 t + 1 in [lo, hi] */
        for (int i = 0; i < 7000; i++) {
            double v;
            if (j < 0) {
                uint64_t odd = lo + xorshift64(&x) % (hi - lo + 1);
                odd |= 1;
                if (odd > hi)
                    odd -= 2;
                v = ldexp((double)odd, j);
            } else {
                uint64_t q = 100000000 + xorshift64(&x) % 900000000;
                v = (double)(10 * q + 5) * pow(10, j);
            }
            ties++;
            assert_true(same_as_printf(v));
            assert_true(same_as_printf(nextafter(v, 0)));
            assert_true(same_as_printf(nextafter(v, INFINITY)));
        }
    }
    assert_true(ties == 18 * 7000);
}

/* Every binary exponent, at a power of two, at its neighbours and inside
 * its octave: %.9g's text (the decimal exponent comes from a table by the
 * binary one, so each entry needs to be right); and every power of ten of
 * the exact path with its neighbours (a binade holding a power of ten
 * takes a second product for the values above it). */
static void test_format_number_every_exponent(void **state)
{
    (void)state;
    int tested = 0;
    for (int e2 = -1074; e2 <= 1023; e2++) {
        double p2 = ldexp(1.0, e2);
        double vs[] = {p2, nextafter(p2, 0), nextafter(p2, INFINITY), -p2, p2 * 1.7};
        for (size_t i = 0; i < sizeof vs / sizeof vs[0]; i++) {
            tested++;
            assert_true(same_as_printf(vs[i]));
        }
    }
    assert_true(tested > 10000);
    /* every power of ten the exact path can meet, and its neighbours */
    for (int d = -20; d <= 10; d++) {
        char s[16];
        snprintf(s, sizeof s, "1e%d", d);
        double p10 = strtod(s, NULL);
        assert_true(same_as_printf(p10));
        assert_true(same_as_printf(nextafter(p10, 0)));
        assert_true(same_as_printf(nextafter(p10, INFINITY)));
    }
}

/* bs_format_row: the same text as bs_format_number on each value, joined
 * by sep and ended by end, for rows of 1 to 16 values of every layout
 * (integers, 1 to 9 integer digits with and without fraction, 0.000ddd,
 * exponents, zeros, NaN, infinities), and nothing written past the 32 n
 * chars it may use; bs_format_rows the same as one bs_format_row a row. */
static void test_format_row(void **state)
{
    (void)state;
    uint64_t x = 0x2545F4914F6CDD1Du;
    double v[16];
    char got[16 * 32 + 64], want[16 * 40];
    for (long it = 0; it < 200000; it++) {
        size_t n = 1 + xorshift64(&x) % 16;
        for (size_t i = 0; i < n; i++) {
            uint64_t b = xorshift64(&x);
            switch (b % 6) {
            case 0: /* an integer, 1 to 10 digits */
                v[i] = (double)((b >> 8) % (uint64_t)pow(10, 1 + (int)((b >> 4) % 10)));
                break;
            case 1: /* a short decimal of every magnitude the layouts meet */
                v[i] = (double)((b >> 8) % 100000) * pow(10, (int)((b >> 40) % 24) - 16);
                break;
            case 2: { /* random bits in the exact path's binades */
                int be = 960 + (int)((b >> 52) % 93);
                b = (b & 0x800FFFFFFFFFFFFFu) | ((uint64_t)be << 52);
                memcpy(&v[i], &b, sizeof b);
                break;
            }
            case 3: /* random bits anywhere */
                memcpy(&v[i], &b, sizeof b);
                break;
            case 4:
                v[i] = (b >> 8) % 3 == 0 ? 0.0 : (b >> 8) % 3 == 1 ? -0.0 : INFINITY;
                break;
            default: /* 1 <= |v| < 10^9 with a fraction */
                v[i] = ldexp((double)(b >> 11), -(int)((b >> 3) % 53)) * ((b & 1) ? -1 : 1);
                break;
            }
        }
        char sep = it % 2 ? ',' : ' ', end = it % 3 ? '\n' : ' ';
        memset(got, 'x', sizeof got);
        size_t len = bs_format_row(got, v, n, sep, end);
        size_t wl = 0;
        for (size_t i = 0; i < n; i++) {
            wl += (size_t)bs_format_number(want + wl, v[i]);
            want[wl++] = i + 1 < n ? sep : end;
        }
        assert_int_equal(len, wl);
        assert_memory_equal(got, want, wl);
        for (size_t i = 32 * n; i < sizeof got; i++)
            assert_true(got[i] == 'x');
        /* the same values as r rows of c (r c <= n, c from 1 to n):
         * bs_format_rows is r bs_format_row calls */
        size_t c = 1 + it % n, r = n / c;
        memset(got, 'x', sizeof got);
        len = bs_format_rows(got, v, r, c, sep, end);
        wl = 0;
        for (size_t j = 0; j < r; j++)
            wl += bs_format_row(want + wl, v + j * c, c, sep, end);
        assert_int_equal(len, wl);
        assert_memory_equal(got, want, wl);
        for (size_t i = 32 * r * c; i < sizeof got; i++)
            assert_true(got[i] == 'x');
    }
    /* no rows, no columns: nothing written */
    memset(got, 'x', sizeof got);
    assert_int_equal(bs_format_rows(got, v, 0, 3, ',', '\n'), 0);
    assert_int_equal(bs_format_rows(got, v, 3, 0, ',', '\n'), 0);
    assert_int_equal(bs_format_row(got, v, 0, ',', '\n'), 0);
    assert_true(got[0] == 'x');
}

/* The digits come from m, the nine-digit rounded value, by quotients
 * m / 10^8 and (m mod 10^8) / 10^4 taken as a multiply and a shift; such a
 * quotient with a multiplier rounded up is furthest from the true one at
 * m = q d - 1 (largest remainder and largest m for its q), one rounded
 * down at m = q d, so checking every such m checks them all: q 10^8 - 1,
 * q 10^8 for q = 1 .. 10 and 10^8 + q 10^4 - 1, 10^8 + q 10^4 for
 * q = 1 .. 10^4, as integers (m is the value itself), and the same scaled
 * by 2^-20 (m the first nine digits of another binade's value). */
static void test_format_number_quotients(void **state)
{
    (void)state;
    for (uint64_t q = 1; q <= 10; q++) {
        for (int d = -1; d <= 0; d++) {
            double v = (double)(q * 100000000 + d);
            assert_true(same_as_printf(v));
            assert_true(same_as_printf(v * 0x1p-20));
        }
    }
    for (uint64_t q = 1; q <= 10000; q++) {
        for (int d = -1; d <= 0; d++) {
            double v = (double)(100000000 + q * 10000 + d);
            assert_true(same_as_printf(v));
            assert_true(same_as_printf(v * 0x1p-20));
        }
    }
}

static char *slurp(const char *path)
{
    FILE *fp = fopen(path, "r");
    if (!fp)
        return NULL;
    fseek(fp, 0, SEEK_END);
    long n = ftell(fp);
    fseek(fp, 0, SEEK_SET);
    char *s = malloc(n + 1);
    size_t got = fread(s, 1, n, fp);
    s[got] = '\0';
    fclose(fp);
    return s;
}

/* The series CSV: every number as bs_format_number writes it, the contact
 * counts as %d would (including zero, large and negative values), also
 * where the speed or the count repeats the row before's (their text is
 * copied then) and where it changes back. */
static void test_series_csv_text(void **state)
{
    (void)state;
    bs_series s;
    bs_series_init(&s);
    const size_t n = 9;
    double *cols[12];
    s.n = s.cap = n;
    s.t = malloc(n * sizeof(double));
    s.x = malloc(n * sizeof(double));
    s.v = malloc(n * sizeof(double));
    s.zb = malloc(n * sizeof(double));
    s.zw = malloc(n * sizeof(double));
    s.azb = malloc(n * sizeof(double));
    s.axb = malloc(n * sizeof(double));
    s.azw = malloc(n * sizeof(double));
    s.fx = malloc(n * sizeof(double));
    s.fz = malloc(n * sizeof(double));
    s.susp = malloc(n * sizeof(double));
    s.tdefl = malloc(n * sizeof(double));
    s.contact = malloc(n * sizeof(int));
    double *all[12] = {s.t, s.x, s.v, s.zb, s.zw, s.azb, s.axb, s.azw, s.fx, s.fz, s.susp,
                       s.tdefl};
    memcpy(cols, all, sizeof cols);
    const int contact[] = {0, 0, 7, 7, 123456, 123456, -5, -2147483647 - 1, 0};
    for (size_t i = 0; i < n; i++) {
        for (int c = 0; c < 12; c++)
            cols[c][i] = (c + 1) * 1.2345678912345 * pow(10, (int)i * 3 - 12) * (c % 2 ? -1 : 1);
        s.contact[i] = contact[i];
    }
    s.v[1] = s.v[0]; /* the speed repeats, changes, repeats, and comes back */
    s.v[3] = s.v[2];
    s.v[4] = s.v[2];
    s.v[6] = s.v[0];
    char path[] = "/tmp/bumpsim-test-series-XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    close(fd);
    bs_error e;
    assert_int_equal(bs_write_series_csv(path, &s, &e), BS_OK);
    char *csv = slurp(path);
    assert_non_null(csv);
    char *line = strchr(csv, '\n') + 1;
    for (size_t i = 0; i < n; i++) {
        char want[1024], num[64];
        want[0] = '\0';
        for (int c = 0; c < 12; c++) {
            bs_format_number(num, cols[c][i]);
            strcat(want, num);
            strcat(want, ",");
        }
        snprintf(num, sizeof num, "%d\n", contact[i]);
        strcat(want, num);
        assert_memory_equal(line, want, strlen(want));
        line += strlen(want);
    }
    assert_true(*line == '\0');
    free(csv);
    remove(path);
    bs_series_free(&s);
}

/* A study's files: complete, parseable, with the documented keys, and no
 * temporary files left behind. */
static void test_study_files(void **state)
{
    (void)state;
    char dir[] = "/tmp/bumpsim-test-output-XXXXXX";
    assert_non_null(mkdtemp(dir));
    char sub[256];
    snprintf(sub, sizeof sub, "%s/a/b", dir);
    bs_scenario sc = bs_scenario_default();
    sc.speeds_kmh.n = 2;
    sc.speeds_kmh.v[0] = 12.5;
    sc.speeds_kmh.v[1] = 30;
    sc.run.settle_time = 0.5;
    bs_study st;
    bs_error e;
    assert_int_equal(bs_study_run(&sc, 1, &st, &e), BS_OK);
    assert_int_equal(bs_study_write(&st, sub, &e), BS_OK);
    char path[512];
    snprintf(path, sizeof path, "%s/summary.json", sub);
    char *json = slurp(path);
    assert_non_null(json);
    cJSON *root = cJSON_Parse(json);
    assert_non_null(root);
    cJSON *runs = cJSON_GetObjectItem(root, "runs");
    assert_int_equal(cJSON_GetArraySize(runs), 2);
    const char *keys[] = {"speed_kmh", "body_az_max_ms2", "body_az_min_ms2", "body_ax_min_ms2",
                          "body_ax_max_ms2", "wheel_az_max_ms2", "tire_fz_max_n",
                          "tire_fz_min_n", "suspension_travel_max_m", "exit_speed_kmh",
                          "liftoff_s", "rim_contact", "events", "stats"};
    for (int r = 0; r < 2; r++) {
        cJSON *run = cJSON_GetArrayItem(runs, r);
        for (size_t k = 0; k < sizeof keys / sizeof keys[0]; k++)
            assert_non_null(cJSON_GetObjectItem(run, keys[k]));
        cJSON *stats = cJSON_GetObjectItem(run, "stats");
        assert_true(cJSON_GetObjectItem(stats, "steps")->valuedouble > 0);
        assert_true(cJSON_GetObjectItem(stats, "tire_solves")->valuedouble > 0);
        assert_true(cJSON_GetObjectItem(stats, "wall_s")->valuedouble > 0);
        assert_true(fabs(cJSON_GetObjectItem(run, "body_az_max_ms2")->valuedouble -
                         st.runs[r].body_az_max_ms2) < 1e-9 * fabs(st.runs[r].body_az_max_ms2));
    }
    cJSON_Delete(root);
    free(json);
    /* the series: header, one row per sample, values as in memory */
    snprintf(path, sizeof path, "%s/series_12.5kmh.csv", sub);
    char *csv = slurp(path);
    assert_non_null(csv);
    size_t hl = strlen(bs_series_csv_header());
    assert_memory_equal(csv, bs_series_csv_header(), hl);
    size_t lines = 0;
    for (char *c = csv; *c; c++)
        lines += *c == '\n';
    assert_int_equal(lines, st.series[0].n + 1);
    free(csv);
    snprintf(path, sizeof path, "%s/summary.csv", sub);
    csv = slurp(path);
    assert_non_null(csv);
    assert_non_null(strstr(csv, "speed_kmh,body_az_max_ms2,body_az_min_ms2"));
    free(csv);
    /* the effective scenario reads back to the same study */
    snprintf(path, sizeof path, "%s/scenario.ini", sub);
    bs_scenario back = bs_scenario_default();
    assert_int_equal(bs_scenario_load(&back, path, &e), BS_OK);
    assert_int_equal(back.speeds_kmh.n, 2);
    assert_true(back.speeds_kmh.v[0] == 12.5);
    assert_true(back.run.settle_time == 0.5);
    /* only the five files (two series, two summaries, the scenario): no temporary left */
    DIR *d = opendir(sub);
    int count = 0;
    struct dirent *de;
    while ((de = readdir(d)))
        if (de->d_name[0] != '.')
            count++;
    closedir(d);
    assert_int_equal(count, 5);
    /* an output directory that cannot be made */
    snprintf(path, sizeof path, "%s/summary.csv/x", sub);
    assert_int_equal(bs_study_write(&st, path, &e), BS_EIO);
    bs_study_free(&st);
    char cmd[600];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    assert_int_equal(system(cmd), 0);
}

/* One writer per output directory: a second lock (another open file
 * description, as another process has) is refused while the first is held,
 * after waiting as long as asked, and taken once it is released. */
static void test_output_dir_lock(void **state)
{
    (void)state;
    char dir[] = "/tmp/bs_lock_XXXXXX";
    assert_non_null(mkdtemp(dir));
    char sub[64];
    snprintf(sub, sizeof sub, "%s/a/b", dir);
    int fd1 = -1, fd2 = -1, busy = -1;
    bs_error err;
    assert_int_equal(bs_output_dir_lock(sub, 0, &fd1, &busy, &err), BS_OK); /* makes a/b */
    assert_true(fd1 >= 0);
    assert_int_equal(busy, 0);
    assert_int_equal(bs_output_dir_lock(sub, 0, &fd2, &busy, &err), BS_EIO);
    assert_int_equal(busy, 1);
    assert_int_equal(fd2, -1);
    assert_non_null(strstr(err.message, "another bumpsim"));
    assert_int_equal(bs_output_dir_lock(sub, 0.2, &fd2, &busy, &err), BS_EIO); /* waits 0.2 s */
    assert_non_null(strstr(err.message, "after 0 s"));
    bs_output_dir_unlock(fd1);
    assert_int_equal(bs_output_dir_lock(sub, 0, &fd2, &busy, &err), BS_OK);
    bs_output_dir_unlock(fd2);
    bs_output_dir_unlock(-1);
    /* the lock file a symbolic link: refused, not busy */
    char lock[96], other[64];
    snprintf(lock, sizeof lock, "%s/a/b/%s", dir, BS_OUTPUT_LOCK_NAME);
    snprintf(other, sizeof other, "%s/other", dir);
    assert_int_equal(unlink(lock), 0);
    assert_int_equal(symlink(other, lock), 0);
    assert_int_equal(bs_output_dir_lock(sub, 0, &fd1, &busy, &err), BS_EIO);
    assert_int_equal(busy, 0);
    assert_int_equal(access(other, F_OK), -1); /* nothing created through it */
    unlink(lock);
    snprintf(other, sizeof other, "%s/a/b", dir);
    rmdir(other);
    snprintf(other, sizeof other, "%s/a", dir);
    rmdir(other);
    rmdir(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_format_number),
        cmocka_unit_test(test_format_number_random),
        cmocka_unit_test(test_format_number_every_exponent),
        cmocka_unit_test(test_format_number_quotients),
        cmocka_unit_test(test_format_row),
        cmocka_unit_test(test_series_csv_text),
        cmocka_unit_test(test_study_files),
        cmocka_unit_test(test_output_dir_lock),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
