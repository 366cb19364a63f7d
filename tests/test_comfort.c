/* Tests of the ISO 2631-1 weightings and comfort metrics (src/comfort.c).
 * Test vectors from reference/iso2631.md (ISO 8041-1 Annex B magnitudes and
 * the Table 8 sawtooth bursts). */
#include <complex.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "bumpsim/comfort.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#define NFREQ 8
/* ISO 8041-1 Annex B: exact band centres 10^(n/10) Hz, n = -10, 0, 5, 8, 10, 15, 20, 26. */
static const int BAND_N[NFREQ] = { -10, 0, 5, 8, 10, 15, 20, 26 };
static const double MAG_WK[NFREQ] = { 0.03121, 0.4825, 0.8071, 1.054,
                                      0.9884,  0.4031, 0.08873, 0.001978 };
static const double MAG_WD[NFREQ] = { 0.06242, 1.011, 0.6398, 0.3226,
                                      0.2017,  0.06299, 0.01414, 0.0003164 };

static double band_centre(int i)
{
    return pow(10.0, BAND_N[i] / 10.0);
}

static double rel(double got, double want)
{
    return fabs(got / want - 1);
}

/* ---- an independent analogue weighting, straight from Annex A ----
 * rate 0: the analogue weighting at f. rate > 0: what the bilinear transform
 * at that rate with prewarped corners must give, worked out independently:
 * the analogue stages with every corner w moved to 2 rate tan(w / (2 rate)),
 * at the warped frequency 2 rate tan(pi f / rate); the 100 Hz band limit is
 * left out at rates <= 200 Hz. */
static double complex stage2(double complex s, double w, double q)
{
    return 1 + s / (q * w) + (s / w) * (s / w);
}

static double corner(double f, double rate)
{
    return rate > 0 ? 2 * rate * tan(M_PI * f / rate) : 2 * M_PI * f;
}

static double annex_a(int wk, double f, double rate)
{
    const double f1 = 0.4, f2 = 100, q = 1 / sqrt(2.0);
    double f3 = wk ? 12.5 : 2, f4 = f3, q4 = 0.63;
    double complex s = I * corner(f, rate);
    double w1 = corner(f1, rate), w3 = corner(f3, rate), w4 = corner(f4, rate);
    double complex h = 1 / (1 + w1 / (q * s) + (w1 / s) * (w1 / s));
    if (rate == 0 || f2 < rate / 2)
        h *= 1 / stage2(s, corner(f2, rate), q);
    h *= (1 + s / w3) / stage2(s, w4, q4);
    if (wk) {
        double w5 = corner(2.37, rate), w6 = corner(3.35, rate);
        h *= (w5 / w6) * (w5 / w6) * stage2(s, w5, 0.91) / stage2(s, w6, 0.91);
    }
    return cabs(h);
}

/* The analogue formula reproduces the ISO 8041 table to its 4 significant
 * figures: measured largest deviation 0.034 % (Wk at 6.31 Hz, 1.05436 against
 * 1.054), within the table's rounding of 0.05 %. */
static void test_analogue_magnitude(void **state)
{
    (void)state;
    for (int i = 0; i < NFREQ; i++) {
        double f = band_centre(i);
        double wk = bs_weighting_magnitude(BS_WEIGHT_WK, f);
        double wd = bs_weighting_magnitude(BS_WEIGHT_WD, f);
        if (rel(wk, MAG_WK[i]) > 1e-3 || rel(wd, MAG_WD[i]) > 1e-3)
            fail_msg("f = %g Hz: Wk %.6g (table %.4g), Wd %.6g (table %.4g)", f, wk, MAG_WK[i],
                     wd, MAG_WD[i]);
        /* and the same as Annex A written out here */
        assert_true(rel(wk, annex_a(1, f, 0)) < 1e-12);
        assert_true(rel(wd, annex_a(0, f, 0)) < 1e-12);
        assert_true(bs_weighting_magnitude(BS_WEIGHT_WK, -f) == wk);
    }
    assert_true(bs_weighting_magnitude(BS_WEIGHT_NONE, 3) == 1);
    /* Wc and We: Wd's form with transitions at 8 Hz and 1 Hz: ~1 well below them */
    assert_true(fabs(bs_weighting_magnitude(BS_WEIGHT_WC, 2) - 1) < 0.05);
    assert_true(bs_weighting_magnitude(BS_WEIGHT_WE, 10) < 0.15);
    assert_true(isnan(bs_weighting_magnitude((bs_weighting)42, 1)));
    assert_string_equal(bs_weighting_name(BS_WEIGHT_WK), "Wk");
    assert_string_equal(bs_weighting_name(BS_WEIGHT_WD), "Wd");
    assert_string_equal(bs_weighting_name(BS_WEIGHT_WC), "Wc");
    assert_string_equal(bs_weighting_name(BS_WEIGHT_WE), "We");
    assert_string_equal(bs_weighting_name(BS_WEIGHT_NONE), "none");
}

/* The digital filters at 1 kHz and 2 kHz against the table.
 * Measured (largest deviation from the table over Wk and Wd):
 *   f <= rate/30 (0.1 .. 31.6 Hz at 1 kHz, .. 63 Hz at 2 kHz): 0.27 %
 *   f <= rate/20 (adds 100 Hz at 2 kHz):                       0.80 %
 *   f <= rate/10 (adds 100 Hz at 1 kHz):                       3.3 %
 * The bilinear transform maps f to the analogue response at
 * (rate/pi) tan(pi f / rate); prewarping puts each corner in place, but the
 * 1/f slope above the a-v transition is read 3.4 % too far out at rate/10. */
static void test_digital_magnitude_table(void **state)
{
    (void)state;
    const double rates[2] = { 1000, 2000 };
    double worst30 = 0, worst20 = 0, worst10 = 0;
    for (int r = 0; r < 2; r++) {
        for (int i = 0; i < NFREQ; i++) {
            double f = band_centre(i), rate = rates[r];
            if (f > rate / 10)
                continue;
            double e = fmax(rel(bs_weighting_digital_magnitude(BS_WEIGHT_WK, f, rate), MAG_WK[i]),
                            rel(bs_weighting_digital_magnitude(BS_WEIGHT_WD, f, rate), MAG_WD[i]));
            if (f <= rate / 30)
                worst30 = fmax(worst30, e);
            if (f <= rate / 20)
                worst20 = fmax(worst20, e);
            worst10 = fmax(worst10, e);
        }
    }
    if (worst30 > 0.005 || worst20 > 0.01 || worst10 > 0.035)
        fail_msg("digital magnitude: %.3g %% (f <= rate/30), %.3g %% (rate/20), %.3g %% (rate/10)",
                 100 * worst30, 100 * worst20, 100 * worst10);
}

/* The digital magnitude is exactly the warped analogue one (annex_a with a
 * rate), from 0.05 Hz to 0.45 rate, at rates with and without the 100 Hz
 * band limit. */
static void test_digital_is_warped_analogue(void **state)
{
    (void)state;
    const double rates[] = { 100, 250, 1000, 2000, 48000 };
    for (size_t r = 0; r < sizeof rates / sizeof rates[0]; r++) {
        for (double f = 0.05; f < 0.45 * rates[r]; f *= 1.21) {
            for (int wk = 0; wk < 2; wk++) {
                double d = bs_weighting_digital_magnitude(wk ? BS_WEIGHT_WK : BS_WEIGHT_WD, f,
                                                          rates[r]);
                double a = annex_a(wk, f, rates[r]);
                if (rel(d, a) > 1e-8)
                    fail_msg("%s at %g Hz, rate %g Hz: digital %.12g, warped analogue %.12g",
                             wk ? "Wk" : "Wd", f, rates[r], d, a);
            }
        }
    }
}

/* The filter's measured gain on a sine equals bs_weighting_digital_magnitude. */
static double sine_gain(bs_weighting w, double f, double rate)
{
    size_t n = (size_t)(rate * 40);
    double *x = malloc(n * sizeof *x);
    assert_non_null(x);
    for (size_t i = 0; i < n; i++)
        x[i] = sin(2 * M_PI * f * (double)i / rate);
    assert_int_equal(bs_weighting_filter(w, rate, x, x, n, NULL), BS_OK); /* in place */
    /* r.m.s. over the last 20 s (a whole number of periods for the f used) */
    double s = 0;
    for (size_t i = n / 2; i < n; i++)
        s += x[i] * x[i];
    free(x);
    return sqrt(s / (double)(n - n / 2)) * sqrt(2.0);
}

static void test_filter_gain(void **state)
{
    (void)state;
    const double freqs[] = { 1, 4, 8, 16, 31.25, 62.5 };
    for (size_t i = 0; i < sizeof freqs / sizeof freqs[0]; i++) {
        for (int k = 0; k < 2; k++) {
            bs_weighting w = k ? BS_WEIGHT_WK : BS_WEIGHT_WD;
            double g = sine_gain(w, freqs[i], 1000);
            double want = bs_weighting_digital_magnitude(w, freqs[i], 1000);
            if (rel(g, want) > 2e-4)
                fail_msg("%s at %g Hz: sine gain %.7g, |H| %.7g", bs_weighting_name(w), freqs[i],
                         g, want);
        }
    }
    /* no weighting: the signal as it is */
    double x[4] = { 1, -2, 3, 0.5 }, y[4];
    assert_int_equal(bs_weighting_filter(BS_WEIGHT_NONE, 100, x, y, 4, NULL), BS_OK);
    assert_memory_equal(x, y, sizeof x);
}

/* ---- ISO 8041 Table 8: sawtooth bursts ---- */

/* y(t) = 2 (u - floor(0.5 + u)), u = (t - t0)/T, T = 2 pi/100 s. Bursts of N
 * whole cycles from t0 = 1, 11, ..., 51 s; N = 0: "continuous", the sawtooth
 * over the whole record [0, 60 s) with its phase from t0 = 1 s. (That reading
 * of "continuous" reproduces the table: 0.3621 / 1.153 / 0.3639 against
 * 0.362 / 1.15 / 0.364; gating it to t >= 1 s would give an r.m.s. lower by
 * sqrt(59/60), 0.8 %.) */
static double *sawtooth_bursts(int N, size_t *n)
{
    const double rate = 1000, T = 2 * M_PI / 100;
    *n = (size_t)(60 * rate);
    double *x = malloc(*n * sizeof *x);
    assert_non_null(x);
    for (size_t k = 0; k < *n; k++) {
        double t = (double)k / rate, y = 0;
        if (N == 0) {
            double u = (t - 1) / T;
            y = 2 * (u - floor(0.5 + u));
        } else if (t >= 1) {
            double tb = fmod(t - 1, 10);
            if (tb < N * T) {
                double u = tb / T;
                y = 2 * (u - floor(0.5 + u));
            }
        }
        x[k] = y;
    }
    return x;
}

/* Measured against the table at 1 kHz (relative deviation):
 *   Wk r.m.s.: -0.12 +0.23 +0.01 +0.07 -0.03 +0.02 %
 *   Wk VDV:     0.00 +0.49 +0.01 +0.12 -0.11 +0.24 %
 *   Wk MTVV:   +0.04 +0.21 +0.27 +0.23 +0.02 -0.03 %
 *   Wd r.m.s.: -0.01 -2.04 +0.86 -0.59 +0.99 +0.40 %  (N = 1, 2, 4, 8, 16, continuous)
 * Wd at N = 2 is 2 % low, and no digital filter can do better there: the
 * exact continuous-time answer for this signal (the analogue weighting on the
 * unsampled sawtooth, converged at 512 kHz) is 0.008929, itself 1.45 % below
 * the table's 0.00906 (and N = 4: 0.011439, 1.4 % below 0.0116). Wd passes
 * 0.4 - 2 Hz at gain 1 and the 16 Hz sawtooth at 0.13, so the r.m.s. of a
 * short burst is dominated by its low-frequency transient, which depends on
 * where the samples fall on the sawtooth's jumps: the same 1 kHz samples held
 * and filtered at 64 kHz give 0.008877, within 0.03 % of the 1 kHz filter, so
 * the deviation is the sampled signal's, not the filter's. That row is
 * checked to 2.5 %, every other to 1 %. */
static void test_iso8041_table8(void **state)
{
    (void)state;
    static const int N[6] = { 1, 2, 4, 8, 16, 0 };
    static const double wk_rms[6] = { 0.0299, 0.0411, 0.0577, 0.0814, 0.115, 0.362 };
    static const double wk_vdv[6] = { 0.323, 0.380, 0.455, 0.543, 0.648, 1.15 };
    static const double wk_mtvv[6] = { 0.0944, 0.130, 0.182, 0.257, 0.363, 0.364 };
    static const double wd_rms[6] = { 0.00669, 0.00906, 0.0116, 0.0148, 0.0197, 0.059 };
    static const double wd_tol[6] = { 0.01, 0.025, 0.01, 0.01, 0.01, 0.01 };
    for (int r = 0; r < 6; r++) {
        size_t n;
        double *x = sawtooth_bursts(N[r], &n);
        bs_comfort_result rz, rx;
        bs_error err;
        assert_int_equal(bs_comfort_analyze(1000, NULL, NULL, x, n, &rz, &err), BS_OK);
        assert_int_equal(bs_comfort_analyze(1000, x, NULL, NULL, n, &rx, &err), BS_OK);
        free(x);
        const bs_comfort_metrics *k = &rz.axis[2], *d = &rx.axis[0];
        if (rel(k->rms, wk_rms[r]) > 0.01 || rel(k->vdv, wk_vdv[r]) > 0.01 ||
            rel(k->mtvv, wk_mtvv[r]) > 0.01 || rel(d->rms, wd_rms[r]) > wd_tol[r])
            fail_msg("N = %d: Wk rms %.5g (%.4g), VDV %.5g (%.4g), MTVV %.5g (%.4g); Wd rms %.5g "
                     "(%.4g)", N[r], k->rms, wk_rms[r], k->vdv, wk_vdv[r], k->mtvv, wk_mtvv[r],
                     d->rms, wd_rms[r]);
        /* single axis: combined = that axis */
        assert_true(rz.combined_rms == k->rms);
        assert_true(rz.combined_mtvv == k->mtvv);
        assert_true(rel(rz.combined_vdv, k->vdv) < 1e-14);
        assert_true(rz.comfort_value == rz.combined_mtvv);
    }
}

/* ---- comfort classes ---- */

static void test_classify(void **state)
{
    (void)state;
    static const struct {
        double v;
        bs_comfort_class c;
    } cases[] = {
        { 0, BS_COMFORT_NOT_UNCOMFORTABLE },     { -1, BS_COMFORT_NOT_UNCOMFORTABLE },
        { 0.3149999, BS_COMFORT_NOT_UNCOMFORTABLE }, { 0.315, BS_COMFORT_A_LITTLE },
        { 0.5, BS_COMFORT_A_LITTLE },            { 0.63, BS_COMFORT_A_LITTLE },
        { 0.6300001, BS_COMFORT_FAIRLY },        { 0.8, BS_COMFORT_FAIRLY },
        { 1.0, BS_COMFORT_FAIRLY },              { 1.0000001, BS_COMFORT_UNCOMFORTABLE },
        { 1.25, BS_COMFORT_UNCOMFORTABLE },      { 1.6, BS_COMFORT_UNCOMFORTABLE },
        { 1.6000001, BS_COMFORT_VERY },          { 2.0, BS_COMFORT_VERY },
        { 2.5, BS_COMFORT_VERY },                { 2.5000001, BS_COMFORT_EXTREMELY },
        { 100, BS_COMFORT_EXTREMELY },           { INFINITY, BS_COMFORT_EXTREMELY },
        { NAN, BS_COMFORT_EXTREMELY },
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++)
        if (bs_comfort_classify(cases[i].v) != cases[i].c)
            fail_msg("%.9g m/s2: class %d, expected %d", cases[i].v,
                     (int)bs_comfort_classify(cases[i].v), (int)cases[i].c);
    /* the exact edges, one ulp either side */
    assert_int_equal(bs_comfort_classify(nextafter(0.315, 0)), BS_COMFORT_NOT_UNCOMFORTABLE);
    assert_int_equal(bs_comfort_classify(nextafter(0.63, 1)), BS_COMFORT_FAIRLY);
    assert_int_equal(bs_comfort_classify(nextafter(1.0, 2)), BS_COMFORT_UNCOMFORTABLE);
    assert_int_equal(bs_comfort_classify(nextafter(1.6, 2)), BS_COMFORT_VERY);
    assert_int_equal(bs_comfort_classify(nextafter(2.5, 3)), BS_COMFORT_EXTREMELY);
    assert_string_equal(bs_comfort_class_name(BS_COMFORT_NOT_UNCOMFORTABLE), "not uncomfortable");
    assert_string_equal(bs_comfort_class_name(BS_COMFORT_A_LITTLE), "a little uncomfortable");
    assert_string_equal(bs_comfort_class_name(BS_COMFORT_FAIRLY), "fairly uncomfortable");
    assert_string_equal(bs_comfort_class_name(BS_COMFORT_UNCOMFORTABLE), "uncomfortable");
    assert_string_equal(bs_comfort_class_name(BS_COMFORT_VERY), "very uncomfortable");
    assert_string_equal(bs_comfort_class_name(BS_COMFORT_EXTREMELY), "extremely uncomfortable");
}

/* ---- metrics on synthetic signals ---- */

/* A sine of amplitude A at f, faded in over the first `ramp` s by the
 * smooth envelope sin^2(pi t / (2 ramp)) (no kink to excite the filter). */
static double *faded_sine(double A, double f, double rate, double seconds, double ramp, size_t *n)
{
    *n = (size_t)llround(rate * seconds);
    double *x = malloc(*n * sizeof *x);
    assert_non_null(x);
    for (size_t i = 0; i < *n; i++) {
        double t = (double)i / rate, e = t < ramp ? sin(M_PI * t / (2 * ramp)) : 1;
        x[i] = A * e * e * sin(2 * M_PI * f * t);
    }
    return x;
}

/* With a fade-in of R = 10 s over a T = 300 s record, the weighted sine's
 *   r.m.s. = g / sqrt 2 * sqrt((T - R + 3R/8) / T)    (int sin^4 = 3R/8 over the fade),
 *   VDV^4  = g^4 * 3/8 * (T - R + 35R/128)           (int sin^8 = 35R/128),
 *   MTVV   = g / sqrt 2 (1 s holds whole periods), peak = g, crest = peak / r.m.s.,
 * with g = A |H(f)| the weighted amplitude (the envelope is slow against the
 * carrier, so the carrier averages to 1/2 and 3/8). The filter delays the
 * envelope by its group delay (~0.3 s for Wd at 1 Hz), which the formulas
 * ignore: relative error ~ 0.3 s * (5/8) / (2 T) in the r.m.s., hence the long
 * record. Measured: Wk 4 Hz r.m.s. 1.0e-4, VDV 5e-5, MTVV 1e-6, peak 7e-5;
 * Wd 1 Hz r.m.s. 3.6e-4, VDV 1.9e-4, MTVV 1.6e-4, peak 1.3e-4. */
static void test_sine_metrics(void **state)
{
    (void)state;
    const double rate = 1000, T = 300, R = 10, A = 0.8;
    const double freqs[2] = { 4, 1 };
    size_t n;
    double *z = faded_sine(A, freqs[0], rate, T, R, &n);
    double *x = faded_sine(A / 2, freqs[1], rate, T, R, &n);
    bs_comfort_result r;
    bs_error err;
    assert_int_equal(bs_comfort_analyze(rate, x, NULL, z, n, &r, &err), BS_OK);
    const double amp[2] = { A, A / 2 };
    const int axis[2] = { 2, 0 };
    const bs_weighting w[2] = { BS_WEIGHT_WK, BS_WEIGHT_WD };
    for (int k = 0; k < 2; k++) {
        const bs_comfort_metrics *m = &r.axis[axis[k]];
        double g = amp[k] * bs_weighting_digital_magnitude(w[k], freqs[k], rate);
        assert_true(rel(g / amp[k], bs_weighting_magnitude(w[k], freqs[k])) < 1e-4);
        double rms = g / sqrt(2.0) * sqrt((T - R + 3 * R / 8) / T);
        double vdv = g * pow(3.0 / 8.0 * (T - R + 35 * R / 128), 0.25);
        double mtvv = g / sqrt(2.0);
        if (rel(m->rms, rms) > 1e-3 || rel(m->vdv, vdv) > 1e-3 || rel(m->mtvv, mtvv) > 1e-3 ||
            rel(m->peak, g) > 1e-3 || rel(m->crest, g / rms) > 2e-3)
            fail_msg("%s sine: rms %.6g (%.6g), VDV %.6g (%.6g), MTVV %.6g (%.6g), peak %.6g "
                     "(%.6g), crest %.6g (%.6g)", bs_weighting_name(w[k]), m->rms, rms, m->vdv,
                     vdv, m->mtvv, mtvv, m->peak, g, m->crest, g / rms);
        assert_true(m->crest == m->peak / m->rms);
    }
    /* combined over x and z */
    const bs_comfort_metrics *mx = &r.axis[0], *mz = &r.axis[2];
    assert_true(rel(r.combined_rms, hypot(mx->rms, mz->rms)) < 1e-14);
    assert_true(rel(r.combined_vdv, pow(pow(mx->vdv, 4) + pow(mz->vdv, 4), 0.25)) < 1e-13);
    /* both steady at the same time: combined MTVV = sqrt(sum of squares) */
    assert_true(rel(r.combined_mtvv, hypot(mx->mtvv, mz->mtvv)) < 1e-3);
    assert_true(r.combined_mtvv <= hypot(mx->mtvv, mz->mtvv) * (1 + 1e-12));
    assert_true(r.comfort_value == r.combined_mtvv);
    assert_int_equal(r.comfort, bs_comfort_classify(r.combined_mtvv));
    assert_int_equal(r.samples, n);
    assert_true(fabs(r.duration - T) < 1e-9);
    assert_int_equal(r.present[0], 1);
    assert_int_equal(r.present[1], 0);
    assert_int_equal(r.present[2], 1);
    assert_int_equal(r.weighting[0], BS_WEIGHT_WD);
    assert_int_equal(r.weighting[2], BS_WEIGHT_WK);
    assert_true(r.axis[1].rms == 0 && r.axis[1].mtvv == 0 && r.axis[1].peak == 0);
    free(x);
    free(z);
}

/* Two shocks on different axes, 10 s apart: the combined running r.m.s. is
 * taken at the same time, so the combined MTVV is the larger of the two, not
 * their root sum of squares; the combined r.m.s. and VDV add. */
static void test_combined_separate_events(void **state)
{
    (void)state;
    const double rate = 500;
    size_t n = (size_t)(30 * rate);
    double *x = calloc(n, sizeof *x), *z = calloc(n, sizeof *z);
    assert_non_null(x);
    assert_non_null(z);
    for (size_t i = 0; i < (size_t)(0.25 * rate); i++) {
        double t = (double)i / rate;
        x[i + (size_t)(5 * rate)] = 2 * sin(2 * M_PI * 4 * t); /* Wd(4 Hz) ~ 0.5 */
        z[i + (size_t)(15 * rate)] = sin(2 * M_PI * 8 * t);    /* Wk(8 Hz) ~ 1.0 */
    }
    bs_comfort_result r;
    assert_int_equal(bs_comfort_analyze(rate, x, NULL, z, n, &r, NULL), BS_OK);
    double big = fmax(r.axis[0].mtvv, r.axis[2].mtvv);
    assert_true(rel(r.combined_mtvv, big) < 1e-9);
    assert_true(r.combined_mtvv < 0.9 * hypot(r.axis[0].mtvv, r.axis[2].mtvv));
    assert_true(rel(r.combined_rms, hypot(r.axis[0].rms, r.axis[2].rms)) < 1e-14);
    /* crest factor of a shock is large */
    assert_true(r.axis[2].crest > 5);
    free(x);
    free(z);
}

/* A deterministic pseudo-random record (an LCG, no dependence on rand()). */
static void noise(double *a, size_t n, uint64_t seed, double scale)
{
    uint64_t s = seed;
    for (size_t i = 0; i < n; i++) {
        s = s * 6364136223846793005ULL + 1442695040888963407ULL;
        a[i] = scale * ((double)(s >> 11) / 9007199254740992.0 - 0.5);
    }
}

/* MTVV against a brute-force 1 s window over the filter's output, with the
 * window's oldest sample weighted by rate - floor(rate) (exactly tau = 1 s),
 * and zeros before the start; also at a non-integer rate. */
static void check_mtvv_brute(double rate)
{
    size_t n = (size_t)(12 * rate);
    double *a = malloc(n * sizeof *a), *y = malloc(n * sizeof *y);
    double *yx = malloc(n * sizeof *yx);
    assert_non_null(a);
    assert_non_null(y);
    assert_non_null(yx);
    noise(a, n, 7, 2);
    for (size_t i = (size_t)(4 * rate); i < (size_t)(5.5 * rate); i++)
        a[i] *= 6; /* a loud stretch */
    /* y axis: half the x signal, reversed */
    double *ay = malloc(n * sizeof *ay);
    assert_non_null(ay);
    for (size_t i = 0; i < n; i++)
        ay[i] = 0.5 * a[n - 1 - i];
    assert_int_equal(bs_weighting_filter(BS_WEIGHT_WD, rate, a, yx, n, NULL), BS_OK);
    assert_int_equal(bs_weighting_filter(BS_WEIGHT_WD, rate, ay, y, n, NULL), BS_OK);
    size_t win = (size_t)floor(rate);
    double frac = rate - floor(rate);
    double best = 0, besty = 0, bestc = 0;
    for (size_t i = 0; i < n; i++) {
        double s = 0, sy = 0;
        for (size_t k = 0; k < win && k <= i; k++) {
            s += yx[i - k] * yx[i - k];
            sy += y[i - k] * y[i - k];
        }
        if (i >= win) {
            s += frac * yx[i - win] * yx[i - win];
            sy += frac * y[i - win] * y[i - win];
        }
        best = fmax(best, s / rate);
        besty = fmax(besty, sy / rate);
        bestc = fmax(bestc, (s + sy) / rate);
    }
    bs_comfort_result r;
    assert_int_equal(bs_comfort_analyze(rate, a, ay, NULL, n, &r, NULL), BS_OK);
    if (rel(r.axis[0].mtvv, sqrt(best)) > 1e-10 || rel(r.axis[1].mtvv, sqrt(besty)) > 1e-10 ||
        rel(r.combined_mtvv, sqrt(bestc)) > 1e-10)
        fail_msg("rate %g: MTVV x %.12g (%.12g), y %.12g (%.12g), combined %.12g (%.12g)", rate,
                 r.axis[0].mtvv, sqrt(best), r.axis[1].mtvv, sqrt(besty), r.combined_mtvv,
                 sqrt(bestc));
    /* and the totals */
    double s2 = 0, s4 = 0, pk = 0;
    for (size_t i = 0; i < n; i++) {
        s2 += yx[i] * yx[i];
        s4 += pow(yx[i], 4);
        pk = fmax(pk, fabs(yx[i]));
    }
    assert_true(rel(r.axis[0].rms, sqrt(s2 / (double)n)) < 1e-12);
    assert_true(rel(r.axis[0].vdv, pow(s4 / rate, 0.25)) < 1e-12);
    assert_true(r.axis[0].peak == pk);
    free(a);
    free(ay);
    free(y);
    free(yx);
}

static void test_mtvv_brute_force(void **state)
{
    (void)state;
    check_mtvv_brute(1000);
    check_mtvv_brute(437.25); /* window of 437 whole samples and a quarter of one */
    check_mtvv_brute(64);
}

/* Streaming one sample at a time gives bs_comfort_analyze's result exactly;
 * reset gives a fresh object's result. */
static void assert_same_result(const bs_comfort_result *a, const bs_comfort_result *b)
{
    for (int j = 0; j < BS_COMFORT_AXES; j++) {
        assert_int_equal(a->present[j], b->present[j]);
        assert_int_equal(a->weighting[j], b->weighting[j]);
        assert_true(a->axis[j].peak == b->axis[j].peak);
        assert_true(a->axis[j].rms == b->axis[j].rms);
        assert_true(a->axis[j].mtvv == b->axis[j].mtvv);
        assert_true(a->axis[j].vdv == b->axis[j].vdv);
        assert_true(a->axis[j].crest == b->axis[j].crest);
    }
    assert_true(a->combined_rms == b->combined_rms);
    assert_true(a->combined_mtvv == b->combined_mtvv);
    assert_true(a->combined_vdv == b->combined_vdv);
    assert_true(a->duration == b->duration);
    assert_int_equal(a->samples, b->samples);
    assert_true(a->comfort_value == b->comfort_value);
    assert_int_equal(a->comfort, b->comfort);
}

static void test_streaming(void **state)
{
    (void)state;
    const double rate = 800;
    const size_t n = 9000;
    double *ax = malloc(n * sizeof *ax), *ay = malloc(n * sizeof *ay), *az = malloc(n * sizeof *az);
    assert_non_null(ax);
    assert_non_null(ay);
    assert_non_null(az);
    noise(ax, n, 1, 1);
    noise(ay, n, 2, 0.5);
    noise(az, n, 3, 3);
    bs_comfort_result want, got, fresh;
    assert_int_equal(bs_comfort_analyze(rate, ax, ay, az, n, &want, NULL), BS_OK);

    const int present[3] = { 1, 1, 1 };
    const bs_weighting w[3] = { BS_WEIGHT_WD, BS_WEIGHT_WD, BS_WEIGHT_WK };
    bs_error err;
    bs_comfort *c = bs_comfort_create(rate, present, w, &err);
    assert_non_null(c);
    bs_comfort_get(c, &got); /* nothing pushed: zeros */
    assert_int_equal(got.samples, 0);
    assert_true(got.combined_mtvv == 0 && got.axis[2].rms == 0 && got.axis[2].crest == 0);
    assert_int_equal(got.comfort, BS_COMFORT_NOT_UNCOMFORTABLE);
    for (size_t i = 0; i < n; i++) {
        double a[3] = { ax[i], ay[i], az[i] };
        bs_comfort_push(c, a);
    }
    bs_comfort_get(c, &got);
    assert_same_result(&got, &want);

    /* reset: another record, then the same result as a fresh object */
    bs_comfort_reset(c);
    for (size_t i = 0; i < n / 3; i++) {
        double a[3] = { az[i], ax[i], ay[i] };
        bs_comfort_push(c, a);
    }
    bs_comfort_reset(c);
    bs_comfort *f = bs_comfort_create(rate, present, w, &err);
    assert_non_null(f);
    for (size_t i = 0; i < n / 2; i++) {
        double a[3] = { ay[i], az[i], ax[i] };
        bs_comfort_push(c, a);
        bs_comfort_push(f, a);
    }
    bs_comfort_get(c, &got);
    bs_comfort_get(f, &fresh);
    assert_same_result(&got, &fresh);
    bs_comfort_free(f);
    bs_comfort_free(c);

    /* only z, through create with the default weightings (NULL) */
    const int zonly[3] = { 0, 0, 1 };
    c = bs_comfort_create(rate, zonly, NULL, &err);
    assert_non_null(c);
    for (size_t i = 0; i < n; i++) {
        double a[3] = { NAN, NAN, az[i] }; /* absent axes are ignored */
        bs_comfort_push(c, a);
    }
    bs_comfort_get(c, &got);
    assert_int_equal(bs_comfort_analyze(rate, NULL, NULL, az, n, &want, NULL), BS_OK);
    assert_same_result(&got, &want);
    assert_int_equal(got.weighting[2], BS_WEIGHT_WK);
    bs_comfort_free(c);
    bs_comfort_free(NULL);
    bs_comfort_reset(NULL);
    free(ax);
    free(ay);
    free(az);
}

/* Two present axes run side by side (the usual Wd + Wk, and Wd + Wd), each
 * axis exactly as it runs alone: its metrics are bit for bit those of a
 * one-axis object fed the same samples, over records whose 1 s window wraps
 * around several times, at an integer and a fractional window. A NaN or an
 * infinity in one axis poisons that axis only (the metrics it gives are NaN)
 * and leaves the other bit for bit as it is alone. */
static void check_axis_alone(const bs_comfort_result *two, const bs_comfort_result *one, int j,
                             int poisoned)
{
    const bs_comfort_metrics *a = &two->axis[j], *b = &one->axis[j];
    if (poisoned) {
        assert_true(isnan(a->rms) && isnan(a->mtvv) && isnan(a->vdv));
        assert_true(isnan(b->rms) && isnan(b->mtvv) && isnan(b->vdv));
        assert_true(a->peak == b->peak || (isnan(a->peak) && isnan(b->peak)));
        return;
    }
    if (memcmp(a, b, sizeof *a) != 0)
        fail_msg("axis %d paired: peak %a rms %a mtvv %a vdv %a; alone: %a %a %a %a", j, a->peak,
                 a->rms, a->mtvv, a->vdv, b->peak, b->rms, b->mtvv, b->vdv);
}

static void test_paired_axes(void **state)
{
    (void)state;
    const double rates[] = { 2000, 437.25 };
    const struct {
        int j0, j1;
        bs_weighting w0, w1;
    } pairs[] = { { 0, 2, BS_WEIGHT_WD, BS_WEIGHT_WK }, { 0, 1, BS_WEIGHT_WD, BS_WEIGHT_WD } };
    const double bad[] = { 0, NAN, INFINITY, -INFINITY }; /* 0: none */
    for (size_t r = 0; r < sizeof rates / sizeof rates[0]; r++) {
        const size_t n = (size_t)(3.6 * rates[r]), at = n / 2;
        double *u = malloc(n * sizeof *u), *v = malloc(n * sizeof *v);
        assert_non_null(u);
        assert_non_null(v);
        noise(u, n, 11 + r, 2);
        noise(v, n, 12 + r, 5);
        for (size_t p = 0; p < sizeof pairs / sizeof pairs[0]; p++)
            for (size_t b = 0; b < sizeof bad / sizeof bad[0]; b++)
                for (int into = 0; into < 2; into++) { /* the axis that gets the bad value */
                    int j0 = pairs[p].j0, j1 = pairs[p].j1;
                    int both[3] = { 0 }, only0[3] = { 0 }, only1[3] = { 0 };
                    bs_weighting w[3] = { BS_WEIGHT_WD, BS_WEIGHT_WD, BS_WEIGHT_WK };
                    both[j0] = both[j1] = only0[j0] = only1[j1] = 1;
                    w[j0] = pairs[p].w0;
                    w[j1] = pairs[p].w1;
                    bs_comfort *c2 = bs_comfort_create(rates[r], both, w, NULL);
                    bs_comfort *c0 = bs_comfort_create(rates[r], only0, w, NULL);
                    bs_comfort *c1 = bs_comfort_create(rates[r], only1, w, NULL);
                    assert_non_null(c2);
                    assert_non_null(c0);
                    assert_non_null(c1);
                    for (size_t i = 0; i < n; i++) {
                        double a[3] = { 0, 0, 0 };
                        a[j0] = u[i];
                        a[j1] = v[i];
                        if (b > 0 && i == at)
                            a[into ? j1 : j0] = bad[b];
                        bs_comfort_push(c2, a);
                        bs_comfort_push(c0, a);
                        bs_comfort_push(c1, a);
                    }
                    bs_comfort_result r2, r0, r1;
                    bs_comfort_get(c2, &r2);
                    bs_comfort_get(c0, &r0);
                    bs_comfort_get(c1, &r1);
                    check_axis_alone(&r2, &r0, j0, b > 0 && into == 0);
                    check_axis_alone(&r2, &r1, j1, b > 0 && into == 1);
                    if (b == 0) /* the combined values from the axes' own */
                        assert_true(r2.combined_rms ==
                                    sqrt(r0.axis[j0].rms * r0.axis[j0].rms +
                                         r1.axis[j1].rms * r1.axis[j1].rms));
                    else
                        assert_true(isnan(r2.combined_mtvv) && isnan(r2.combined_rms));
                    bs_comfort_free(c2);
                    bs_comfort_free(c0);
                    bs_comfort_free(c1);
                }
        free(u);
        free(v);
    }
}

/* A long record (2e6 samples, 2000 s at 1 kHz; the ring wraps 2000 times):
 * noise of amplitude 1 with a loud second at the very end, so that the MTVV
 * is the last window's. It equals a fresh sum over the filter's output to
 * 1e-12, so nothing accumulates in the running sum. */
static void test_long_record(void **state)
{
    (void)state;
    const double rate = 1000;
    const size_t n = 2000000, m = 1000;
    double *a = malloc(n * sizeof *a), *y = malloc(n * sizeof *y);
    assert_non_null(a);
    assert_non_null(y);
    noise(a, n, 99, 2);
    for (size_t i = n - m; i < n; i++)
        a[i] = 5 * sin(2 * M_PI * 6 * (double)i / rate);
    assert_int_equal(bs_weighting_filter(BS_WEIGHT_WK, rate, a, y, n, NULL), BS_OK);
    double best = 0;
    for (size_t i = n - 3 * m; i < n; i++) {
        double s = 0;
        for (size_t k = 0; k < m; k++)
            s += y[i - k] * y[i - k];
        best = fmax(best, s / rate);
    }
    bs_comfort_result r;
    assert_int_equal(bs_comfort_analyze(rate, NULL, NULL, a, n, &r, NULL), BS_OK);
    if (rel(r.axis[2].mtvv, sqrt(best)) > 1e-12)
        fail_msg("long record: MTVV %.15g, fresh sum %.15g", r.axis[2].mtvv, sqrt(best));
    assert_int_equal(r.samples, n);
    assert_true(fabs(r.duration - 2000) < 1e-9);
    free(a);
    free(y);
}

/* Unweighted, a constant signal's running r.m.s. is the constant once the
 * window is full, at any rate, also below 1 Hz (a window shorter than one
 * sample) and at a fractional window; before it is full, the zeros before
 * the start count: after one sample at 2.5 Hz the window holds 0.4 s of it. */
static void test_unweighted_window(void **state)
{
    (void)state;
    const int zonly[3] = { 0, 0, 1 };
    const bs_weighting none[3] = { BS_WEIGHT_NONE, BS_WEIGHT_NONE, BS_WEIGHT_NONE };
    const double rates[] = { 0.5, 1, 2.5, 100 };
    for (size_t k = 0; k < sizeof rates / sizeof rates[0]; k++) {
        bs_comfort *c = bs_comfort_create(rates[k], zonly, none, NULL);
        assert_non_null(c);
        double a[3] = { 0, 0, 2 };
        bs_comfort_result r;
        bs_comfort_push(c, a);
        bs_comfort_get(c, &r);
        /* the window after one sample: min(1 s, dt) of 2^2, over 1 s; below
         * the r.m.s. (2) when dt < 1 s: the record is shorter than the
         * window, and MTVV is reported as the record's r.m.s. (issue 12) */
        double first = sqrt(4 * fmin(1, 1 / rates[k]));
        int is_short = 1 / rates[k] < 1;
        assert_int_equal(r.short_record, is_short);
        assert_int_equal(r.mtvv_is_rms, is_short);
        assert_true(rel(r.axis[2].mtvv, is_short ? 2 : first) < 1e-12);
        assert_true(r.axis[2].mtvv >= r.axis[2].rms);
        assert_true(r.combined_mtvv >= r.combined_rms);
        for (int i = 0; i < 400; i++)
            bs_comfort_push(c, a);
        bs_comfort_get(c, &r);
        assert_true(rel(r.axis[2].mtvv, 2) < 1e-12);
        assert_true(rel(r.axis[2].rms, 2) < 1e-12);
        assert_int_equal(r.short_record, 0); /* 401 samples: >= 1 s at every rate here */
        assert_true(rel(r.axis[2].vdv, pow(16 * 401 / rates[k], 0.25)) < 1e-12);
        assert_int_equal(r.weighting[2], BS_WEIGHT_NONE);
        bs_comfort_free(c);
    }
}

/* Short records (issue 12): a 0.5 s burst of a 2 m/s^2 constant, unweighted,
 * at 100 Hz: the 1 s window with zeros before the start gives
 * 2 sqrt(0.5) = 1.41 < the r.m.s. 2, so MTVV is the r.m.s. and the class
 * comes from it. And a record a little longer than the window with its
 * energy in two pieces 1.1 s apart: the largest 1 s window holds one piece,
 * E/2 over 1 s, below E / 1.2 s: MTVV is the r.m.s. there too. */
static void test_short_record(void **state)
{
    (void)state;
    const int zonly[3] = { 0, 0, 1 };
    const bs_weighting none[3] = { BS_WEIGHT_NONE, BS_WEIGHT_NONE, BS_WEIGHT_NONE };
    bs_comfort *c = bs_comfort_create(100, zonly, none, NULL);
    assert_non_null(c);
    double a[3] = { 0, 0, 2 };
    for (int i = 0; i < 50; i++)
        bs_comfort_push(c, a);
    bs_comfort_result r;
    bs_comfort_get(c, &r);
    assert_int_equal(r.short_record, 1);
    assert_int_equal(r.mtvv_is_rms, 1);
    assert_true(rel(r.axis[2].rms, 2) < 1e-12);
    assert_true(rel(r.axis[2].mtvv, 2) < 1e-12);
    assert_true(rel(r.combined_mtvv, 2) < 1e-12);
    assert_true(rel(r.comfort_value, 2) < 1e-12);
    assert_int_equal(r.comfort, bs_comfort_classify(2.0));
    /* 1.2 s: a sample of 1 at t = 0.1 s and at 1.2 s, zeros else */
    bs_comfort_reset(c);
    for (int i = 0; i < 121; i++) {
        a[2] = i == 10 || i == 120 ? 1 : 0;
        bs_comfort_push(c, a);
    }
    bs_comfort_get(c, &r);
    assert_int_equal(r.short_record, 0);
    assert_int_equal(r.mtvv_is_rms, 1);
    double rms = sqrt(2.0 / 121); /* 0.129; one sample in a 1 s window: sqrt(0.01) = 0.1 */
    assert_true(rel(r.axis[2].rms, rms) < 1e-12);
    assert_true(rel(r.axis[2].mtvv, rms) < 1e-12);
    /* 3 s with the samples 1 s apart and more: the window's value stands */
    bs_comfort_reset(c);
    for (int i = 0; i < 300; i++) {
        a[2] = i == 50 || i == 55 ? 1 : 0;
        bs_comfort_push(c, a);
    }
    bs_comfort_get(c, &r);
    assert_int_equal(r.mtvv_is_rms, 0);
    assert_true(rel(r.axis[2].mtvv, sqrt(0.02)) < 1e-12); /* both in one window: 2 x 0.01 s / 1 s */
    bs_comfort_free(c);
}

/* ---- errors ---- */

static void expect_error(bs_status st, const bs_error *err, bs_status want, const char *text)
{
    assert_int_equal(st, want);
    assert_int_equal(err->status, want);
    if (!strstr(err->message, text))
        fail_msg("message '%s' lacks '%s'", err->message, text);
}

static void test_errors(void **state)
{
    (void)state;
    bs_error err;
    const int all[3] = { 1, 1, 1 }, none[3] = { 0, 0, 0 }, zonly[3] = { 0, 0, 1 };
    const bs_weighting w[3] = { BS_WEIGHT_WD, BS_WEIGHT_WD, BS_WEIGHT_WK };
    const double bad_rates[] = { 0, -100, NAN, INFINITY, -INFINITY };
    for (size_t i = 0; i < sizeof bad_rates / sizeof bad_rates[0]; i++) {
        bs_error_clear(&err);
        assert_null(bs_comfort_create(bad_rates[i], all, w, &err));
        expect_error(err.status, &err, BS_EINVAL, "sample rate");
        bs_error_clear(&err);
        double x[2] = { 0, 1 }, y[2];
        expect_error(bs_weighting_filter(BS_WEIGHT_WK, bad_rates[i], x, y, 2, &err), &err,
                     BS_EINVAL, "sample rate");
        bs_comfort_result r;
        bs_error_clear(&err);
        expect_error(bs_comfort_analyze(bad_rates[i], x, NULL, NULL, 2, &r, &err), &err,
                     BS_EINVAL, "sample rate");
        assert_true(isnan(bs_weighting_digital_magnitude(BS_WEIGHT_WK, 1, bad_rates[i])));
    }
    /* no axis */
    bs_error_clear(&err);
    assert_null(bs_comfort_create(1000, none, w, &err));
    expect_error(err.status, &err, BS_EINVAL, "no axis");
    bs_error_clear(&err);
    assert_null(bs_comfort_create(1000, NULL, w, &err));
    expect_error(err.status, &err, BS_EINVAL, "no axis");
    bs_comfort_result r;
    bs_error_clear(&err);
    expect_error(bs_comfort_analyze(1000, NULL, NULL, NULL, 10, &r, &err), &err, BS_EINVAL,
                 "no axis");
    /* an unknown weighting on a present axis; ignored on an absent one */
    const bs_weighting badw[3] = { (bs_weighting)17, BS_WEIGHT_WD, BS_WEIGHT_WK };
    bs_error_clear(&err);
    assert_null(bs_comfort_create(1000, all, badw, &err));
    expect_error(err.status, &err, BS_EINVAL, "axis x: unknown weighting 17");
    bs_comfort *c = bs_comfort_create(1000, zonly, badw, &err);
    assert_non_null(c);
    bs_comfort_free(c);
    /* a rate too low for a weighting's corners: Wk needs > 25 Hz, Wd > 4 Hz */
    bs_error_clear(&err);
    assert_null(bs_comfort_create(20, zonly, w, &err));
    expect_error(err.status, &err, BS_EINVAL, "axis z: sample rate 20 Hz is too low for the Wk");
    expect_error(err.status, &err, BS_EINVAL, "12.5 Hz");
    const int xonly[3] = { 1, 0, 0 };
    c = bs_comfort_create(20, xonly, w, &err); /* Wd at 20 Hz: fine, no band-limit low-pass */
    assert_non_null(c);
    bs_comfort_free(c);
    assert_true(isnan(bs_weighting_digital_magnitude(BS_WEIGHT_WK, 1, 20)));
    assert_false(isnan(bs_weighting_digital_magnitude(BS_WEIGHT_WD, 1, 20)));
    /* below 200 Hz the 100 Hz band limit is left out (sampling band-limits) */
    assert_true(rel(bs_weighting_digital_magnitude(BS_WEIGHT_WK, 4, 100),
                    bs_weighting_magnitude(BS_WEIGHT_WK, 4)) < 0.02);
    /* filter: unknown weighting, NULL arrays */
    double x[3] = { 1, 2, 3 };
    bs_error_clear(&err);
    expect_error(bs_weighting_filter((bs_weighting)-1, 1000, x, x, 3, &err), &err, BS_EINVAL,
                 "unknown weighting");
    bs_error_clear(&err);
    expect_error(bs_weighting_filter(BS_WEIGHT_WD, 1000, NULL, x, 3, &err), &err, BS_EINVAL,
                 "input");
    bs_error_clear(&err);
    expect_error(bs_weighting_filter(BS_WEIGHT_WD, 1000, x, NULL, 3, &err), &err, BS_EINVAL,
                 "output");
    assert_int_equal(bs_weighting_filter(BS_WEIGHT_WD, 1000, NULL, NULL, 0, &err), BS_OK);
    assert_true(isnan(bs_weighting_digital_magnitude((bs_weighting)9, 1, 1000)));
    /* analyze: empty record, NULL result, a non-finite sample */
    bs_error_clear(&err);
    expect_error(bs_comfort_analyze(1000, x, NULL, NULL, 0, &r, &err), &err, BS_EINVAL, "empty");
    bs_error_clear(&err);
    expect_error(bs_comfort_analyze(1000, x, NULL, NULL, 3, NULL, &err), &err, BS_EINVAL,
                 "result");
    double z[6] = { 0, 1, 2, 3, 4, NAN };
    bs_error_clear(&err);
    expect_error(bs_comfort_analyze(1000, NULL, NULL, z, 6, &r, &err), &err, BS_EINVAL,
                 "axis z, sample 5");
    z[5] = 5;
    x[1] = INFINITY;
    bs_error_clear(&err);
    expect_error(bs_comfort_analyze(1000, x, NULL, z, 3, &r, &err), &err, BS_EINVAL,
                 "axis x, sample 1");
    /* a NULL error pointer is allowed everywhere */
    assert_null(bs_comfort_create(0, all, w, NULL));
    assert_int_equal(bs_comfort_analyze(-1, z, NULL, NULL, 3, &r, NULL), BS_EINVAL);
    assert_int_equal(bs_weighting_filter(BS_WEIGHT_WK, 10, z, z, 3, NULL), BS_EINVAL);
}

/* The band limits alone (BS_WEIGHT_BAND, for the design speed's seat-pan
 * peak): two second-order Butterworth stages of ISO 2631-1 Annex A.2, so
 * |H| = 1/sqrt 2 at their corners f1 = 0.4 Hz and f2 = 100 Hz (up to the
 * other stage's |H| there: 1 - 8e-10 and 1 - 2.6e-13, from the Butterworth
 * formula 1/sqrt(1 + (f/fc)^4)), and 1 - 1.3e-4 at 4 Hz (both stages). */
static void test_band_limiting_only(void **state)
{
    (void)state;
    const double s2 = 1 / sqrt(2.0);
    double hp4 = 1 / sqrt(1 + pow(0.4 / 4.0, 4)), lp4 = 1 / sqrt(1 + pow(4.0 / 100.0, 4));
    assert_true(fabs(bs_weighting_magnitude(BS_WEIGHT_BAND, 0.4) - s2) < 1e-8);
    assert_true(fabs(bs_weighting_magnitude(BS_WEIGHT_BAND, 100) - s2) < 1e-8);
    assert_true(fabs(bs_weighting_magnitude(BS_WEIGHT_BAND, 4) - hp4 * lp4) < 1e-12);
    /* far below f1 it falls as (f/f1)^2 */
    assert_true(fabs(bs_weighting_magnitude(BS_WEIGHT_BAND, 0.004) / 1e-4 - 1) < 1e-6);
    assert_string_equal(bs_weighting_name(BS_WEIGHT_BAND), "band");
    /* a 4 Hz sine passes with its amplitude: the peak of the filtered signal
     * after the transient is hp4 * lp4 within the digital filter's warping */
    const double rate = 2000;
    const size_t n = 20000;
    double *in = malloc(n * sizeof *in), *out = malloc(n * sizeof *out);
    for (size_t i = 0; i < n; i++)
        in[i] = sin(2 * M_PI * 4.0 * (double)i / rate);
    assert_int_equal(bs_weighting_filter(BS_WEIGHT_BAND, rate, in, out, n, NULL), BS_OK);
    double peak = 0;
    for (size_t i = n / 2; i < n; i++)
        peak = fmax(peak, fabs(out[i]));
    assert_true(fabs(peak - bs_weighting_digital_magnitude(BS_WEIGHT_BAND, 4.0, rate)) < 2e-4);
    assert_true(fabs(peak - hp4 * lp4) < 1e-3);
    free(in);
    free(out);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_band_limiting_only),
        cmocka_unit_test(test_analogue_magnitude),
        cmocka_unit_test(test_digital_magnitude_table),
        cmocka_unit_test(test_digital_is_warped_analogue),
        cmocka_unit_test(test_filter_gain),
        cmocka_unit_test(test_iso8041_table8),
        cmocka_unit_test(test_classify),
        cmocka_unit_test(test_sine_metrics),
        cmocka_unit_test(test_combined_separate_events),
        cmocka_unit_test(test_mtvv_brute_force),
        cmocka_unit_test(test_streaming),
        cmocka_unit_test(test_paired_axes),
        cmocka_unit_test(test_long_record),
        cmocka_unit_test(test_unweighted_window),
        cmocka_unit_test(test_short_record),
        cmocka_unit_test(test_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
