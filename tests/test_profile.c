/* Tests of the road-profile module: shapes against their closed forms,
 * heights and rays against brute-force references, and every error path. */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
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

#include "bumpsim/profile.h"
#include "profile_internal.h"

#define PI 3.14159265358979323846

/* ---- helpers ------------------------------------------------------------- */

/* splitmix64: a fixed-seed generator so every run sees the same data. */
static uint64_t rng_state;
static void rng_seed(uint64_t s) { rng_state = s; }
static uint64_t rng_next(void)
{
    uint64_t z = (rng_state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}
/* Uniform in [a, b). */
static double rng_uniform(double a, double b)
{
    return a + (b - a) * ((double)(rng_next() >> 11) * 0x1.0p-53);
}

/* |a - b| <= tol in double precision (cmocka 1.1.5 has only a float one). */
#define assert_near(a, b, tol) assert_near_at((a), (b), (tol), #a, __FILE__, __LINE__)
static void assert_near_at(double a, double b, double tol, const char *what, const char *file,
                           int line)
{
    if (!(fabs(a - b) <= tol))
        fail_msg("%s:%d: %s = %.17g, expected %.17g (tolerance %g)", file, line, what, a, b, tol);
}

static void assert_message_has(const bs_error *err, const char *needle)
{
    if (!strstr(err->message, needle))
        fail_msg("message \"%s\" lacks \"%s\"", err->message, needle);
}

/* A random profile: steps of 0.5-10 mm in x, about one in ten a vertical
 * face (dx = 0) with a jump; z a bounded random walk. */
static bs_profile *random_profile(size_t n, uint64_t seed)
{
    double *x = malloc(n * sizeof *x), *z = malloc(n * sizeof *z);
    assert_non_null(x);
    assert_non_null(z);
    rng_seed(seed);
    x[0] = rng_uniform(-1, 1);
    z[0] = rng_uniform(-0.05, 0.05);
    for (size_t k = 1; k < n; k++) {
        int face = rng_uniform(0, 1) < 0.1;
        x[k] = x[k - 1] + (face ? 0.0 : rng_uniform(0.0005, 0.01));
        double dz = face ? rng_uniform(-0.06, 0.06) : rng_uniform(-0.006, 0.006);
        z[k] = z[k - 1] + dz;
        if (z[k] > 0.2 || z[k] < -0.2)
            z[k] = z[k - 1] - dz;
    }
    bs_error err;
    bs_profile *p = bs_profile_create_polyline(x, z, n, &err);
    assert_non_null(p);
    free(x);
    free(z);
    return p;
}

/* Brute-force height: a linear scan, no binary search, no blocks. */
static double brute_height(const bs_profile *p, double xq)
{
    const double *x = bs_profile_x(p), *z = bs_profile_z(p);
    size_t n = bs_profile_vertex_count(p);
    if (xq < x[0])
        return z[0];
    if (xq > x[n - 1])
        return z[n - 1];
    double m = -INFINITY;
    for (size_t k = 0; k < n; k++)
        if (x[k] == xq)
            m = fmax(m, z[k]);
    if (m > -INFINITY)
        return m;
    for (size_t k = 0; k + 1 < n; k++)
        if (x[k] < xq && xq < x[k + 1])
            return z[k] + (xq - x[k]) / (x[k + 1] - x[k]) * (z[k + 1] - z[k]);
    fail_msg("brute_height: no segment for x = %g", xq);
    return NAN;
}

static double brute_height_max(const bs_profile *p, double a, double b)
{
    const double *x = bs_profile_x(p), *z = bs_profile_z(p);
    size_t n = bs_profile_vertex_count(p);
    double m = fmax(brute_height(p, a), brute_height(p, b));
    for (size_t k = 0; k < n; k++)
        if (a <= x[k] && x[k] <= b)
            m = fmax(m, z[k]);
    return m;
}

/* Brute-force ray: Cramer's rule on every segment, plus both half-lines. */
static int brute_ray(const bs_profile *p, double px, double pz, double ux, double uz,
                     double rho_max, double *rho)
{
    const double *x = bs_profile_x(p), *z = bs_profile_z(p);
    size_t n = bs_profile_vertex_count(p);
    double best = INFINITY;
    for (size_t k = 0; k + 1 < n; k++) {
        double dx = x[k + 1] - x[k], dz = z[k + 1] - z[k];
        double det = uz * dx - ux * dz;
        if (det == 0)
            continue;
        double ax = x[k] - px, az = z[k] - pz;
        double r = (dx * az - dz * ax) / det;
        double t = (ux * az - uz * ax) / det;
        if (t >= 0 && t <= 1 && r > 0 && r <= rho_max && r < best)
            best = r;
    }
    if (uz != 0) {
        double r0 = (z[0] - pz) / uz, rn = (z[n - 1] - pz) / uz;
        if (px + r0 * ux <= x[0] && r0 > 0 && r0 <= rho_max && r0 < best)
            best = r0;
        if (px + rn * ux >= x[n - 1] && rn > 0 && rn <= rho_max && rn < best)
            best = rn;
    }
    if (best == INFINITY)
        return 0;
    *rho = best;
    return 1;
}

static bs_profile *make(const bs_profile_def *d)
{
    bs_error err = {BS_OK, ""};
    bs_profile *p = bs_profile_create(d, &err);
    if (!p)
        fail_msg("bs_profile_create: %s", err.message);
    return p;
}

/* Largest vertical gap |polyline - f| sampled 64 times per segment, over the
 * vertices lo..hi-1 (one bump). */
static double max_vertical_gap(const bs_profile *p, size_t lo, size_t hi,
                               double (*f)(double, const void *), const void *ctx)
{
    const double *x = bs_profile_x(p), *z = bs_profile_z(p);
    double gap = 0;
    for (size_t k = lo; k + 1 < hi; k++) {
        for (int s = 0; s <= 64; s++) {
            double t = s / 64.0, xq = x[k] + t * (x[k + 1] - x[k]);
            double zq = z[k] + t * (z[k + 1] - z[k]);
            gap = fmax(gap, fabs(zq - f(xq, ctx)));
        }
    }
    return gap;
}

typedef struct bump_ctx {
    double start, L, h;
} bump_ctx;

static double exact_circle(double xq, const void *c)
{
    const bump_ctx *b = c;
    double R = (b->L * b->L / 4 + b->h * b->h) / (2 * b->h), u = xq - b->start - b->L / 2;
    return b->h - R + sqrt(fmax(0, R * R - u * u));
}

static double exact_parabola(double xq, const void *c)
{
    const bump_ctx *b = c;
    double u = xq - b->start;
    return 4 * b->h * u * (b->L - u) / (b->L * b->L);
}

static double exact_sinusoid(double xq, const void *c)
{
    const bump_ctx *b = c;
    double s = sin(PI * (xq - b->start) / b->L);
    return b->h * s * s;
}

static size_t argmax_z(const bs_profile *p)
{
    const double *z = bs_profile_z(p);
    size_t best = 0;
    for (size_t k = 1; k < bs_profile_vertex_count(p); k++)
        if (z[k] > z[best])
            best = k;
    return best;
}

static void assert_vertices(const bs_profile *p, const double *x, const double *z, size_t n)
{
    assert_int_equal(bs_profile_vertex_count(p), n);
    for (size_t k = 0; k < n; k++) {
        if (bs_profile_x(p)[k] != x[k] || bs_profile_z(p)[k] != z[k])
            fail_msg("vertex %zu: (%.17g, %.17g), expected (%.17g, %.17g)", k, bs_profile_x(p)[k],
                     bs_profile_z(p)[k], x[k], z[k]);
    }
}

/* ---- definitions and names ----------------------------------------------- */

static void test_default_def(void **state)
{
    (void)state;
    bs_profile_def d = bs_profile_def_default();
    assert_int_equal(d.shape, BS_SHAPE_CIRCULAR);
    assert_true(d.start == 0.0 && d.length == 0.9 && d.height == 0.075);
    assert_int_equal(d.count, 1);
    assert_true(d.tolerance == 1e-6 && d.ramp_slope == 0.125 && d.spacing == 10.0);
    assert_string_equal(d.table_path, "");
    bs_error err;
    assert_int_equal(bs_profile_def_validate(&d, &err), BS_OK);
}

static void test_shape_names(void **state)
{
    (void)state;
    const char *names[] = {"flat", "circular", "parabolic", "sinusoidal",
                           "flat-top", "step", "cleat", "table"};
    for (int i = 0; i < 8; i++) {
        bs_profile_shape s = BS_SHAPE_FLAT;
        assert_string_equal(bs_profile_shape_name((bs_profile_shape)i), names[i]);
        assert_int_equal(bs_profile_shape_parse(names[i], &s), BS_OK);
        assert_int_equal(s, i);
    }
    bs_profile_shape s = BS_SHAPE_STEP;
    assert_int_equal(bs_profile_shape_parse("Flat-Top", &s), BS_OK);
    assert_int_equal(s, BS_SHAPE_FLAT_TOP);
    assert_int_equal(bs_profile_shape_parse("hump", &s), BS_EINVAL);
    assert_int_equal(bs_profile_shape_parse("", &s), BS_EINVAL);
    assert_int_equal(bs_profile_shape_parse(NULL, &s), BS_EINVAL);
    assert_int_equal(s, BS_SHAPE_FLAT_TOP);
    assert_string_equal(bs_profile_shape_name((bs_profile_shape)42), "unknown");
}

/* ---- polylines ------------------------------------------------------------ */

static void test_polyline_basic(void **state)
{
    (void)state;
    double x[] = {0, 1, 1, 2}, z[] = {0, 0, 0.1, 0.1};
    bs_error err;
    bs_profile *p = bs_profile_create_polyline(x, z, 4, &err);
    assert_non_null(p);
    x[0] = 99; /* copied, not kept */
    assert_int_equal(bs_profile_vertex_count(p), 4);
    assert_true(bs_profile_x(p)[0] == 0 && bs_profile_z(p)[2] == 0.1);
    assert_true(bs_profile_x_begin(p) == 0 && bs_profile_x_end(p) == 2);
    assert_int_equal(bs_profile_locate(p, -5), 0);
    assert_int_equal(bs_profile_locate(p, 0.5), 0);
    assert_int_equal(bs_profile_locate(p, 1), 2);
    assert_int_equal(bs_profile_locate(p, 7), 3);
    bs_profile_free(p);
    bs_profile_free(NULL);

    double x1 = 3, z1 = 0.25; /* one vertex: flat road at 0.25 */
    p = bs_profile_create_polyline(&x1, &z1, 1, &err);
    assert_non_null(p);
    assert_true(bs_profile_height(p, -10) == 0.25 && bs_profile_height(p, 3) == 0.25 &&
                bs_profile_height(p, 10) == 0.25);
    assert_true(bs_profile_height_max(p, -1, 9) == 0.25);
    double rho;
    assert_int_equal(bs_profile_ray(p, 0, 1, 0.6, -0.8, 2, &rho), 1);
    assert_near(rho, 0.75 / 0.8, 1e-15);
    bs_profile_free(p);
}

static void test_polyline_errors(void **state)
{
    (void)state;
    bs_error err;
    double x[] = {0, 1, 2}, z[] = {0, 0, 0};
    assert_null(bs_profile_create_polyline(x, z, 0, &err));
    assert_int_equal(err.status, BS_EINVAL);
    assert_message_has(&err, "at least one vertex");

    double xn[] = {0, NAN, 2};
    assert_null(bs_profile_create_polyline(xn, z, 3, &err));
    assert_int_equal(err.status, BS_EINVAL);
    assert_message_has(&err, "vertex 1");

    double zi[] = {0, 0, INFINITY};
    assert_null(bs_profile_create_polyline(x, zi, 3, &err));
    assert_message_has(&err, "vertex 2");

    double xd[] = {0, 1, 0.5};
    assert_null(bs_profile_create_polyline(xd, z, 3, &err));
    assert_int_equal(err.status, BS_EINVAL);
    assert_message_has(&err, "vertex 2");
    assert_message_has(&err, "must not decrease");

    assert_null(bs_profile_create_polyline(NULL, z, 3, &err));
    assert_int_equal(err.status, BS_EINVAL);
    assert_null(bs_profile_create_polyline(x, z, 0, NULL)); /* err may be NULL */
}

/* ---- shapes ----------------------------------------------------------------- */

static void check_circular(double start, double L, double h, double tol)
{
    bs_profile_def d = bs_profile_def_default();
    d.start = start, d.length = L, d.height = h, d.tolerance = tol;
    bs_profile *p = make(&d);
    const double *x = bs_profile_x(p), *z = bs_profile_z(p);
    size_t n = bs_profile_vertex_count(p);
    double R = (L * L / 4 + h * h) / (2 * h), cx = start + L / 2, cz = h - R;

    assert_true(n % 2 == 1 && n >= 3);
    /* Ends and apex exact. */
    assert_true(x[0] == start && z[0] == 0);
    assert_true(x[n - 1] == start + L && z[n - 1] == 0);
    size_t a = argmax_z(p);
    assert_int_equal(a, n / 2);
    assert_true(z[a] == h && x[a] == start + L / 2);
    /* Every vertex on the circle; every chord's midpoint within tol of it. */
    double sag = 0;
    for (size_t k = 0; k < n; k++) {
        double r = hypot(x[k] - cx, z[k] - cz);
        if (fabs(r - R) > 1e-12)
            fail_msg("vertex %zu at distance %.17g from the centre, R = %.17g", k, r, R);
        if (k > 0) {
            assert_true(x[k] > x[k - 1]);
            double mx = (x[k] + x[k - 1]) / 2, mz = (z[k] + z[k - 1]) / 2;
            sag = fmax(sag, R - hypot(mx - cx, mz - cz));
        }
    }
    assert_true(sag <= tol);
    if (n > 3)
        assert_true(sag > 0.5 * tol * (R - h) / R); /* not wildly oversampled */
    /* Vertical gap too. */
    bump_ctx c = {start, L, h};
    assert_true(max_vertical_gap(p, 0, n, exact_circle, &c) <= tol + 1e-15);
    bs_profile_free(p);
}

static void test_circular(void **state)
{
    (void)state;
    check_circular(0, 0.9, 0.075, 1e-6);   /* the paper's bump */
    check_circular(2.5, 3.7, 0.1, 1e-5);   /* UK round-top hump */
    check_circular(-1, 0.4, 0.15, 1e-7);   /* steep: end slope about 74 degrees */
    check_circular(0, 0.9, 0.075, 1.0);    /* coarse: fewest segments, still exact ends */
}

static void check_curved(bs_profile_shape shape, double start, double L, double h, double tol)
{
    bs_profile_def d = bs_profile_def_default();
    d.shape = shape, d.start = start, d.length = L, d.height = h, d.tolerance = tol;
    bs_profile *p = make(&d);
    const double *x = bs_profile_x(p), *z = bs_profile_z(p);
    size_t n = bs_profile_vertex_count(p);
    assert_true(n % 2 == 1);
    assert_true(x[0] == start && z[0] == 0 && x[n - 1] == start + L && z[n - 1] == 0);
    assert_true(x[n / 2] == start + L / 2 && z[n / 2] == h);
    assert_int_equal(argmax_z(p), n / 2);
    bump_ctx c = {start, L, h};
    double gap = max_vertical_gap(p, 0, n, shape == BS_SHAPE_PARABOLIC ? exact_parabola : exact_sinusoid,
                                  &c);
    assert_true(gap <= tol + 1e-15);
    assert_true(gap > 0.5 * tol);
    for (size_t k = 0; k < n; k++) {
        double e = shape == BS_SHAPE_PARABOLIC ? exact_parabola(x[k], &c) : exact_sinusoid(x[k], &c);
        assert_true(fabs(z[k] - e) <= 1e-15);
    }
    bs_profile_free(p);
}

static void test_parabolic(void **state)
{
    (void)state;
    check_curved(BS_SHAPE_PARABOLIC, 0, 3.66, 0.089, 1e-6);
    check_curved(BS_SHAPE_PARABOLIC, 1.5, 0.9, 0.075, 1e-4);
    check_curved(BS_SHAPE_PARABOLIC, 0, 0.9, 0.075, 1e-8);
}

static void test_sinusoidal(void **state)
{
    (void)state;
    check_curved(BS_SHAPE_SINUSOIDAL, 0, 4.8, 0.12, 1e-6);
    check_curved(BS_SHAPE_SINUSOIDAL, -2, 3.7, 0.075, 1e-5);
    check_curved(BS_SHAPE_SINUSOIDAL, 0, 0.9, 0.075, 1e-8);
}

static void test_flat_top(void **state)
{
    (void)state;
    bs_profile_def d = bs_profile_def_default();
    d.shape = BS_SHAPE_FLAT_TOP, d.start = 1, d.length = 2, d.height = 0.1, d.ramp_length = 0.25;
    bs_profile *p = make(&d);
    assert_vertices(p, (double[]){1, 1.25, 2.75, 3}, (double[]){0, 0.1, 0.1, 0}, 4);
    bs_profile_free(p);

    /* 1:8 ramps of a 75 mm table: 0.6 m each. */
    d = bs_profile_def_default();
    d.shape = BS_SHAPE_FLAT_TOP, d.length = 3.7, d.height = 0.075, d.ramp_slope = 0.125;
    p = make(&d);
    assert_vertices(p, (double[]){0, 0.6, 3.7 - 0.6, 3.7}, (double[]){0, 0.075, 0.075, 0}, 4);
    bs_profile_free(p);

    /* No plateau left: a triangle. */
    d.length = 1.2;
    p = make(&d);
    assert_vertices(p, (double[]){0, 0.6, 1.2}, (double[]){0, 0.075, 0}, 3);
    bs_profile_free(p);
}

static void test_step(void **state)
{
    (void)state;
    bs_profile_def d = bs_profile_def_default();
    d.shape = BS_SHAPE_STEP, d.start = 2, d.height = 0.05;
    bs_profile *p = make(&d);
    assert_vertices(p, (double[]){2, 2}, (double[]){0, 0.05}, 2);
    assert_true(bs_profile_height(p, 1.999) == 0);
    assert_true(bs_profile_height(p, 2) == 0.05); /* the higher side */
    assert_true(bs_profile_height(p, 50) == 0.05); /* the road stays up */
    assert_true(bs_profile_height_max(p, 0, 2) == 0.05);
    assert_true(bs_profile_height_max(p, 0, 1.9) == 0);
    bs_profile_free(p);

    d.step_down = 1;
    p = make(&d);
    assert_vertices(p, (double[]){2, 2}, (double[]){0, -0.05}, 2);
    assert_true(bs_profile_height(p, 2) == 0);
    assert_true(bs_profile_height(p, 2.001) == -0.05);
    assert_true(bs_profile_height(p, -7) == 0);
    bs_profile_free(p);
}

static void test_cleat(void **state)
{
    (void)state;
    bs_profile_def d = bs_profile_def_default();
    d.shape = BS_SHAPE_CLEAT, d.start = 1, d.height = 0.02, d.top_width = 0.05;
    bs_profile *p = make(&d); /* vertical faces */
    assert_vertices(p, (double[]){1, 1, 1 + 0.05, 1 + 0.05}, (double[]){0, 0.02, 0.02, 0}, 4);
    assert_true(bs_profile_height(p, 1) == 0.02 && bs_profile_height(p, 1 + 0.05) == 0.02);
    assert_true(bs_profile_height(p, 1.06) == 0);
    bs_profile_free(p);

    d.face_width = 0.25, d.start = 0;
    p = make(&d);
    assert_vertices(p, (double[]){0, 0.25, 0.25 + 0.05, 2 * 0.25 + 0.05}, (double[]){0, 0.02, 0.02, 0}, 4);
    assert_near(bs_profile_height(p, 0.125), 0.01, 1e-17);
    bs_profile_free(p);
}

static void test_flat(void **state)
{
    (void)state;
    bs_profile_def d = bs_profile_def_default();
    d.shape = BS_SHAPE_FLAT, d.start = 5;
    d.height = -1, d.length = 0; /* ignored for flat */
    bs_profile *p = make(&d);
    assert_int_equal(bs_profile_vertex_count(p), 1);
    assert_true(bs_profile_height(p, -100) == 0 && bs_profile_height(p, 100) == 0);
    double rho;
    assert_int_equal(bs_profile_ray(p, 0, 0.3, 0, -1, 0.3135, &rho), 1);
    assert_near(rho, 0.3, 1e-16);
    bs_profile_free(p);
}

static void test_row(void **state)
{
    (void)state;
    bs_profile_def d = bs_profile_def_default();
    d.tolerance = 1e-4;
    bs_profile *one = make(&d);
    size_t m = bs_profile_vertex_count(one);
    bs_profile_free(one);

    d.count = 3, d.spacing = 5, d.start = 1;
    bs_profile *p = make(&d);
    const double *x = bs_profile_x(p), *z = bs_profile_z(p);
    assert_int_equal(bs_profile_vertex_count(p), 3 * m);
    for (size_t i = 0; i < 3; i++) {
        double s = 1 + 5.0 * (double)i;
        assert_true(x[i * m] == s && z[i * m] == 0);
        assert_true(x[i * m + m - 1] == s + 0.9 && z[i * m + m - 1] == 0);
        assert_true(x[i * m + m / 2] == s + 0.45 && z[i * m + m / 2] == 0.075);
        assert_true(bs_profile_height(p, s + 0.45) == 0.075);
        assert_true(bs_profile_height(p, s + 2) == 0); /* flat between bumps */
    }
    bs_profile_free(p);

    /* Touching bumps share a vertex. */
    d.spacing = 0.9, d.start = 0;
    p = make(&d);
    assert_int_equal(bs_profile_vertex_count(p), 3 * m - 2);
    assert_true(bs_profile_x(p)[m - 1] == 0.9 && bs_profile_z(p)[m - 1] == 0);
    assert_true(bs_profile_x_end(p) == 2 * 0.9 + 0.9);
    bs_profile_free(p);

    /* A row of cleats: spacing against 2 face_width + top_width. */
    d = bs_profile_def_default();
    d.shape = BS_SHAPE_CLEAT, d.height = 0.01, d.top_width = 0.1, d.face_width = 0.05;
    d.count = 2, d.spacing = 0.5;
    p = make(&d);
    assert_vertices(p, (double[]){0, 0.05, 0.05 + 0.1, 2 * 0.05 + 0.1, 0.5, 0.5 + 0.05, 0.5 + (0.05 + 0.1), 0.5 + (2 * 0.05 + 0.1)},
                    (double[]){0, 0.01, 0.01, 0, 0, 0.01, 0.01, 0}, 8);
    bs_profile_free(p);
}

/* ---- heights ------------------------------------------------------------------ */

static void test_height(void **state)
{
    (void)state;
    /* A ramp up, a vertical face up, a face down (three vertices at x = 3). */
    double x[] = {0, 1, 2, 2, 3, 3, 3}, z[] = {0.1, 0.3, 0.3, 0.5, 0.5, 0.0, 0.2};
    bs_error err;
    bs_profile *p = bs_profile_create_polyline(x, z, 7, &err);
    assert_non_null(p);
    assert_true(bs_profile_height(p, -1) == 0.1);
    assert_near(bs_profile_height(p, 0.5), 0.2, 1e-16);
    assert_true(bs_profile_height(p, 1) == 0.3);
    assert_true(bs_profile_height(p, 2) == 0.5);  /* face up: higher side */
    assert_true(bs_profile_height(p, 3) == 0.5);  /* face down: higher side */
    assert_true(bs_profile_height(p, 3.5) == 0.2); /* beyond the end */
    assert_true(isnan(bs_profile_height(p, NAN)));

    assert_true(bs_profile_height_max(p, -5, -1) == 0.1);
    assert_true(bs_profile_height_max(p, 0.25, 0.75) == bs_profile_height(p, 0.75));
    assert_true(bs_profile_height_max(p, 0.75, 0.25) == bs_profile_height(p, 0.75));
    assert_true(bs_profile_height_max(p, 1.5, 2) == 0.5);
    assert_true(bs_profile_height_max(p, 1.5, 1.9) == 0.3);
    assert_true(bs_profile_height_max(p, 3, 9) == 0.5);
    assert_true(bs_profile_height_max(p, 3.01, 9) == 0.2);
    bs_profile_free(p);
}

/* bs_profile_flat_under on plateaus, faces and slopes, against its
 * definition written out (round 1's walk: the vertices k0..k1 that bound
 * [xl, xr], the face at xr included, level if they share one height and are
 * at most 17), and against what the tyre relies on: when it says level,
 * the height in (xl, xr] is *zg (the tyre asks at the window's centre; at
 * xl itself a face's higher side may stand, as it always could). */
static int brute_flat_under(const bs_profile *p, double xl, double xr, double *zg)
{
    const double *X = bs_profile_x(p), *Z = bs_profile_z(p);
    size_t n = bs_profile_vertex_count(p);
    if (xr < X[0]) {
        *zg = Z[0];
        return 1;
    }
    if (xl > X[n - 1]) {
        *zg = Z[n - 1];
        return 1;
    }
    size_t k0 = 0;
    for (size_t k = 0; k < n; k++)
        if (X[k] <= xl)
            k0 = k;
    size_t k1 = k0;
    while (k1 + 1 < n && X[k1] < xr)
        k1++;
    while (k1 + 1 < n && X[k1 + 1] == X[k1])
        k1++;
    if (k1 - k0 > 16)
        return 0;
    for (size_t k = k0 + 1; k <= k1; k++)
        if (Z[k] != Z[k0])
            return 0;
    *zg = Z[k0];
    return 1;
}

/* Plateaus of 1..maxrun vertices at 0 or a random height, 5 mm apart,
 * joined by slopes and by vertical faces, into x, z (n vertices); returns
 * the x after the last. */
static double plateaus(double *x, double *z, size_t n, double maxrun)
{
    size_t k = 0;
    double xc = 0.0;
    while (k < n) {
        size_t run = 1 + (size_t)rng_uniform(0, maxrun);
        double h = rng_uniform(0, 1) < 0.5 ? 0.0 : rng_uniform(-0.05, 0.1);
        for (size_t i = 0; i < run && k < n; i++) {
            x[k] = xc;
            z[k++] = h;
            xc += 0.005;
        }
        if (rng_uniform(0, 1) < 0.3)
            xc -= 0.005; /* the next plateau starts at the same x: a face */
    }
    return xc;
}

static void test_flat_under(void **state)
{
    (void)state;
    enum { N = 4000 };
    static double x[N], z[N];
    rng_seed(4242);
    double xc = plateaus(x, z, N, 30);
    bs_error err;
    bs_profile *p = bs_profile_create_polyline(x, z, N, &err);
    assert_non_null(p);
    int level = 0, not_level = 0;
    for (int i = 0; i < 20000; i++) {
        double xl = rng_uniform(-0.5, xc + 0.5);
        if (i % 3 == 0) /* at a vertex: the faces */
            xl = x[(size_t)rng_uniform(0, N)];
        double xr = xl + (i % 5 == 0 ? 0.0 : rng_uniform(0, i % 2 ? 0.1 : 0.7));
        double zg = NAN, zb = NAN;
        int got = bs_profile_flat_under(p, xl, xr, &zg);
        int want = brute_flat_under(p, xl, xr, &zb);
        if (got != want || (got && zg != zb))
            fail_msg("flat_under(%.17g, %.17g) = %d (%g), written out %d (%g)", xl, xr, got, zg,
                     want, zb);
        if (got) {
            level++;
            for (int q = 1; q <= 4 && xr > xl; q++) {
                double xq = xl + (xr - xl) * q / 4;
                if (bs_profile_height(p, xq) != zg)
                    fail_msg("flat_under(%.17g, %.17g) says %g, height(%.17g) = %g", xl, xr, zg,
                             xq, bs_profile_height(p, xq));
            }
        } else {
            not_level++;
        }
    }
    assert_true(level > 2000 && not_level > 2000); /* both kinds were tried */
    bs_profile_free(p);
}

/* Squared distance from (px, pz) to the segment a-b, written out. */
static double brute_seg_dist2(double ax, double az, double bx, double bz, double px, double pz)
{
    double wx = bx - ax, wz = bz - az, ww = wx * wx + wz * wz;
    double s = ww > 0 ? ((px - ax) * wx + (pz - az) * wz) / ww : 0.0;
    s = s < 0 ? 0 : (s > 1 ? 1 : s);
    double dx = ax + s * wx - px, dz = az + s * wz - pz;
    return dx * dx + dz * dz;
}

/* bs_profile_level_in_disk_near against its definition written out: the
 * centre inside a level segment or beyond an end, above that level z0, and
 * every segment not level at z0 (the flat extensions included) farther than
 * r. Near the margin (within 1e-6 of r) either answer is right; elsewhere
 * they must agree, and a yes must always be true. Random plateaus joined by
 * slopes and faces (as test_flat_under), random centres and radii. */
static void test_level_in_disk(void **state)
{
    (void)state;
    enum { N = 600 };
    static double x[N], z[N];
    rng_seed(777);
    double xc = plateaus(x, z, N, 40);
    bs_error err;
    bs_profile *p = bs_profile_create_polyline(x, z, N, &err);
    assert_non_null(p);
    size_t hint = SIZE_MAX;
    int yes = 0, no = 0;
    for (int i = 0; i < 40000; i++) {
        double cx = rng_uniform(-0.3, xc + 0.3), r = rng_uniform(0.01, 0.3);
        /* the centre above the level under it by 0..1.2 r */
        double zu = bs_profile_height(p, cx), cz = zu + rng_uniform(0, 1.2) * r;
        double zg = NAN;
        int got = bs_profile_level_in_disk_near(p, cx, cz, r, &zg, &hint);
        /* the definition */
        int want = 1;
        double z0 = NAN;
        if (cx < x[0]) {
            z0 = z[0];
        } else if (cx > x[N - 1]) {
            z0 = z[N - 1];
        } else {
            size_t k = 0;
            while (k + 1 < N && x[k + 1] <= cx)
                k++;
            if (k + 1 < N && z[k] == z[k + 1] && x[k] != cx)
                z0 = z[k];
            else
                want = 0;
        }
        double d2 = INFINITY;
        if (want && !(cz > z0))
            want = 0;
        if (want) {
            for (size_t k = 0; k + 1 < N; k++)
                if (!(z[k] == z0 && z[k + 1] == z0)) {
                    double d = brute_seg_dist2(x[k], z[k], x[k + 1], z[k + 1], cx, cz);
                    d2 = d < d2 ? d : d2;
                }
            if (z[0] != z0) { /* the extensions as long segments */
                double d = brute_seg_dist2(x[0] - 10, z[0], x[0], z[0], cx, cz);
                d2 = d < d2 ? d : d2;
            }
            if (z[N - 1] != z0) {
                double d = brute_seg_dist2(x[N - 1], z[N - 1], x[N - 1] + 10, z[N - 1], cx, cz);
                d2 = d < d2 ? d : d2;
            }
            want = d2 > r * r;
        }
        if (got && (!want || zg != z0))
            fail_msg("level_in_disk(%.17g, %.17g, r %.17g) = 1 (%g); the nearest other ground is "
                     "at %.17g", cx, cz, r, zg, sqrt(d2));
        int margin = isfinite(d2) && fabs(sqrt(d2) - r) < 1e-6 * r;
        if (!got && want && !margin)
            fail_msg("level_in_disk(%.17g, %.17g, r %.17g) = 0; the nearest other ground is at "
                     "%.17g", cx, cz, r, sqrt(d2));
        if (got)
            yes++;
        else
            no++;
    }
    assert_true(yes > 4000 && no > 4000); /* both kinds were tried */
    /* the paper's bump: the tyre 0.2 m before it sees only the road; with
     * the bump's corner (0, 0) within 0.3 m it does not */
    bs_profile_def d = bs_profile_def_default();
    bs_profile *b = bs_profile_create(&d, &err);
    assert_non_null(b);
    double zg = NAN;
    hint = SIZE_MAX;
    assert_true(bs_profile_level_in_disk_near(b, -0.2, 0.285, 0.3, &zg, &hint) && zg == 0.0);
    assert_false(bs_profile_level_in_disk_near(b, -0.09, 0.285, 0.3, &zg, &hint));
    assert_false(bs_profile_level_in_disk_near(b, 0.45, 0.36, 0.3, &zg, &hint)); /* on top */
    assert_true(bs_profile_level_in_disk_near(b, 1.2, 0.285, 0.3, &zg, &hint) && zg == 0.0);
    assert_false(bs_profile_level_in_disk_near(b, 0.99, 0.285, 0.3, &zg, &hint));
    assert_false(bs_profile_level_in_disk_near(b, -0.2, -0.01, 0.3, &zg, &hint)); /* below */
    bs_profile_free(b);
    bs_profile_free(p);
}

/* bs_profile_locate_near gives bs_profile_locate's answer from any hint
 * (none, stale, out of range, near or far), on a profile with vertical
 * faces (repeated x), at vertices and between them, and leaves that answer
 * in the hint; the hinted height maximum and level test answer as the
 * plain ones. */
static void test_locate_near(void **state)
{
    (void)state;
    enum { N = 500 };
    static double x[N], z[N];
    rng_seed(777);
    double xc = 0.0;
    for (size_t k = 0; k < N; k++) {
        x[k] = xc;
        z[k] = rng_uniform(0, 1) < 0.5 ? 0.0 : rng_uniform(-0.02, 0.08);
        if (rng_uniform(0, 1) < 0.8)
            xc += rng_uniform(0.001, 0.01); /* else the next vertex makes a face */
    }
    bs_error err;
    bs_profile *p = bs_profile_create_polyline(x, z, N, &err);
    assert_non_null(p);
    size_t hint = SIZE_MAX, h0 = SIZE_MAX, h1 = SIZE_MAX, hf = SIZE_MAX;
    double xq = 0.5 * xc;
    for (int i = 0; i < 50000; i++) {
        if (i % 7 == 0)
            xq = rng_uniform(-0.1, xc + 0.1); /* a jump */
        else if (i % 7 == 1)
            xq = x[(size_t)rng_uniform(0, N)]; /* on a vertex */
        else
            xq += rng_uniform(-0.01, 0.01); /* a few vertices on */
        if (i % 101 == 0)
            hint = (size_t)rng_uniform(0, 2 * N); /* any hint, also out of range */
        size_t want = bs_profile_locate(p, xq);
        assert_int_equal(bs_profile_locate_near(p, xq, &hint), want);
        assert_int_equal(hint, want);
        double w = rng_uniform(0, 0.3);
        double m0 = bs_profile_height_max(p, xq - w, xq + w);
        double m1 = bs_profile_height_max_near(p, xq - w, xq + w, &h0, &h1);
        assert_memory_equal(&m0, &m1, sizeof m0);
        double za = NAN, zb = NAN;
        int fa = bs_profile_flat_under(p, xq - w, xq + w, &za);
        int fb = bs_profile_flat_under_near(p, xq - w, xq + w, &zb, &hf);
        assert_int_equal(fa, fb);
        if (fa)
            assert_memory_equal(&za, &zb, sizeof za);
    }
    bs_profile_free(p);
}

static void test_height_max_random(void **state)
{
    (void)state;
    bs_profile *p = random_profile(100000, 12345);
    double xb = bs_profile_x_begin(p), xe = bs_profile_x_end(p);
    rng_seed(777);
    for (int i = 0; i < 600; i++) {
        double a, b;
        int kind = i % 4;
        if (kind == 0) { /* short, as the tyre asks */
            a = rng_uniform(xb - 0.5, xe + 0.5);
            b = a + rng_uniform(0, 0.7);
        } else if (kind == 1) { /* anything */
            a = rng_uniform(xb - 1, xe + 1);
            b = rng_uniform(xb - 1, xe + 1);
        } else if (kind == 2) { /* at vertices, faces included */
            size_t k = (size_t)rng_uniform(0, 100000);
            a = bs_profile_x(p)[k];
            b = a + (i % 8 == 2 ? 0 : rng_uniform(0, 0.05));
        } else { /* past the ends */
            a = i % 8 == 3 ? rng_uniform(xb - 2, xb) : rng_uniform(xe - 0.1, xe + 2);
            b = a + rng_uniform(0, 0.2);
        }
        double lo = fmin(a, b), hi = fmax(a, b);
        double got = bs_profile_height_max(p, a, b), want = brute_height_max(p, lo, hi);
        if (fabs(got - want) > 1e-14)
            fail_msg("height_max(%.17g, %.17g) = %.17g, brute force %.17g", a, b, got, want);
        double hq = rng_uniform(lo, hi);
        if (fabs(bs_profile_height(p, hq) - brute_height(p, hq)) > 1e-14)
            fail_msg("height(%.17g) differs from brute force", hq);
    }
    bs_profile_free(p);
}

/* ---- rays ------------------------------------------------------------------ */

static void compare_rays(const bs_profile *p, int nrays, uint64_t seed)
{
    double xb = bs_profile_x_begin(p), xe = bs_profile_x_end(p);
    int hits = 0;
    rng_seed(seed);
    for (int i = 0; i < nrays; i++) {
        double x0 = i % 10 == 0 ? (i % 20 == 0 ? xb : xe) + rng_uniform(-0.5, 0.5)
                                : rng_uniform(xb - 0.3, xe + 0.3);
        double z0 = bs_profile_height(p, x0) + rng_uniform(-0.05, 0.35);
        double phi = rng_uniform(0, 2 * PI);
        double ux = sin(phi), uz = -cos(phi), rho_max = rng_uniform(0.05, 0.6);
        double r1 = -1, r2 = -1;
        int h1 = bs_profile_ray(p, x0, z0, ux, uz, rho_max, &r1);
        int h2 = brute_ray(p, x0, z0, ux, uz, rho_max, &r2);
        if (h1 != h2 || (h1 && fabs(r1 - r2) > 1e-12))
            fail_msg("ray %d from (%.17g, %.17g) dir (%.17g, %.17g) rho_max %.17g: "
                     "got %d %.17g, brute force %d %.17g",
                     i, x0, z0, ux, uz, rho_max, h1, r1, h2, r2);
        hits += h1;
    }
    /* Both outcomes well represented. */
    assert_true(hits > nrays / 5 && hits < nrays - nrays / 5);
}

static void test_ray_random(void **state)
{
    (void)state;
    bs_profile *p = random_profile(3000, 99);
    compare_rays(p, 20000, 4242);
    bs_profile_free(p);
    p = random_profile(100000, 2024);
    compare_rays(p, 300, 31337);
    bs_profile_free(p);
}

/* Rays at a tyre's nodes over the paper's bump, against brute force. */
static void test_ray_tyre_fan(void **state)
{
    (void)state;
    bs_profile_def d = bs_profile_def_default();
    bs_profile *p = make(&d);
    for (double xh = -0.5; xh <= 1.4; xh += 0.0137) {
        double zh = bs_profile_height(p, xh) + 0.29;
        for (int i = 0; i < 360; i++) {
            double phi = 2 * PI * i / 360;
            double r1 = 0, r2 = 0;
            int h1 = bs_profile_ray(p, xh, zh, sin(phi), -cos(phi), 0.3135, &r1);
            int h2 = brute_ray(p, xh, zh, sin(phi), -cos(phi), 0.3135, &r2);
            assert_int_equal(h1, h2);
            if (h1 && fabs(r1 - r2) > 1e-12)
                fail_msg("hub (%g, %g) node %d: %.17g vs %.17g", xh, zh, i, r1, r2);
        }
    }
    bs_profile_free(p);
}

static void test_ray_cases(void **state)
{
    (void)state;
    bs_error err;
    double rho = -1;
    /* Step up at x = 1 from 0 to 0.1, ending at x = 2. */
    double x[] = {0, 1, 1, 2}, z[] = {0, 0, 0.1, 0.1};
    bs_profile *p = bs_profile_create_polyline(x, z, 4, &err);
    assert_non_null(p);

    /* Vertical ray down onto the face: the top. */
    assert_int_equal(bs_profile_ray(p, 1, 0.5, 0, -1, 1, &rho), 1);
    assert_near(rho, 0.4, 1e-15);
    /* Vertical ray down onto a flat part. */
    assert_int_equal(bs_profile_ray(p, 0.5, 0.3, 0, -1, 1, &rho), 1);
    assert_near(rho, 0.3, 1e-15);
    /* Vertical ray up from below the road. */
    assert_int_equal(bs_profile_ray(p, 1.5, -0.2, 0, 1, 1, &rho), 1);
    assert_near(rho, 0.3, 1e-15);
    /* Vertical ray up from inside the face: crosses at its top. */
    assert_int_equal(bs_profile_ray(p, 1, 0.04, 0, 1, 1, &rho), 1);
    assert_near(rho, 0.06, 1e-15);
    /* Horizontal ray into the face. */
    assert_int_equal(bs_profile_ray(p, 0.2, 0.05, 1, 0, 1, &rho), 1);
    assert_near(rho, 0.8, 1e-15);
    /* Too short: missing. */
    assert_int_equal(bs_profile_ray(p, 0.2, 0.05, 1, 0, 0.79, &rho), 0);
    /* Pointing away from the road. */
    assert_int_equal(bs_profile_ray(p, 0.5, 0.3, 0.6, 0.8, 10, &rho), 0);
    /* Starting on the road, pointing up: no crossing at rho = 0. */
    assert_int_equal(bs_profile_ray(p, 0.5, 0, 0, 1, 1, &rho), 0);
    /* Onto the flat extension beyond the end (x > 2, z = 0.1). */
    assert_int_equal(bs_profile_ray(p, 3, 0.5, 0.6, -0.8, 1, &rho), 1);
    assert_near(rho, 0.5, 1e-15);
    /* Onto the extension before the start, going in -x. */
    assert_int_equal(bs_profile_ray(p, -1, 0.4, -0.6, -0.8, 1, &rho), 1);
    assert_near(rho, 0.5, 1e-15);
    /* Going -x over the step's top, down past the face onto the low side. */
    assert_int_equal(bs_profile_ray(p, 1.05, 0.2, -0.6, -0.8, 1, &rho), 1);
    assert_near(rho, 0.25, 1e-15);
    /* Through the face's top corner exactly. */
    assert_int_equal(bs_profile_ray(p, 0.9, 0.2, 0.1 / hypot(0.1, 0.1), -0.1 / hypot(0.1, 0.1), 1, &rho), 1);
    assert_near(rho, hypot(0.1, 0.1), 1e-15);
    /* rho_max <= 0 or a zero direction: nothing. */
    assert_int_equal(bs_profile_ray(p, 0.5, 0.3, 0, -1, 0, &rho), 0);
    assert_int_equal(bs_profile_ray(p, 0.5, 0.3, 0, 0, 1, &rho), 0);
    bs_profile_free(p);

    /* A step down seen from behind (ray in -x). */
    bs_profile_def d = bs_profile_def_default();
    d.shape = BS_SHAPE_STEP, d.start = 1, d.height = 0.1, d.step_down = 1;
    p = make(&d);
    assert_int_equal(bs_profile_ray(p, 2, -0.05, -1, 0, 2, &rho), 1);
    assert_near(rho, 1, 1e-15);
    bs_profile_free(p);

    /* A sloped segment hit at a known point: z = x on [0, 1]. */
    double xs[] = {0, 1}, zs[] = {0, 1};
    p = bs_profile_create_polyline(xs, zs, 2, &err);
    assert_non_null(p);
    assert_int_equal(bs_profile_ray(p, 0.25, 1, 0, -1, 1, &rho), 1);
    assert_near(rho, 0.75, 1e-15);
    assert_int_equal(bs_profile_ray(p, 1, 0, -1, 0, 1, &rho), 1); /* horizontal, -x */
    assert_near(rho, 1, 1e-15);
    bs_profile_free(p);
}

/* ---- validation ---------------------------------------------------------- */

typedef struct bad_case {
    const char *what;
    void (*set)(bs_profile_def *);
    const char *needle;
} bad_case;

static void b_height(bs_profile_def *d) { d->height = -0.1; }
static void b_height_nan(bs_profile_def *d) { d->height = NAN; }
static void b_length(bs_profile_def *d) { d->length = 0; }
static void b_tol(bs_profile_def *d) { d->tolerance = 0; }
static void b_tol_tiny(bs_profile_def *d) { d->tolerance = 1e-20; }
static void b_start(bs_profile_def *d) { d->start = INFINITY; }
static void b_arc_tall(bs_profile_def *d) { d->height = 0.45; }
static void b_shape(bs_profile_def *d) { d->shape = (bs_profile_shape)99; }
static void b_count(bs_profile_def *d) { d->count = 0; }
static void b_count_huge(bs_profile_def *d) { d->count = 1000000, d->spacing = 1; }
static void b_spacing(bs_profile_def *d) { d->count = 2, d->spacing = 0.5; }
static void b_spacing_inf(bs_profile_def *d) { d->count = 2, d->spacing = INFINITY; }
static void b_par_height(bs_profile_def *d) { d->shape = BS_SHAPE_PARABOLIC, d->height = 0; }
static void b_sin_tol(bs_profile_def *d) { d->shape = BS_SHAPE_SINUSOIDAL, d->tolerance = -1; }
static void b_ft_ramp_len(bs_profile_def *d) { d->shape = BS_SHAPE_FLAT_TOP, d->ramp_length = -1; }
static void b_ft_slope(bs_profile_def *d) { d->shape = BS_SHAPE_FLAT_TOP, d->ramp_slope = 0; }
static void b_ft_long(bs_profile_def *d) { d->shape = BS_SHAPE_FLAT_TOP, d->ramp_length = 0.5; }
static void b_ft_shallow(bs_profile_def *d) { d->shape = BS_SHAPE_FLAT_TOP, d->ramp_slope = 0.1; }
static void b_ft_length(bs_profile_def *d) { d->shape = BS_SHAPE_FLAT_TOP, d->length = -1; }
static void b_step_height(bs_profile_def *d) { d->shape = BS_SHAPE_STEP, d->height = 0; }
static void b_step_down(bs_profile_def *d) { d->shape = BS_SHAPE_STEP, d->step_down = 2; }
static void b_step_count(bs_profile_def *d) { d->shape = BS_SHAPE_STEP, d->count = 3; }
static void b_cleat_top(bs_profile_def *d) { d->shape = BS_SHAPE_CLEAT, d->top_width = 0; }
static void b_cleat_face(bs_profile_def *d) { d->shape = BS_SHAPE_CLEAT, d->face_width = -0.01; }
static void b_cleat_height(bs_profile_def *d) { d->shape = BS_SHAPE_CLEAT, d->height = -1; }
static void b_cleat_spacing(bs_profile_def *d)
{
    d->shape = BS_SHAPE_CLEAT, d->face_width = 0.1, d->count = 2, d->spacing = 0.2;
}
static void b_flat_start(bs_profile_def *d) { d->shape = BS_SHAPE_FLAT, d->start = NAN; }
static void b_table(bs_profile_def *d) { d->shape = BS_SHAPE_TABLE; }
static void b_table_missing(bs_profile_def *d)
{
    d->shape = BS_SHAPE_TABLE;
    strcpy(d->table_path, "/nonexistent/bumpsim/road.csv");
}

static void test_validation(void **state)
{
    (void)state;
    const bad_case cases[] = {
        {"height < 0", b_height, "profile.height must be > 0 (got -0.1)"},
        {"height NaN", b_height_nan, "profile.height"},
        {"length 0", b_length, "profile.length must be > 0"},
        {"tolerance 0", b_tol, "profile.tolerance must be > 0"},
        {"tolerance tiny", b_tol_tiny, "profile.tolerance"},
        {"start inf", b_start, "profile.start"},
        {"arc too tall", b_arc_tall, "profile.height must be < profile.length / 2"},
        {"shape", b_shape, "profile.shape"},
        {"count 0", b_count, "profile.count must be >= 1 (got 0)"},
        {"count huge", b_count_huge, "profile.count"},
        {"spacing short", b_spacing, "profile.spacing must be >= the length of one bump"},
        {"spacing inf", b_spacing_inf, "profile.spacing"},
        {"parabolic height", b_par_height, "profile.height"},
        {"sinusoidal tolerance", b_sin_tol, "profile.tolerance"},
        {"ramp_length < 0", b_ft_ramp_len, "profile.ramp_length must be >= 0"},
        {"ramp_slope 0", b_ft_slope, "profile.ramp_slope must be > 0"},
        {"ramps too long", b_ft_long, "profile.ramp_length"},
        {"ramps too shallow", b_ft_shallow, "profile.ramp_slope"},
        {"flat-top length", b_ft_length, "profile.length"},
        {"step height", b_step_height, "profile.height"},
        {"step_down 2", b_step_down, "profile.step_down must be 0 or 1"},
        {"step count", b_step_count, "profile.count must be 1 for a step"},
        {"cleat top_width", b_cleat_top, "profile.top_width must be > 0"},
        {"cleat face_width", b_cleat_face, "profile.face_width must be >= 0"},
        {"cleat height", b_cleat_height, "profile.height"},
        {"cleat spacing", b_cleat_spacing, "profile.spacing"},
        {"flat start", b_flat_start, "profile.start"},
        {"table no file", b_table, "profile.file"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        bs_profile_def d = bs_profile_def_default();
        cases[i].set(&d);
        bs_error err = {BS_OK, ""};
        if (bs_profile_def_validate(&d, &err) != BS_EINVAL)
            fail_msg("%s: validate accepted it", cases[i].what);
        assert_int_equal(err.status, BS_EINVAL);
        if (!strstr(err.message, cases[i].needle))
            fail_msg("%s: message \"%s\" lacks \"%s\"", cases[i].what, err.message, cases[i].needle);
        bs_error err2 = {BS_OK, ""};
        assert_null(bs_profile_create(&d, &err2));
        assert_string_equal(err.message, err2.message);
        assert_int_equal(bs_profile_def_validate(&d, NULL), BS_EINVAL);
    }
    /* The table's file error names the key and the file. */
    bs_profile_def d = bs_profile_def_default();
    b_table_missing(&d);
    assert_int_equal(bs_profile_def_validate(&d, NULL), BS_OK);
    bs_error err;
    assert_null(bs_profile_create(&d, &err));
    assert_int_equal(err.status, BS_EIO);
    assert_message_has(&err, "profile.file");
    assert_message_has(&err, "/nonexistent/bumpsim/road.csv");

    /* Keys a shape does not use are ignored. */
    d = bs_profile_def_default();
    d.shape = BS_SHAPE_STEP, d.length = -5, d.tolerance = 0, d.top_width = -1;
    assert_int_equal(bs_profile_def_validate(&d, NULL), BS_OK);
    d = bs_profile_def_default();
    d.spacing = -3; /* count 1: spacing unused */
    assert_int_equal(bs_profile_def_validate(&d, NULL), BS_OK);
    assert_int_equal(bs_profile_def_validate(NULL, &err), BS_EINVAL);
}

/* ---- CSV ------------------------------------------------------------------- */

/* Writes text to a new temporary file; its name goes to path (>= 64 chars). */
static void write_temp(char *path, const char *text)
{
    strcpy(path, "/tmp/bumpsim_test_profile_XXXXXX");
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    FILE *f = fdopen(fd, "w");
    assert_non_null(f);
    fputs(text, f);
    assert_int_equal(fclose(f), 0);
}

/* Reads text as a CSV; expects failure with status st and the message to
 * hold "<file>:<line>:" (line > 0) and needle. */
static void csv_expect_error(const char *text, bs_status st, int line, const char *needle)
{
    char path[64], where[128];
    write_temp(path, text);
    bs_error err = {BS_OK, ""};
    bs_profile *p = bs_profile_read_csv(path, &err);
    unlink(path);
    if (p)
        fail_msg("CSV \"%s\" accepted", text);
    assert_int_equal(err.status, st);
    if (line > 0)
        snprintf(where, sizeof where, "%s:%d:", path, line);
    else
        snprintf(where, sizeof where, "%s", path);
    assert_message_has(&err, where);
    assert_message_has(&err, needle);
}

static bs_profile *csv_read_text(const char *text)
{
    char path[64];
    write_temp(path, text);
    bs_error err = {BS_OK, ""};
    bs_profile *p = bs_profile_read_csv(path, &err);
    unlink(path);
    if (!p)
        fail_msg("CSV \"%s\" rejected: %s", text, err.message);
    return p;
}

static void test_csv_good(void **state)
{
    (void)state;
    const double x[] = {0, 0.5, 0.5, 1.25}, z[] = {0, 0.01, 0.02, -0.003};
    const char *texts[] = {
        "0,0\n0.5,0.01\n0.5,0.02\n1.25,-0.003\n",
        "x_m, z_m\n0 , 0\n 0.5,0.01\n0.5 ,\t0.02\n1.25, -3e-3",     /* header, spaces, no final newline */
        "# a road\n\n  # indented comment\nx,z\n0,0 # start\n0.5,0.01\n\n0.5,0.02\n1.25,-0.003\n",
        "x,z\r\n0,0\r\n0.5,0.01\r\n\r\n0.5,0.02\r\n1.25,-0.003\r\n", /* CRLF */
        "\xEF\xBB\xBFx,z\n0,0\n0.5,0.01\n0.5,0.02\n1.25,-0.003\n",  /* UTF-8 BOM */
    };
    for (size_t i = 0; i < sizeof texts / sizeof texts[0]; i++) {
        bs_profile *p = csv_read_text(texts[i]);
        assert_vertices(p, x, z, 4);
        assert_true(bs_profile_height(p, 0.5) == 0.02); /* the face read from the file */
        bs_profile_free(p);
    }
    /* A long line (buffer growth) and a single point. */
    char *big = malloc(5000);
    assert_non_null(big);
    memset(big, ' ', 4000);
    strcpy(big + 4000, "2.5,0.125\n");
    bs_profile *p = csv_read_text(big);
    free(big);
    assert_vertices(p, (double[]){2.5}, (double[]){0.125}, 1);
    bs_profile_free(p);

    /* The table shape through bs_profile_create. */
    bs_profile_def d = bs_profile_def_default();
    d.shape = BS_SHAPE_TABLE;
    write_temp(d.table_path, "x,z\n1,0\n2,0.05\n3,0\n");
    d.start = 100; /* x used as given */
    bs_error err;
    p = bs_profile_create(&d, &err);
    unlink(d.table_path);
    assert_non_null(p);
    assert_vertices(p, (double[]){1, 2, 3}, (double[]){0, 0.05, 0}, 3);
    bs_profile_free(p);
}

static void test_csv_errors(void **state)
{
    (void)state;
    /* Missing file: names it and the system's reason. */
    bs_error err;
    assert_null(bs_profile_read_csv("/nonexistent/bumpsim/road.csv", &err));
    assert_int_equal(err.status, BS_EIO);
    assert_message_has(&err, "/nonexistent/bumpsim/road.csv");
    assert_message_has(&err, strerror(ENOENT));
    assert_null(bs_profile_read_csv("", &err));
    assert_int_equal(err.status, BS_EINVAL);
    assert_null(bs_profile_read_csv(NULL, NULL));

    csv_expect_error("", BS_EPARSE, 0, "no points");
    csv_expect_error("# only a comment\n\nx,z\n", BS_EPARSE, 0, "no points");
    csv_expect_error("x,z\n0,0\n1,0.1\n2,0\n3,0\n4,0\n5,abc\n", BS_EPARSE, 7,
                     "field 2 'abc' is not a number");
    csv_expect_error("0,0\r\n# c\r\n1x,0\r\n", BS_EPARSE, 3, "field 1 '1x' is not a number");
    csv_expect_error("0,0\n1,0\nx,z\n", BS_EPARSE, 3, "not a number"); /* header only first */
    csv_expect_error("0,0\n1,\n", BS_EPARSE, 2, "field 2 is empty");
    csv_expect_error("0,0\n1,0,2\n", BS_EPARSE, 2, "expected 2 fields (x,z), got 3");
    csv_expect_error("0,0\n1\n", BS_EPARSE, 2, "expected 2 fields (x,z), got 1");
    csv_expect_error("0,0\n1 0\n", BS_EPARSE, 2, "expected 2 fields");
    csv_expect_error("0,0\n1,0\n0.5,0\n", BS_EPARSE, 3, "must not decrease");
    csv_expect_error("x,z\n0,0\n\n1,0\n# gap\n0.5,0\n", BS_EPARSE, 6, "on line 4");
    csv_expect_error("0,0\nnan,0\n", BS_EPARSE, 2, "field 1 'nan' is not finite");
    csv_expect_error("0,0\n1,inf\n", BS_EPARSE, 2, "field 2 'inf' is not finite");
    csv_expect_error("0,0\n1,1e999\n", BS_EPARSE, 2, "field 2 '1e999' is out of range");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_default_def),
        cmocka_unit_test(test_shape_names),
        cmocka_unit_test(test_polyline_basic),
        cmocka_unit_test(test_polyline_errors),
        cmocka_unit_test(test_circular),
        cmocka_unit_test(test_parabolic),
        cmocka_unit_test(test_sinusoidal),
        cmocka_unit_test(test_flat_top),
        cmocka_unit_test(test_step),
        cmocka_unit_test(test_cleat),
        cmocka_unit_test(test_flat),
        cmocka_unit_test(test_row),
        cmocka_unit_test(test_height),
        cmocka_unit_test(test_height_max_random),
        cmocka_unit_test(test_flat_under),
        cmocka_unit_test(test_level_in_disk),
        cmocka_unit_test(test_locate_near),
        cmocka_unit_test(test_ray_random),
        cmocka_unit_test(test_ray_tyre_fan),
        cmocka_unit_test(test_ray_cases),
        cmocka_unit_test(test_validation),
        cmocka_unit_test(test_csv_good),
        cmocka_unit_test(test_csv_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
