/* Tests of the Dynamic Response Index (src/dri.c): the step response against
 * its closed form, a short pulse against the closed-form impulse response and
 * the published rule of thumb DRI = 3.96 per m/s of velocity change, a
 * half-sine pulse against an independent numerical solution (GSL rk8pd at
 * tight tolerance), exactness for piecewise-linear input, convergence with
 * the sample rate, linearity and time invariance, streaming = batch, every
 * error path, and the skipped root searches against a search at every step. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_odeiv2.h>
#include <gsl/gsl_poly.h>

#include "bumpsim/dri.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static double rel(double got, double want)
{
    return fabs(got / want - 1);
}

/* ---- an independent solution: GSL's rk8pd on the ODE itself ---- */

typedef struct ref_input {
    double w, zeta;
    /* forcing: kind 0 a half-sine of amplitude amp over [0, dur], 0 after;
     * kind 1 the straight line from u0 at t0 to u1 at t0 + h */
    int kind;
    double amp, dur;
    double t0, h, u0, u1;
} ref_input;

static double ref_force(const ref_input *in, double t)
{
    if (in->kind == 0)
        return t <= in->dur ? in->amp * sin(M_PI * t / in->dur) : 0;
    return in->u0 + (in->u1 - in->u0) * (t - in->t0) / in->h;
}

static int ref_rhs(double t, const double y[], double dydt[], void *params)
{
    const ref_input *in = params;
    dydt[0] = y[1];
    dydt[1] = ref_force(in, t) - 2 * in->zeta * in->w * y[1] - in->w * in->w * y[0];
    return GSL_SUCCESS;
}

/* Integrates y from t to t1 (fresh driver: the forcing may have a kink at t). */
static void ref_advance(ref_input *in, double *t, double y[2], double t1)
{
    gsl_odeiv2_system sys = { ref_rhs, NULL, 2, in };
    gsl_odeiv2_driver *drv =
        gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, 1e-6, 1e-15, 1e-13);
    assert_non_null(drv);
    int st = gsl_odeiv2_driver_apply(drv, t, t1, y);
    gsl_odeiv2_driver_free(drv);
    assert_int_equal(st, GSL_SUCCESS);
}

/* The largest compression of the continuous half-sine response over
 * [0, t_end]: a 0.1 ms grid brackets each maximum (delta' from + to -), then
 * 60 bisections on delta' = 0 within the bracket. */
static double ref_half_sine_peak(double w, double zeta, double amp, double dur, double t_end,
                                 double *t_peak)
{
    ref_input in = { w, zeta, 0, amp, dur, 0, 0, 0, 0 };
    double t = 0, y[2] = { 0, 0 }, best = 0, tbest = 0;
    const double dt = 1e-4;
    int steps = (int)lround(t_end / dt);
    for (int k = 0; k < steps; k++) {
        double ta = t, ya[2] = { y[0], y[1] };
        double tb = (k + 1) * dt;
        if (ta < dur && tb > dur) { /* the kink at the pulse's end on a grid edge */
            ref_advance(&in, &t, y, dur);
        }
        ref_advance(&in, &t, y, tb);
        if (ya[1] > 0 && y[1] <= 0) {
            double lo = ta, hi = tb;
            for (int it = 0; it < 60; it++) {
                double mid = 0.5 * (lo + hi), tm = ta, ym[2] = { ya[0], ya[1] };
                if (ta < dur && mid > dur)
                    ref_advance(&in, &tm, ym, dur);
                ref_advance(&in, &tm, ym, mid);
                if (ym[1] > 0)
                    lo = mid;
                else
                    hi = mid;
            }
            double tm = ta, ym[2] = { ya[0], ya[1] };
            if (ta < dur && lo > dur)
                ref_advance(&in, &tm, ym, dur);
            ref_advance(&in, &tm, ym, lo);
            if (ym[0] > best) {
                best = ym[0];
                tbest = lo;
            }
        }
    }
    *t_peak = tbest;
    return best;
}

/* n samples of the half-sine at rate (the pulse starts at sample 0). */
static double *half_sine(double amp, double dur, double rate, size_t n)
{
    double *a = malloc(n * sizeof *a);
    assert_non_null(a);
    for (size_t i = 0; i < n; i++) {
        double t = (double)i / rate;
        a[i] = t <= dur ? amp * sin(M_PI * t / dur) : 0;
    }
    return a;
}

/* ---- tests ---- */

static void test_defaults(void **state)
{
    (void)state;
    bs_dri_def d = bs_dri_def_default();
    /* Stech & Payne's spine model as used by the NATO procedures (docs/dri.md) */
    assert_true(d.omega_n == 52.9);
    assert_true(d.zeta == 0.224);
    assert_true(d.gravity == 9.80665);
    assert_int_equal(bs_dri_def_validate(&d, NULL), BS_OK);
}

/* A step a0 from rest: delta(t) = a0/w^2 (1 - e^(-zeta w t)(cos wd t +
 * zeta/sqrt(1-zeta^2) sin wd t)), first maximum at t = pi/wd of
 * a0/w^2 (1 + exp(-zeta pi / sqrt(1 - zeta^2))). With the defaults the factor
 * is 1.4857481277 at t = 60.935816 ms (computed from the formula with
 * Python's math module), so a 1 g step reads DRI 1.4857. The input is exactly
 * piecewise linear (constant), so the samples are exact and only the
 * between-sample peak is interpolated (Hermite, O(h^4)): measured relative
 * errors 5.0e-6 at 100 Hz, 3.1e-10 at 1 kHz, 1.6e-13 at 10 kHz; peak times
 * within 1.1e-5 s, 1e-8 s, 1.2e-11 s. */
static void test_step_closed_form(void **state)
{
    (void)state;
    bs_dri_def d = bs_dri_def_default();
    const double w = d.omega_n, z = d.zeta, sq = sqrt(1 - z * z);
    const double factor = 1 + exp(-z * M_PI / sq), tpk = M_PI / (w * sq);
    assert_true(fabs(factor - 1.4857481277) < 1e-9);
    assert_true(fabs(tpk - 0.060935816) < 1e-8);
    const double rates[3] = { 100, 1000, 10000 };
    const double tol[3] = { 2e-5, 2e-9, 1e-11 };
    for (int r = 0; r < 3; r++) {
        size_t n = (size_t)(0.5 * rates[r]) + 1;
        double *a = malloc(n * sizeof *a);
        assert_non_null(a);
        const double a0 = 2 * d.gravity; /* a 2 g step */
        for (size_t i = 0; i < n; i++)
            a[i] = a0;
        bs_dri_result res;
        assert_int_equal(bs_dri_analyze(NULL, rates[r], a, n, &res, NULL), BS_OK);
        double want = a0 / (w * w) * factor;
        if (getenv("BS_TEST_VERBOSE"))
            printf("step at %g Hz: relative error %.3g, t_peak error %.3g s\n", rates[r],
                   rel(res.max_compression_m, want), res.t_peak_s - tpk);
        if (rel(res.max_compression_m, want) > tol[r] || rel(res.dri, 2 * factor) > tol[r])
            fail_msg("rate %g: max compression %.10g (closed form %.10g), DRI %.10g (%.10g)",
                     rates[r], res.max_compression_m, want, res.dri, 2 * factor);
        assert_true(fabs(res.t_peak_s - tpk) < (r == 0 ? 5e-5 : 1e-7));
        /* an upward step only compresses: the first minimum, 1 - e^(-2 zeta pi / sqrt),
         * stays above zero */
        assert_true(res.max_extension_m <= 1e-12 * res.max_compression_m);
        assert_int_equal(res.samples, n);
        assert_true(fabs(res.duration_s - 0.5) < 1e-12);
        free(a);
    }
}

/* A pulse much shorter than the spine's period (2 pi / w = 119 ms) acts as
 * an impulse dV: delta_max = dV/wd exp(-zeta phi / sqrt(1 - zeta^2)) sin(phi)
 * with phi = atan2(sqrt(1 - zeta^2), zeta), so DRI = (w/g) dV
 * exp(-zeta phi / sqrt(1 - zeta^2)) = 3.9600 dV at g = 9.80665 (3.9602 with
 * the 9.806 of the published rule of thumb DRI = 3.96 dV, for shocks much
 * shorter than ~30 ms). A 1 ms half-sine of dV = 1 m/s, sampled at 20 kHz,
 * is within 0.1 % of it for the dV its samples carry (measured 0.007 %). */
static void test_impulse(void **state)
{
    (void)state;
    bs_dri_def d = bs_dri_def_default();
    const double w = d.omega_n, z = d.zeta, sq = sqrt(1 - z * z), phi = atan2(sq, z);
    double per_dv = w / d.gravity * exp(-z * phi / sq);
    assert_true(fabs(w / 9.806 * exp(-z * phi / sq) - 3.96) < 0.005); /* the rule of thumb */
    const double dur = 1e-3, rate = 20000, dv = 1.0;
    const double amp = dv * M_PI / (2 * dur); /* integral of amp sin(pi t/dur) = 2 amp dur / pi */
    size_t n = (size_t)(0.3 * rate);
    double *a = half_sine(amp, dur, rate, n);
    /* the impulse the sampled (piecewise-linear) input delivers: its
     * trapezoid integral, 0.2 % below the sine's 1 m/s at 20 samples a pulse */
    double dv_pl = 0;
    for (size_t i = 0; i < n; i++)
        dv_pl += a[i] / rate;
    assert_true(fabs(dv_pl - dv) < 3e-3);
    bs_dri_result res;
    assert_int_equal(bs_dri_analyze(&d, rate, a, n, &res, NULL), BS_OK);
    if (rel(res.dri, per_dv * dv_pl) > 1e-3)
        fail_msg("1 ms pulse of %.6g m/s: DRI %.6g, impulse closed form %.6g", dv_pl, res.dri,
                 per_dv * dv_pl);
    if (getenv("BS_TEST_VERBOSE"))
        printf("impulse: DRI %.9g, closed form %.9g\n", res.dri, per_dv * dv_pl);
    free(a);
}

/* Exact for piecewise-linear input: at 100 Hz (h w = 0.53, where an explicit
 * Euler step would be far off), every sampled delta of a rough record equals
 * rk8pd's solution of the ODE driven by the same straight-line input,
 * integrated interval by interval at 1e-13 relative tolerance: measured
 * agreement 6.5e-16 m on deltas up to 9.8e-3 m. */
static void test_exact_for_piecewise_linear(void **state)
{
    (void)state;
    bs_dri_def d = bs_dri_def_default();
    const double rate = 100;
    enum { N = 60 };
    double a[N];
    for (int i = 0; i < N; i++) /* a rough, deterministic record, m/s^2 */
        a[i] = 20 * sin(0.7 * i) + 8 * cos(2.3 * i * i) + (i % 7 == 3 ? 30 : 0);
    bs_dri *p = bs_dri_create(&d, rate, NULL);
    assert_non_null(p);
    assert_true(bs_dri_compression(p) == 0);
    ref_input in = { d.omega_n, d.zeta, 1, 0, 0, 0, 1 / rate, 0, 0 };
    double t = 0, y[2] = { 0, 0 }, ref_max = 0, ref_min = 0, scale = 0, worst = 0;
    bs_dri_push(p, a[0]);
    assert_true(bs_dri_compression(p) == 0);
    for (int i = 1; i < N; i++) {
        in.t0 = t;
        in.u0 = a[i - 1];
        in.u1 = a[i];
        ref_advance(&in, &t, y, i / rate);
        bs_dri_push(p, a[i]);
        scale = fmax(scale, fabs(y[0]));
        worst = fmax(worst, fabs(bs_dri_compression(p) - y[0]));
        if (fabs(bs_dri_compression(p) - y[0]) > 1e-11 * scale)
            fail_msg("sample %d: delta %.15g m, rk8pd %.15g m", i, bs_dri_compression(p), y[0]);
        ref_max = fmax(ref_max, y[0]);
        ref_min = fmin(ref_min, y[0]);
    }
    if (getenv("BS_TEST_VERBOSE"))
        printf("piecewise linear: worst |delta - rk8pd| %.3g m, largest |delta| %.3g m\n", worst,
               scale);
    /* the extremes include the between-sample peaks: at least the sampled ones */
    bs_dri_result res;
    bs_dri_get(p, &res);
    assert_true(res.max_compression_m >= ref_max * (1 - 1e-11));
    assert_true(res.max_extension_m >= -ref_min * (1 - 1e-11));
    assert_true(res.max_compression_m > 0 && res.max_extension_m > 0);
    bs_dri_free(p);
    bs_dri_compression(NULL); /* 0, no crash */
}

/* A 3 g half-sine of 40 ms (about a car seat's shock over a short bump)
 * against rk8pd's continuous solution: the sampled input is a
 * piecewise-linear approximation of the sine, so the error falls as h^2:
 * measured relative errors 2.06e-3 (500 Hz), 5.14e-4 (1 kHz), 1.29e-4
 * (2 kHz), 3.21e-5 (4 kHz), an observed order of 2.00; the reference peak is
 * 9.33911 mm at 47.008 ms (DRI 2.6650). */
static void test_half_sine_convergence(void **state)
{
    (void)state;
    bs_dri_def d = bs_dri_def_default();
    const double amp = 3 * d.gravity, dur = 0.04, t_end = 0.3;
    double t_ref;
    double ref = ref_half_sine_peak(d.omega_n, d.zeta, amp, dur, t_end, &t_ref);
    assert_true(ref > 0);
    const double rates[4] = { 500, 1000, 2000, 4000 };
    double e[4];
    for (int r = 0; r < 4; r++) {
        size_t n = (size_t)(t_end * rates[r]) + 1;
        double *a = half_sine(amp, dur, rates[r], n);
        bs_dri_result res;
        assert_int_equal(bs_dri_analyze(&d, rates[r], a, n, &res, NULL), BS_OK);
        e[r] = rel(res.max_compression_m, ref);
        assert_true(fabs(res.t_peak_s - t_ref) < 0.2 / rates[r]);
        assert_true(rel(res.dri, d.omega_n * d.omega_n * ref / d.gravity) < 2 * e[r] + 1e-12);
        free(a);
    }
    if (getenv("BS_TEST_VERBOSE"))
        printf("half-sine errors %.3g %.3g %.3g %.3g, ref %.12g at %.9g s\n", e[0], e[1], e[2], e[3], ref, t_ref);
    for (int r = 0; r + 1 < 4; r++) {
        double order = log2(e[r] / e[r + 1]);
        if (!(order > 1.8 && order < 2.2))
            fail_msg("rate %g -> %g: errors %.3g -> %.3g, order %.3f (expected 2)", rates[r],
                     rates[r + 1], e[r], e[r + 1], order);
    }
    /* the error is that of the sampled input: a piecewise-linear sine holds
     * (pi h / T)^2 / 12 less area than the sine (the trapezoid rule) */
    for (int r = 0; r < 4; r++) {
        double x = M_PI / (rates[r] * dur), want = x * x / 12;
        if (!(e[r] < 1.2 * want && e[r] > 0.8 * want))
            fail_msg("half-sine at %g Hz: error %.3g, expected about %.3g", rates[r], e[r], want);
    }
}

/* Linear and time-invariant: 3 a gives 3 times every extreme, -2 a swaps
 * compression and extension (doubled), and leading zeros delay the peak by
 * exactly their length without changing it. */
static void test_linearity(void **state)
{
    (void)state;
    const double rate = 1000;
    const size_t n = 400, lead = 123;
    double *a = malloc((n + lead) * sizeof *a), *b = malloc((n + lead) * sizeof *b);
    assert_non_null(a);
    assert_non_null(b);
    for (size_t i = 0; i < n; i++) {
        double t = (double)i / rate;
        a[i] = t < 0.25 ? 15 * sin(2 * M_PI * 6 * t) * sin(M_PI * t / 0.25) : 0;
    }
    a[0] = 0;
    bs_dri_result r1, r3, rm, rd;
    assert_int_equal(bs_dri_analyze(NULL, rate, a, n, &r1, NULL), BS_OK);
    assert_true(r1.max_compression_m > 0 && r1.max_extension_m > 0);
    for (size_t i = 0; i < n; i++)
        b[i] = 3 * a[i];
    assert_int_equal(bs_dri_analyze(NULL, rate, b, n, &r3, NULL), BS_OK);
    assert_true(rel(r3.max_compression_m, 3 * r1.max_compression_m) < 1e-12);
    assert_true(rel(r3.max_extension_m, 3 * r1.max_extension_m) < 1e-12);
    assert_true(rel(r3.dri, 3 * r1.dri) < 1e-12);
    assert_true(fabs(r3.t_peak_s - r1.t_peak_s) < 1e-12);
    for (size_t i = 0; i < n; i++)
        b[i] = -2 * a[i];
    assert_int_equal(bs_dri_analyze(NULL, rate, b, n, &rm, NULL), BS_OK);
    assert_true(rel(rm.max_compression_m, 2 * r1.max_extension_m) < 1e-12);
    assert_true(rel(rm.max_extension_m, 2 * r1.max_compression_m) < 1e-12);
    assert_true(rel(rm.dri, 2 * r1.dri_extension) < 1e-12);
    assert_true(fabs(rm.t_peak_s - r1.t_extension_s) < 1e-12);
    for (size_t i = 0; i < lead; i++)
        b[i] = 0;
    for (size_t i = 0; i < n; i++)
        b[lead + i] = a[i];
    assert_int_equal(bs_dri_analyze(NULL, rate, b, n + lead, &rd, NULL), BS_OK);
    assert_true(rel(rd.max_compression_m, r1.max_compression_m) < 1e-12);
    assert_true(fabs(rd.t_peak_s - (r1.t_peak_s + (double)lead / rate)) < 1e-9);
    free(a);
    free(b);
}

static void test_zero_input(void **state)
{
    (void)state;
    double a[50] = { 0 };
    bs_dri_result res;
    assert_int_equal(bs_dri_analyze(NULL, 200, a, 50, &res, NULL), BS_OK);
    assert_true(res.dri == 0 && res.max_compression_m == 0 && res.max_extension_m == 0);
    assert_true(res.t_peak_s == 0 && res.t_extension_s == 0 && res.dri_extension == 0);
    assert_int_equal(res.samples, 50);
    assert_true(fabs(res.duration_s - 49.0 / 200) < 1e-15);
    /* one sample: at rest, nothing happens */
    a[0] = 100;
    assert_int_equal(bs_dri_analyze(NULL, 200, a, 1, &res, NULL), BS_OK);
    assert_true(res.dri == 0 && res.samples == 1 && res.duration_s == 0);
}

/* Pushing one sample at a time is the batch analysis, bit for bit, and reset
 * starts a record over. */
static void test_streaming(void **state)
{
    (void)state;
    const double rate = 500;
    const size_t n = 300;
    double *a = half_sine(25, 0.06, rate, n);
    for (size_t i = 0; i < n; i++)
        a[i] += 3 * sin(0.37 * (double)i);
    a[0] = 0;
    bs_dri_result batch, s1, s2;
    assert_int_equal(bs_dri_analyze(NULL, rate, a, n, &batch, NULL), BS_OK);
    bs_dri *p = bs_dri_create(NULL, rate, NULL);
    assert_non_null(p);
    for (size_t i = 0; i < n; i++)
        bs_dri_push(p, a[i]);
    bs_dri_get(p, &s1);
    bs_dri_reset(p);
    for (size_t i = 0; i < n; i++)
        bs_dri_push(p, a[i]);
    bs_dri_get(p, &s2);
    assert_memory_equal(&batch, &s1, sizeof batch);
    assert_memory_equal(&batch, &s2, sizeof batch);
    /* a NaN pushed poisons the result (analyze refuses it beforehand) */
    bs_dri_push(p, NAN);
    bs_dri_get(p, &s1);
    assert_true(isnan(s1.dri));
    bs_dri_reset(p);
    bs_dri_push(p, NAN);
    bs_dri_get(p, &s1);
    assert_true(isnan(s1.dri));
    bs_dri_free(p);
    bs_dri_free(NULL);
    bs_dri_reset(NULL);
    free(a);
}

/* Other parameters: zeta = 0 (undamped) doubles a step exactly; a stiffer
 * spine (w = 100) reads a step's DRI the same as the default one (the DRI of
 * a step depends on zeta only) with the peak at pi / wd. */
static void test_other_parameters(void **state)
{
    (void)state;
    double a[2001];
    for (int i = 0; i < 2001; i++)
        a[i] = 9.80665;
    bs_dri_def d = bs_dri_def_default();
    const double factor = 1 + exp(-d.zeta * M_PI / sqrt(1 - d.zeta * d.zeta));
    d.zeta = 0;
    bs_dri_result res;
    assert_int_equal(bs_dri_analyze(&d, 2000, a, 2001, &res, NULL), BS_OK);
    assert_true(rel(res.dri, 2) < 1e-9);
    d = bs_dri_def_default();
    d.omega_n = 100;
    assert_int_equal(bs_dri_analyze(&d, 2000, a, 2001, &res, NULL), BS_OK);
    assert_true(rel(res.dri, factor) < 1e-8);
    assert_true(fabs(res.t_peak_s - M_PI / (100 * sqrt(1 - d.zeta * d.zeta))) < 1e-7);
    assert_true(res.max_extension_m < 1e-9 * res.max_compression_m);
}

static void test_errors(void **state)
{
    (void)state;
    bs_error err;
    bs_dri_def d = bs_dri_def_default();
    assert_int_equal(bs_dri_def_validate(NULL, &err), BS_EINVAL);
    assert_non_null(strstr(err.message, "NULL"));
    const double bad_w[4] = { 0, -1, NAN, INFINITY };
    for (int i = 0; i < 4; i++) {
        bs_dri_def b = d;
        b.omega_n = bad_w[i];
        assert_int_equal(bs_dri_def_validate(&b, &err), BS_EINVAL);
        assert_non_null(strstr(err.message, "omega_n"));
        assert_null(bs_dri_create(&b, 1000, &err));
        assert_non_null(strstr(err.message, "omega_n"));
    }
    const double bad_z[3] = { -0.1, NAN, INFINITY };
    for (int i = 0; i < 3; i++) {
        bs_dri_def b = d;
        b.zeta = bad_z[i];
        assert_int_equal(bs_dri_def_validate(&b, &err), BS_EINVAL);
        assert_non_null(strstr(err.message, "zeta"));
    }
    const double bad_g[3] = { 0, -9.81, NAN };
    for (int i = 0; i < 3; i++) {
        bs_dri_def b = d;
        b.gravity = bad_g[i];
        assert_int_equal(bs_dri_def_validate(&b, &err), BS_EINVAL);
        assert_non_null(strstr(err.message, "gravity"));
    }
    assert_int_equal(bs_dri_def_validate(&d, NULL), BS_OK);
    const double bad_rate[4] = { 0, -100, NAN, INFINITY };
    for (int i = 0; i < 4; i++) {
        assert_null(bs_dri_create(NULL, bad_rate[i], &err));
        assert_int_equal(err.status, BS_EINVAL);
        assert_non_null(strstr(err.message, "sample rate"));
    }
    /* the natural frequency is 8.42 Hz: the rate must exceed 16.84 Hz */
    assert_null(bs_dri_create(NULL, 16.8, &err));
    assert_non_null(strstr(err.message, "too low"));
    bs_dri *p = bs_dri_create(NULL, 16.9, &err);
    assert_non_null(p);
    bs_dri_free(p);
    assert_null(bs_dri_create(NULL, 0, NULL)); /* err may be NULL */

    double a[3] = { 0, 1, 2 };
    bs_dri_result res;
    assert_int_equal(bs_dri_analyze(NULL, 1000, a, 3, NULL, &err), BS_EINVAL);
    assert_non_null(strstr(err.message, "result"));
    assert_int_equal(bs_dri_analyze(NULL, 1000, a, 0, &res, &err), BS_EINVAL);
    assert_non_null(strstr(err.message, "empty"));
    assert_int_equal(bs_dri_analyze(NULL, 1000, NULL, 3, &res, &err), BS_EINVAL);
    assert_non_null(strstr(err.message, "NULL"));
    assert_int_equal(bs_dri_analyze(NULL, 10, a, 3, &res, &err), BS_EINVAL);
    assert_non_null(strstr(err.message, "too low"));
    bs_dri_def b = d;
    b.zeta = -1;
    assert_int_equal(bs_dri_analyze(&b, 1000, a, 3, &res, &err), BS_EINVAL);
    assert_non_null(strstr(err.message, "zeta"));
    a[2] = INFINITY;
    assert_int_equal(bs_dri_analyze(NULL, 1000, a, 3, &res, &err), BS_EINVAL);
    assert_non_null(strstr(err.message, "sample 2"));
    a[1] = NAN;
    assert_int_equal(bs_dri_analyze(NULL, 1000, a, 3, &res, NULL), BS_EINVAL);
    assert_non_null(strstr(err.message, "sample 2")); /* err untouched when NULL */
    assert_int_equal(bs_dri_analyze(NULL, 1000, a, 3, &res, &err), BS_EINVAL);
    assert_non_null(strstr(err.message, "sample 1"));
}

/* ---- the same recurrence with GSL's root search at every step ---- */

/* dri.c's step, written out again with gsl_poly_solve_quadratic called at
 * every step (bs_dri_push skips the call where no root can be in the step)
 * and the time of each step worked out before the search, as dri.c did before
 * it skipped anything. */
typedef struct full_dri {
    double h, phi[2][2], g0[2], g1[2];
    double x[2], u;
    size_t n;
    double max_c, t_c, max_e, t_e;
} full_dri;

static void full_note(full_dri *d, double delta, double t)
{
    if (delta > d->max_c || (isnan(delta) && !isnan(d->max_c))) {
        d->max_c = delta;
        d->t_c = t;
    }
    if (-delta > d->max_e || (isnan(delta) && !isnan(d->max_e))) {
        d->max_e = -delta;
        d->t_e = t;
    }
}

static void full_init(full_dri *d, double rate)
{
    const bs_dri_def def = bs_dri_def_default();
    memset(d, 0, sizeof *d);
    d->h = 1.0 / rate;
    gsl_matrix *m = gsl_matrix_calloc(4, 4), *em = gsl_matrix_alloc(4, 4);
    const double w = def.omega_n, h = d->h;
    gsl_matrix_set(m, 0, 1, h);
    gsl_matrix_set(m, 1, 0, -w * w * h);
    gsl_matrix_set(m, 1, 1, -2 * def.zeta * w * h);
    gsl_matrix_set(m, 1, 2, h);
    gsl_matrix_set(m, 2, 3, h);
    assert_int_equal(gsl_linalg_exponential_ss(m, em, GSL_PREC_DOUBLE), GSL_SUCCESS);
    for (int i = 0; i < 2; i++) {
        for (int j = 0; j < 2; j++)
            d->phi[i][j] = gsl_matrix_get(em, (size_t)i, (size_t)j);
        d->g0[i] = gsl_matrix_get(em, (size_t)i, 2);
        d->g1[i] = gsl_matrix_get(em, (size_t)i, 3) / d->h;
    }
    gsl_matrix_free(m);
    gsl_matrix_free(em);
}

static void full_push(full_dri *d, double a_z)
{
    if (d->n == 0) {
        d->u = a_z;
        d->n = 1;
        return;
    }
    const double h = d->h, t0 = (double)(d->n - 1) * h;
    const double x0 = d->x[0], v0 = d->x[1];
    const double du = a_z - d->u;
    double x1 = d->phi[0][0] * x0 + d->phi[0][1] * v0 + d->g0[0] * d->u + d->g1[0] * du;
    double v1 = d->phi[1][0] * x0 + d->phi[1][1] * v0 + d->g0[1] * d->u + d->g1[1] * du;
    double a = 2 * (x0 - x1) + h * (v0 + v1);
    double b = 3 * (x1 - x0) - h * (2 * v0 + v1);
    double c = h * v0;
    double r[2];
    int nr = gsl_poly_solve_quadratic(3 * a, 2 * b, c, &r[0], &r[1]);
    for (int i = 0; i < nr; i++)
        if (r[i] > 0 && r[i] < 1) {
            double s = r[i];
            full_note(d, ((a * s + b) * s + c) * s + x0, t0 + s * h);
        }
    full_note(d, x1, t0 + h);
    d->x[0] = x1;
    d->x[1] = v1;
    d->u = a_z;
    d->n++;
}

/* bs_dri_push's skipped root searches change nothing: its running extremes
 * and their times equal, bit for bit after every sample, those of the same
 * recurrence searching every step (full_push), on a growing oscillation with
 * noise (new extremes between samples all along) at every scale from 1e-160
 * to 1e160 (the skip's range guard, 1e-150 to 1e150, on both sides) and at
 * 200 Hz and 2 kHz. */
static void test_skipped_root_search(void **state)
{
    (void)state;
    const double rates[] = { 200, 2000 };
    uint64_t rs = 0x9e3779b97f4a7c15u;
    for (size_t ri = 0; ri < sizeof rates / sizeof rates[0]; ri++)
        for (int e = -160; e <= 160; e += 20) {
            const double rate = rates[ri], scale = pow(10, e);
            bs_dri *p = bs_dri_create(NULL, rate, NULL);
            assert_non_null(p);
            full_dri f;
            full_init(&f, rate);
            const size_t n = (size_t)(1.5 * rate);
            for (size_t i = 0; i < n; i++) {
                rs ^= rs << 13;
                rs ^= rs >> 7;
                rs ^= rs << 17;
                double noise = (double)(rs >> 11) / 9007199254740992.0 - 0.5;
                double t = (double)i / rate;
                double u = scale * (t * 40 * sin(2 * M_PI * 6 * t) + 2 * noise);
                bs_dri_push(p, u);
                full_push(&f, u);
                bs_dri_result res;
                bs_dri_get(p, &res);
                assert_memory_equal(&res.max_compression_m, &f.max_c, sizeof f.max_c);
                assert_memory_equal(&res.t_peak_s, &f.t_c, sizeof f.t_c);
                assert_memory_equal(&res.max_extension_m, &f.max_e, sizeof f.max_e);
                assert_memory_equal(&res.t_extension_s, &f.t_e, sizeof f.t_e);
            }
            assert_true(f.max_c > 0 && f.max_e > 0);
            bs_dri_free(p);
        }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_defaults),
        cmocka_unit_test(test_step_closed_form),
        cmocka_unit_test(test_impulse),
        cmocka_unit_test(test_exact_for_piecewise_linear),
        cmocka_unit_test(test_half_sine_convergence),
        cmocka_unit_test(test_linearity),
        cmocka_unit_test(test_zero_input),
        cmocka_unit_test(test_streaming),
        cmocka_unit_test(test_other_parameters),
        cmocka_unit_test(test_errors),
        cmocka_unit_test(test_skipped_root_search),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
