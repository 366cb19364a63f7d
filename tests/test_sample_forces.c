/* run.sample_forces: interpolating the tyre at the output samples inside a
 * step on level road (the default) against solving it at every sample.
 *
 * Issue 13's rule: an interpolated sample force must move the peaks and
 * comfort metrics by less than 0.1 %. Each case runs one scenario both ways
 * and compares every number of summary.json (bs_study_summary_json) but the
 * work counters and wall times: each moves by less than 1e-3 of its scale,
 * the larger magnitude of the value and its max/min partner (a peak's scale
 * is the quantity's range: the forward push of a motorcycle tyre, a few N
 * against a braking force of a kN, is measured against that kN). Events
 * (lift-off, rim contact, stops, scrape) must be the same. Measured on these
 * cases: 4.4e-9 on the paper's study (its F_z max at 8 km/h), no change
 * at all on the others; over every shipped vehicle with every shipped bump
 * at 10, 25, 40 and 60 km/h, coasting and at constant speed (make
 * sample-forces-sweep: 220 scenarios, 880 crossings): at most 9.6e-7.
 *
 * And the interpolation must be in effect: the tyre is solved at fewer than
 * 80 % of the evaluations it takes when solved at every sample. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>
#include <cjson/cJSON.h>

#include "bumpsim/output.h"
#include "bumpsim/scenario.h"
#include "bumpsim/study.h"

#define DATA BUMPSIM_SOURCE_DIR "/data"

static int skipped(const char *key)
{
    static const char *const skip[] = {"wall_s", "rhs_evals", "tire_solves", "belt_solves",
                                       "flat_solves", "steps", "failed_steps", "_per_s"};
    for (size_t k = 0; k < sizeof skip / sizeof skip[0]; k++)
        if (strstr(key, skip[k]))
            return 1;
    return 0;
}

/* The value's max/min partner in the same object (NULL if none). */
static const cJSON *partner(const cJSON *obj, const char *key)
{
    char other[256];
    const char *pairs[2][2] = {{"_max", "_min"}, {"_min", "_max"}};
    for (int k = 0; k < 2; k++) {
        const char *p = strstr(key, pairs[k][0]);
        if (!p || strlen(key) >= sizeof other)
            continue;
        memcpy(other, key, (size_t)(p - key));
        memcpy(other + (p - key), pairs[k][1], 4);
        strcpy(other + (p - key) + 4, p + 4);
        return cJSON_GetObjectItemCaseSensitive(obj, other);
    }
    return NULL;
}

/* Walks a (solved) and b (interpolated) side by side; returns the largest
 * scaled difference and counts the numbers compared. */
static double compare(const cJSON *a, const cJSON *b, const cJSON *parent, const char *key,
                      long *count, char *worst, size_t wsize, double *wmax)
{
    assert_non_null(b);
    if (cJSON_IsObject(a) || cJSON_IsArray(a)) {
        assert_int_equal(cJSON_GetArraySize(a), cJSON_GetArraySize(b));
        double m = 0;
        const cJSON *x;
        int i = 0;
        cJSON_ArrayForEach(x, a) {
            const cJSON *y = cJSON_IsObject(a) ? cJSON_GetObjectItemCaseSensitive(b, x->string)
                                               : cJSON_GetArrayItem(b, i);
            i++;
            double d = compare(x, y, a, x->string ? x->string : key, count, worst, wsize, wmax);
            if (d > m)
                m = d;
        }
        return m;
    }
    if (!cJSON_IsNumber(a)) {
        /* strings, booleans, nulls: identical (event kinds, flags) */
        char *sa = cJSON_PrintUnformatted(a), *sb = cJSON_PrintUnformatted(b);
        if (strcmp(sa, sb))
            print_message("%s: %s against %s\n", key ? key : "?", sa, sb);
        assert_string_equal(sa, sb);
        free(sa);
        free(sb);
        return 0;
    }
    if (key && skipped(key))
        return 0;
    double x = a->valuedouble, y = b->valuedouble, scale = fabs(x);
    const cJSON *o = key && parent && cJSON_IsObject(parent) ? partner(parent, key) : NULL;
    if (o && cJSON_IsNumber(o) && fabs(o->valuedouble) > scale)
        scale = fabs(o->valuedouble);
    (*count)++;
    double d = x == y ? 0 : fabs(x - y) / fmax(scale, 1e-12);
    if (d > *wmax) {
        *wmax = d;
        snprintf(worst, wsize, "%s: %.9g against %.9g", key ? key : "?", x, y);
    }
    return d;
}

typedef struct outcome {
    double worst;      /* largest scaled difference */
    long compared;     /* numbers compared */
    long evals[2];     /* tyre solves per mode: [solve], [interpolate] */
} outcome;

static long tyre_evals(const bs_study *st)
{
    long n = 0;
    for (size_t i = 0; i < st->n; i++)
        n += st->half ? st->half_runs[i].rhs_evals : st->runs[i].rhs_evals;
    return n;
}

/* Runs the scenario (files applied in order, then the settings) both ways. */
static outcome both_ways(const char *const *files, const char *const *sets)
{
    outcome out = {0, 0, {0, 0}};
    cJSON *json[2];
    for (int mode = 0; mode < 2; mode++) {
        bs_scenario s = bs_scenario_default();
        bs_error e;
        for (size_t k = 0; files[k]; k++)
            if (bs_scenario_load(&s, files[k], &e) != BS_OK)
                fail_msg("%s: %s", files[k], e.message);
        for (size_t k = 0; sets[k]; k++)
            if (bs_scenario_set(&s, sets[k], &e) != BS_OK)
                fail_msg("%s: %s", sets[k], e.message);
        s.run.sample_forces = mode == 0 ? BS_SAMPLE_SOLVE : BS_SAMPLE_INTERPOLATE;
        bs_study st;
        if (bs_study_run(&s, 0, &st, &e) != BS_OK)
            fail_msg("study: %s", e.message);
        out.evals[mode] = tyre_evals(&st);
        char *text = bs_study_summary_json(&st, &e);
        assert_non_null(text);
        json[mode] = cJSON_Parse(text);
        assert_non_null(json[mode]);
        free(text);
        bs_study_free(&st);
    }
    char worst[512] = "";
    double wmax = 0;
    out.worst = compare(json[0], json[1], NULL, NULL, &out.compared, worst, sizeof worst, &wmax);
    print_message("%s: %ld numbers, largest change %.2g (%s); tyre solved %ld against %ld times\n",
                  files[1] ? files[1] : files[0], out.compared, out.worst, worst, out.evals[1], out.evals[0]);
    cJSON_Delete(json[0]);
    cJSON_Delete(json[1]);
    return out;
}

static void check(const outcome *o)
{
    assert_true(o->compared > 50);
    assert_true(o->worst < 1e-3);
    assert_true(o->evals[1] < 0.8 * o->evals[0]);
}

/* One vehicle file over one bump file, both ways, checked. */
static void check_pair(const char *vehicle, const char *bump, const char *const *sets)
{
    const char *files[] = {vehicle, bump, NULL};
    outcome o = both_ways(files, sets);
    check(&o);
}

/* The paper's study: the quarter car coasting over the 0.9 m circular bump
 * at 8, 25 and 40 km/h. */
static void paper_study(void **state)
{
    (void)state;
    const char *files[] = {DATA "/paper.ini", NULL};
    const char *sets[] = {NULL};
    outcome o = both_ways(files, sets);
    check(&o);
}

/* Sharp corners: the quarter car over the cleat and up the step. */
static void quarter_car_corners(void **state)
{
    (void)state;
    const char *sets[] = {"run.speeds_kmh=10,30,60", NULL};
    check_pair(DATA "/paper.ini", DATA "/bumps/cleat.ini", sets);
    check_pair(DATA "/paper.ini", DATA "/bumps/step-up.ini", sets);
}

/* The half car with its seated occupants: the medium car's driver on the
 * Watts hump, and the motorcycle (which lifts off and touches its rim) on
 * the Thai short bump, at constant speed as bumpsim assess runs them. */
static void half_car_seats(void **state)
{
    (void)state;
    const char *sets[] = {"run.speeds_kmh=10,30,60", "run.speed_mode=constant", NULL};
    check_pair(DATA "/vehicles/medium-car.ini", DATA "/bumps/watts-hump.ini", sets);
    check_pair(DATA "/vehicles/motorcycle.ini", DATA "/bumps/thai-short.ini", sets);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(paper_study),
        cmocka_unit_test(quarter_car_corners),
        cmocka_unit_test(half_car_seats),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
