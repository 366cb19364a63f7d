/* Ride comfort by ISO 2631-1: the frequency weightings of Annex A as digital
 * filters, and the metrics of §6 on the weighted signal (docs/comfort.md).
 *
 * Filters. Each weighting is the product of up to four analogue stages
 * (band-limit high-pass, band-limit low-pass, a-v transition, upward step),
 * each a ratio of polynomials of degree <= 2 in s. Each stage becomes one
 * biquad by the bilinear transform s = 2 fs (z - 1)/(z + 1), after its corner
 * frequencies are prewarped, w' = 2 fs tan(w / (2 fs)), so that the digital
 * stage has its corners where the analogue one has them. The response at any
 * other frequency f is the analogue stage's at the warped frequency
 * 2 fs tan(pi f / fs) / (2 pi), which is what limits the accuracy near the
 * Nyquist frequency (docs/comfort.md gives the figures).
 *
 * The band-limiting low-pass (f2 = 100 Hz) is left out when f2 is at or
 * above the Nyquist frequency (rate <= 200 Hz): the sampled signal holds
 * nothing above rate / 2 then, and the prewarped corner would be infinite.
 * Every other corner must be below the Nyquist frequency.
 *
 * Metrics. MTVV is the largest 1 s linear running r.m.s. The window holds the
 * last floor(rate) samples with weight 1 and the one before them with weight
 * rate - floor(rate), so that it spans exactly tau = 1 s for any rate; it is a
 * ring buffer of squared weighted samples with a running sum that is
 * recomputed from the buffer each time the ring wraps, so rounding errors
 * cannot accumulate over a long record. The totals (r.m.s., VDV) use
 * compensated (Neumaier) summation.
 */
#include "bumpsim/comfort.h"

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* Window of the running r.m.s. (s). */
#define COMFORT_TAU BS_COMFORT_TAU
/* Q of the band-limiting filters. */
#define Q_BAND 0.70710678118654752440

/* ---- weighting definitions (reference/iso2631.md, ISO 2631-1 Annex A) ---- */

typedef struct weight_def {
    double f1, f2;     /* band limits (Hz) */
    double f3, f4, q4; /* a-v transition */
    double f5, q5;     /* upward step */
    double f6, q6;
    double k;
} weight_def;

#define INF_F INFINITY

static const weight_def WEIGHT_DEFS[BS_WEIGHT_BAND + 1] = {
    [BS_WEIGHT_WK] = { 0.4, 100, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91, 1 },
    [BS_WEIGHT_WD] = { 0.4, 100, 2, 2, 0.63, INF_F, 0, INF_F, 0, 1 },
    [BS_WEIGHT_WC] = { 0.4, 100, 8, 8, 0.63, INF_F, 0, INF_F, 0, 1 },
    [BS_WEIGHT_WE] = { 0.4, 100, 1, 1, 0.63, INF_F, 0, INF_F, 0, 1 },
    /* BS_WEIGHT_NONE has no stages (make_stages returns none) */
    [BS_WEIGHT_NONE] = { INF_F, INF_F, INF_F, INF_F, 0, INF_F, 0, INF_F, 0, 1 },
    /* the band limits alone: the high-pass and low-pass of Wk/Wd without their weighting */
    [BS_WEIGHT_BAND] = { 0.4, 100, INF_F, INF_F, 0, INF_F, 0, INF_F, 0, 1 },
};

static int weighting_valid(bs_weighting w)
{
    return (int)w >= (int)BS_WEIGHT_WK && (int)w <= (int)BS_WEIGHT_BAND;
}

const char *bs_weighting_name(bs_weighting w)
{
    switch (w) {
    case BS_WEIGHT_WK: return "Wk";
    case BS_WEIGHT_WD: return "Wd";
    case BS_WEIGHT_WC: return "Wc";
    case BS_WEIGHT_WE: return "We";
    case BS_WEIGHT_NONE: return "none";
    case BS_WEIGHT_BAND: return "band";
    }
    return "unknown";
}

/* An analogue stage H(s) = (b0 + b1 s + b2 s^2) / (a0 + a1 s + a2 s^2). */
typedef struct stage {
    double b[3], a[3];
} stage;

#define MAX_STAGES 4

/* The identity map of angular frequencies (the analogue filter itself). */
static double no_warp(double w, double rate)
{
    (void)rate;
    return w;
}

/* Prewarping for the bilinear transform at `rate`. */
static double prewarp(double w, double rate)
{
    return 2.0 * rate * tan(w / (2.0 * rate));
}

/* The stages of weighting w with every corner mapped through warp.
 * lowpass: include the band-limiting low-pass. Returns their number. */
static int make_stages(bs_weighting w, double rate, double (*warp)(double, double), int lowpass,
                       stage st[MAX_STAGES])
{
    if (w == BS_WEIGHT_NONE)
        return 0;
    const weight_def *d = &WEIGHT_DEFS[w];
    int n = 0;
    if (isfinite(d->f1)) { /* high-pass: s^2 / (s^2 + w1 s / Q1 + w1^2) */
        double w1 = warp(2 * M_PI * d->f1, rate);
        st[n++] = (stage){ { 0, 0, 1 }, { w1 * w1, w1 / Q_BAND, 1 } };
    }
    if (isfinite(d->f2) && lowpass) { /* low-pass: w2^2 / (s^2 + w2 s / Q2 + w2^2) */
        double w2 = warp(2 * M_PI * d->f2, rate);
        st[n++] = (stage){ { w2 * w2, 0, 0 }, { w2 * w2, w2 / Q_BAND, 1 } };
    }
    if (isfinite(d->f4)) { /* a-v transition: K (1 + s/w3) / (1 + s/(Q4 w4) + (s/w4)^2) */
        double w4 = warp(2 * M_PI * d->f4, rate);
        double inv3 = isfinite(d->f3) ? 1.0 / warp(2 * M_PI * d->f3, rate) : 0.0;
        st[n++] = (stage){ { d->k, d->k * inv3, 0 }, { 1, 1 / (d->q4 * w4), 1 / (w4 * w4) } };
    }
    if (isfinite(d->f5) && isfinite(d->f6)) {
        /* upward step: (w5/w6)^2 (1 + s/(Q5 w5) + (s/w5)^2) / (1 + s/(Q6 w6) + (s/w6)^2) */
        double w5 = warp(2 * M_PI * d->f5, rate), w6 = warp(2 * M_PI * d->f6, rate);
        double g = (w5 / w6) * (w5 / w6);
        st[n++] = (stage){ { g, g / (d->q5 * w5), g / (w5 * w5) },
                           { 1, 1 / (d->q6 * w6), 1 / (w6 * w6) } };
    }
    return n;
}

/* |p0 + p1 s + p2 s^2| at s = j w. */
static double poly_abs_jw(const double p[3], double w)
{
    return hypot(p[0] - p[2] * w * w, p[1] * w);
}

double bs_weighting_magnitude(bs_weighting w, double f)
{
    if (!weighting_valid(w) || isnan(f))
        return NAN;
    stage st[MAX_STAGES];
    int n = make_stages(w, 0, no_warp, 1, st);
    double om = 2 * M_PI * fabs(f), h = 1;
    for (int i = 0; i < n; i++)
        h *= poly_abs_jw(st[i].b, om) / poly_abs_jw(st[i].a, om);
    return h;
}

/* ---- digital filters ---- */

/* y = (b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2) x, direct form II
 * transposed, with its state. */
typedef struct biquad {
    double b0, b1, b2, a1, a2;
    double s1, s2;
    double mz; /* -0.0, after s2: biquad_step adds it to b2 x - a2 y (an exact identity) */
} biquad;

typedef struct cascade {
    int n;
    biquad q[MAX_STAGES];
} cascade;

/* Checks that weighting w can be realised at `rate`; the message names what is wrong. */
static bs_status check_rate(bs_weighting w, double rate, bs_error *err)
{
    if (!(rate > 0) || !isfinite(rate))
        return bs_error_set(err, BS_EINVAL, "sample rate %g Hz: must be a finite number > 0",
                            rate);
    if (!weighting_valid(w))
        return bs_error_set(err, BS_EINVAL, "unknown weighting %d", (int)w);
    if (w == BS_WEIGHT_NONE)
        return BS_OK;
    const weight_def *d = &WEIGHT_DEFS[w];
    const double corners[] = { d->f1, d->f3, d->f4, d->f5, d->f6 };
    double top = 0;
    for (size_t i = 0; i < sizeof corners / sizeof corners[0]; i++)
        if (isfinite(corners[i]) && corners[i] > top)
            top = corners[i];
    if (!(top < rate / 2))
        return bs_error_set(err, BS_EINVAL,
                            "sample rate %g Hz is too low for the %s weighting: its corner "
                            "frequency %g Hz must be below the Nyquist frequency (rate > %g Hz)",
                            rate, bs_weighting_name(w), top, 2 * top);
    return BS_OK;
}

/* The digital filter of w at rate (check_rate must have passed). */
static void make_cascade(bs_weighting w, double rate, cascade *c)
{
    stage st[MAX_STAGES];
    int lowpass = w != BS_WEIGHT_NONE && WEIGHT_DEFS[w].f2 < rate / 2;
    c->n = make_stages(w, rate, prewarp, lowpass, st);
    const double k = 2 * rate, k2 = k * k;
    for (int i = 0; i < c->n; i++) {
        const double *b = st[i].b, *a = st[i].a;
        double B0 = b[0] + b[1] * k + b[2] * k2;
        double B1 = 2 * (b[0] - b[2] * k2);
        double B2 = b[0] - b[1] * k + b[2] * k2;
        double A0 = a[0] + a[1] * k + a[2] * k2;
        double A1 = 2 * (a[0] - a[2] * k2);
        double A2 = a[0] - a[1] * k + a[2] * k2;
        c->q[i] = (biquad){ B0 / A0, B1 / A0, B2 / A0, A1 / A0, A2 / A0, 0, 0, -0.0 };
    }
}

static void cascade_reset(cascade *c)
{
    for (int i = 0; i < c->n; i++)
        c->q[i].s1 = c->q[i].s2 = 0;
}

static double cascade_step(cascade *c, double x)
{
    for (int i = 0; i < c->n; i++) {
        biquad *q = &c->q[i];
        double y = q->b0 * x + q->s1;
        q->s1 = q->b1 * x - q->a1 * y + q->s2;
        q->s2 = q->b2 * x - q->a2 * y;
        x = y;
    }
    return x;
}

double bs_weighting_digital_magnitude(bs_weighting w, double f, double rate)
{
    if (isnan(f) || check_rate(w, rate, NULL) != BS_OK)
        return NAN;
    cascade c;
    make_cascade(w, rate, &c);
    /* |b0 + b1 z^-1 + b2 z^-2| at z = e^(j th), written without cancellation at
     * small th: e^(j th) times it is (S - 2 (b0 + b2) sin^2(th/2)) + j (b0 - b2) sin th
     * with S = b0 + b1 + b2 (exactly 0 for the high-pass's double zero at z = 1). */
    double th = 2 * M_PI * fabs(f) / rate, h = 1;
    double sh = sin(th / 2), s2h = 2 * sh * sh, sn = sin(th);
    for (int i = 0; i < c.n; i++) {
        const biquad *q = &c.q[i];
        double num = hypot(q->b0 + q->b1 + q->b2 - (q->b0 + q->b2) * s2h, (q->b0 - q->b2) * sn);
        double den = hypot(1 + q->a1 + q->a2 - (1 + q->a2) * s2h, (1 - q->a2) * sn);
        h *= num / den;
    }
    return h;
}

bs_status bs_weighting_filter(bs_weighting w, double rate, const double *in, double *out,
                              size_t n, bs_error *err)
{
    bs_status st = check_rate(w, rate, err);
    if (st != BS_OK)
        return st;
    if (n > 0 && (!in || !out))
        return bs_error_set(err, BS_EINVAL, "weighting filter: %s is NULL",
                            !in ? "the input" : "the output");
    cascade c;
    make_cascade(w, rate, &c);
    for (size_t i = 0; i < n; i++)
        out[i] = cascade_step(&c, in[i]);
    return BS_OK;
}

/* ---- comfort classes (Annex C) ---- */

bs_comfort_class bs_comfort_classify(double aw_ms2)
{
    /* The mildest band that contains the value. NaN falls through to the worst. */
    if (aw_ms2 < 0.315)
        return BS_COMFORT_NOT_UNCOMFORTABLE;
    if (aw_ms2 <= 0.63)
        return BS_COMFORT_A_LITTLE;
    if (aw_ms2 <= 1.0)
        return BS_COMFORT_FAIRLY;
    if (aw_ms2 <= 1.6)
        return BS_COMFORT_UNCOMFORTABLE;
    if (aw_ms2 <= 2.5)
        return BS_COMFORT_VERY;
    return BS_COMFORT_EXTREMELY;
}

const char *bs_comfort_class_name(bs_comfort_class c)
{
    switch (c) {
    case BS_COMFORT_NOT_UNCOMFORTABLE: return "not uncomfortable";
    case BS_COMFORT_A_LITTLE: return "a little uncomfortable";
    case BS_COMFORT_FAIRLY: return "fairly uncomfortable";
    case BS_COMFORT_UNCOMFORTABLE: return "uncomfortable";
    case BS_COMFORT_VERY: return "very uncomfortable";
    case BS_COMFORT_EXTREMELY: return "extremely uncomfortable";
    }
    return "unknown";
}

/* ---- the streaming analysis ---- */

/* Compensated (Neumaier) sums of the squares and fourth powers: s[0], s[1]
 * the sums, c[0], c[1] their compensations. */
typedef struct ksum2 {
    double s[2], c[2];
} ksum2;

/* Adds q and q q (q >= 0, or NaN) to k. Neumaier's test |s| >= |x| on sums
 * of non-negative terms needs no absolute values (a NaN fails both forms). */
static inline __attribute__((always_inline)) void ksum2_add(ksum2 *k, double q)
{
#if defined(__SSE2__)
    /* Both at once, branch-free: with s, x >= 0 the term of larger magnitude is
     * max(x, s) = x > s ? x : s (MAXPD), the other min(x, s) = x < s ? x : s,
     * as the test s >= x picks them (s = x: the same value either way; NaN:
     * t is NaN and so is the compensation's increment either way). */
    __m128d x = _mm_set_pd(q * q, q);
    __m128d s = _mm_loadu_pd(k->s), c = _mm_loadu_pd(k->c);
    __m128d t = _mm_add_pd(s, x);
    __m128d big = _mm_max_pd(x, s), small = _mm_min_pd(x, s);
    c = _mm_add_pd(c, _mm_add_pd(_mm_sub_pd(big, t), small));
    _mm_storeu_pd(k->s, t);
    _mm_storeu_pd(k->c, c);
#else
    const double x2[2] = { q, q * q };
    for (int i = 0; i < 2; i++) {
        double s = k->s[i], c = k->c[i], x = x2[i];
        double t = s + x;
        if (s >= x)
            c += (s - t) + x;
        else
            c += (x - t) + s;
        k->s[i] = t;
        k->c[i] = c;
    }
#endif
}

typedef struct axis_state {
    cascade filter;
    double *ring;   /* the last win + 1 squared weighted samples */
    double full;    /* sum of the last win of them (weight 1) */
    ksum2 sums;     /* of the squares and the fourth powers */
    double peak;
    double max_ms;  /* largest running mean square */
    int axis;       /* its index in the sample (0, 1, 2: x, y, z) */
} axis_state;

typedef void (*push_fn)(bs_comfort *c, const double *a);

#if defined(__GNUC__) && defined(__SSE2__)
#define COMFORT_PAIRS 1
/* Two doubles in one SSE2 register: each lane does IEEE double arithmetic,
 * exactly as the scalar operations would. */
typedef double v2d __attribute__((vector_size(16)));

/* One biquad stage of two axes side by side: lane 0 the first present axis,
 * lane 1 the second. */
typedef struct biquad2 {
    v2d b0, b1, b2, a1, a2;
    v2d s1, s2;
} biquad2;

/* Two present axes with 3 + 3 or 3 + 4 stages (push_pair): their filters and
 * statistics in pairs, lane k for act[k]. With 3 + 4, q[3] is the second
 * axis' fourth stage in lane 1 and the identity in lane 0: y = 1 x + -0 with
 * s1 put back to -0 after each step (x + -0 is x for every x, NaN and -0
 * included). The axes' own states (filter, ring, full, sums, peak, max_ms)
 * are unused. */
typedef struct pair_state {
    biquad2 q[4];
    v2d peak, s2, c2, s4, c4; /* the ksum2 fields of both axes: sums, compensations */
    v2d full, max_ms;
    v2d frac, dt;             /* c->frac, c->dt in both lanes */
    v2d *ring;                /* the last win + 1 squared weighted samples of both */
    int axis[2];              /* act[0]->axis, act[1]->axis */
    int n1;                   /* the second axis' stage count: 3 or 4 */
} pair_state;
#define PAIRED(c) ((c)->paired)
#else
#define COMFORT_PAIRS 0
#define PAIRED(c) 0
#endif

struct bs_comfort {
    push_fn push;      /* bs_comfort_push for these axes and filters (choose_push) */
    double rate, dt;
    int present[BS_COMFORT_AXES];
    bs_weighting weighting[BS_COMFORT_AXES];
    axis_state ax[BS_COMFORT_AXES];
    int nact;                          /* number of present axes */
    axis_state *act[BS_COMFORT_AXES];  /* the present axes, in order x, y, z */
    size_t win;        /* samples of weight 1 in the running window: floor(rate tau) */
    double frac;       /* weight of the one before them: rate tau - win */
    size_t len;        /* ring length: win + 1 */
    size_t pos;        /* next ring slot to write (holds the oldest sample) */
    double max_comb_ms;/* largest sum over axes of the running mean squares */
    size_t n;
#if COMFORT_PAIRS
    int paired;        /* the two present axes run side by side in pr (pair_state) */
    pair_state pr;
#endif
};

static push_fn choose_push(const bs_comfort *c);

static const bs_weighting DEFAULT_WEIGHTING[BS_COMFORT_AXES] = { BS_WEIGHT_WD, BS_WEIGHT_WD,
                                                                 BS_WEIGHT_WK };
static const char AXIS_NAME[BS_COMFORT_AXES] = { 'x', 'y', 'z' };

bs_comfort *bs_comfort_create(double rate, const int present[BS_COMFORT_AXES],
                              const bs_weighting weighting[BS_COMFORT_AXES], bs_error *err)
{
    if (!(rate > 0) || !isfinite(rate)) {
        bs_error_set(err, BS_EINVAL, "comfort: sample rate %g Hz: must be a finite number > 0",
                     rate);
        return NULL;
    }
    if (!weighting)
        weighting = DEFAULT_WEIGHTING;
    int any = 0;
    for (int j = 0; j < BS_COMFORT_AXES; j++) {
        if (!present || !present[j])
            continue;
        any = 1;
        if (check_rate(weighting[j], rate, err) != BS_OK) {
            bs_error_prefix(err, "comfort: axis %c", AXIS_NAME[j]);
            return NULL;
        }
    }
    if (!any) {
        bs_error_set(err, BS_EINVAL, "comfort: no axis present (give at least one of x, y, z)");
        return NULL;
    }
    double wf = floor(rate * COMFORT_TAU);
    if (wf > 1e9) {
        bs_error_set(err, BS_EINVAL, "comfort: sample rate %g Hz is too high (the 1 s window "
                     "would hold more than 1e9 samples)", rate);
        return NULL;
    }
    /* aligned for the SSE2 pairs (malloc's alignment need not be theirs) */
    bs_comfort *c = aligned_alloc(_Alignof(bs_comfort), sizeof *c);
    if (c)
        memset(c, 0, sizeof *c);
    if (!c) {
        bs_error_set(err, BS_ENOMEM, "comfort: out of memory");
        return NULL;
    }
    c->rate = rate;
    c->dt = 1.0 / rate;
    c->win = (size_t)wf;
    c->frac = rate * COMFORT_TAU - wf;
    c->len = c->win + 1;
    for (int j = 0; j < BS_COMFORT_AXES; j++) {
        c->present[j] = present[j] != 0;
        c->weighting[j] = c->present[j] ? weighting[j] : BS_WEIGHT_NONE;
        if (!c->present[j])
            continue;
        c->ax[j].axis = j;
        c->act[c->nact++] = &c->ax[j];
        make_cascade(c->weighting[j], rate, &c->ax[j].filter);
    }
#if COMFORT_PAIRS
    c->paired = c->nact == 2 && c->win > 0 && c->act[0]->filter.n == 3 &&
                (c->act[1]->filter.n == 3 || c->act[1]->filter.n == 4);
    if (c->paired) {
        pair_state *p = &c->pr;
        p->n1 = c->act[1]->filter.n;
        for (int i = 0; i < p->n1; i++) {
            static const biquad one = { 1, 0, 0, 0, 0, 0, 0, -0.0 };
            const biquad *q0 = i < 3 ? &c->act[0]->filter.q[i] : &one;
            const biquad *q1 = &c->act[1]->filter.q[i];
            p->q[i] = (biquad2){ { q0->b0, q1->b0 }, { q0->b1, q1->b1 }, { q0->b2, q1->b2 },
                                 { q0->a1, q1->a1 }, { q0->a2, q1->a2 }, { 0, 0 }, { 0, 0 } };
        }
        p->frac = (v2d){ c->frac, c->frac };
        p->dt = (v2d){ c->dt, c->dt };
        p->axis[0] = c->act[0]->axis;
        p->axis[1] = c->act[1]->axis;
        /* 16-byte aligned: the size is a multiple of it */
        c->pr.ring = aligned_alloc(sizeof(v2d), c->len * sizeof *c->pr.ring);
        if (!c->pr.ring) {
            bs_error_set(err, BS_ENOMEM, "comfort: out of memory (window of %zu samples)",
                         c->len);
            bs_comfort_free(c);
            return NULL;
        }
    }
#endif
    for (int k = 0; k < c->nact && !PAIRED(c); k++) {
        axis_state *a = c->act[k];
        a->ring = malloc(c->len * sizeof *a->ring);
        if (!a->ring) {
            bs_error_set(err, BS_ENOMEM, "comfort: out of memory (window of %zu samples)",
                         c->len);
            bs_comfort_free(c);
            return NULL;
        }
    }
    c->push = choose_push(c);
    bs_comfort_reset(c);
    return c;
}

void bs_comfort_free(bs_comfort *c)
{
    if (!c)
        return;
    for (int j = 0; j < BS_COMFORT_AXES; j++)
        free(c->ax[j].ring);
#if COMFORT_PAIRS
    free(c->pr.ring);
#endif
    free(c);
}

void bs_comfort_reset(bs_comfort *c)
{
    if (!c)
        return;
    for (int j = 0; j < BS_COMFORT_AXES; j++) {
        axis_state *a = &c->ax[j];
        if (!c->present[j])
            continue;
        cascade_reset(&a->filter);
        if (a->ring)
            memset(a->ring, 0, c->len * sizeof *a->ring);
        a->full = 0;
        a->sums = (ksum2){ { 0, 0 }, { 0, 0 } };
        a->peak = 0;
        a->max_ms = 0;
    }
#if COMFORT_PAIRS
    if (c->paired) {
        pair_state *p = &c->pr;
        for (int i = 0; i < p->n1; i++)
            p->q[i].s1 = p->q[i].s2 = (v2d){ 0, 0 };
        if (p->n1 == 4)
            p->q[3].s1[0] = -0.0; /* the identity's */
        memset(p->ring, 0, c->len * sizeof *p->ring);
        p->peak = p->s2 = p->c2 = p->s4 = p->c4 = p->full = p->max_ms = (v2d){ 0, 0 };
    }
#endif
    c->pos = 0;
    c->max_comb_ms = 0;
    c->n = 0;
}

#if COMFORT_PAIRS
/* The two doubles of q from byte offset off. */
static inline v2d v2d_load(const biquad *q, size_t off)
{
    v2d v;
    memcpy(&v, (const char *)q + off, sizeof v);
    return v;
}

_Static_assert(offsetof(biquad, b2) == offsetof(biquad, b1) + sizeof(double) &&
                   offsetof(biquad, a2) == offsetof(biquad, a1) + sizeof(double) &&
                   offsetof(biquad, s2) == offsetof(biquad, s1) + sizeof(double) &&
                   offsetof(biquad, mz) == offsetof(biquad, s2) + sizeof(double),
               "biquad_step2 loads pairs of adjacent fields");

/* One step of biquad q, cascade_step's body with the two state updates side
 * by side: (b1, b2) x - (a1, a2) y + (s2, -0), the same operations in the same
 * order (x + -0 is x for every x, NaN and -0 included). xx is (x, x); returns
 * (y, y), the next stage's input. */
static inline __attribute__((always_inline)) v2d biquad_step2(biquad *q, v2d xx)
{
    double y = q->b0 * xx[0] + q->s1;
    v2d yy = { y, y };
    v2d s = v2d_load(q, offsetof(biquad, b1)) * xx - v2d_load(q, offsetof(biquad, a1)) * yy +
            v2d_load(q, offsetof(biquad, s2));
    memcpy((char *)q + offsetof(biquad, s1), &s, sizeof s);
    return yy;
}
#else
/* One step of biquad q (cascade_step's body). */
static inline double biquad_step(biquad *q, double x)
{
    double y = q->b0 * x + q->s1;
    q->s1 = q->b1 * x - q->a1 * y + q->s2;
    q->s2 = q->b2 * x - q->a2 * y;
    return y;
}
#endif

/* cascade_step unrolled for the stage counts make_stages gives (1 to 4): n
 * stages, a constant where this is inlined, or n < 0 for f->n. */
static inline __attribute__((always_inline)) double cascade_step_n(cascade *f, double x, int n)
{
    biquad *q = f->q;
#if defined(__GNUC__) && defined(__SSE2__)
    /* each stage's (y, y) is the next one's (x, x) */
    v2d xx = { x, x };
#define STAGE(i) (xx = biquad_step2(&q[i], xx))
#define OUT xx[0]
#else
#define STAGE(i) (x = biquad_step(&q[i], x))
#define OUT x
#endif
    switch (n < 0 ? f->n : n) {
    case 4:
        STAGE(0), STAGE(1), STAGE(2), STAGE(3);
        return OUT;
    case 3:
        STAGE(0), STAGE(1), STAGE(2);
        return OUT;
    case 2:
        STAGE(0), STAGE(1);
        return OUT;
    case 1:
        STAGE(0);
        return OUT;
    default:
        return cascade_step(f, x);
    }
#undef STAGE
#undef OUT
}

/* How a sample moves the running window. */
enum { RING_PLAIN, RING_WRAP, RING_SHORT };

/* Pushes the sample x of one present axis; returns its running mean square.
 * ring is PLAIN (win > 0, no wrap-around), WRAP (win > 0, the ring wraps
 * around with this sample) or SHORT (win = 0); it and nst (the filter's
 * stage count, or -1 for any) are constants where this is inlined, so that
 * each case compiles to its own straight code. */
static inline __attribute__((always_inline)) double
axis_push(const bs_comfort *c, axis_state *s, double x, size_t pos, size_t next, int ring, int nst)
{
    double y = cascade_step_n(&s->filter, x, nst);
    double q = y * y;
    double ay = fabs(y);
    double peak = s->peak;
    /* the same test as ay > peak || isnan(ay), tried only when ay <= peak fails */
    if (!(ay <= peak) && (ay > peak || isnan(ay)))
        s->peak = ay;
    ksum2_add(&s->sums, q);
    double *r = s->ring;
    double full = s->full, fsample;
    if (ring == RING_SHORT) { /* the window is shorter than one sample */
        fsample = q;
    } else {
        fsample = r[next];
        full += q - fsample;
    }
    r[pos] = q;
    if (ring == RING_WRAP) { /* recompute the sum: no drift over long records */
        /* next is 0: the sum over i = 1 .. len - 1, in that order */
        double sum = 0;
        size_t len = c->len, i = 1;
        for (; i + 4 <= len; i += 4) {
            sum += r[i];
            sum += r[i + 1];
            sum += r[i + 2];
            sum += r[i + 3];
        }
        for (; i < len; i++)
            sum += r[i];
        full = sum;
    }
    s->full = full;
    double ms = (full + c->frac * fsample) * c->dt / COMFORT_TAU;
    if (ms < 0)
        ms = 0;
    double mx = s->max_ms;
    if (!(ms <= mx) && (ms > mx || isnan(ms)))
        s->max_ms = ms;
    return ms;
}

/* bs_comfort_push for one kind of ring step. nax < 0: any present axes with
 * any stage counts; otherwise the nax present axes have n0, n1, n2 stages. */
static inline __attribute__((always_inline)) void
push_ring(bs_comfort *c, const double *a, size_t next, int ring, int nax, int n0, int n1, int n2)
{
    size_t pos = c->pos;
    double comb = 0;
    axis_state *const *p = c->act;
    if (nax < 0) {
        for (axis_state *const *e = p + c->nact; p < e; p++)
            comb += axis_push(c, *p, a[(*p)->axis], pos, next, ring, -1);
    } else {
        if (nax > 0)
            comb += axis_push(c, p[0], a[p[0]->axis], pos, next, ring, n0);
        if (nax > 1)
            comb += axis_push(c, p[1], a[p[1]->axis], pos, next, ring, n1);
        if (nax > 2)
            comb += axis_push(c, p[2], a[p[2]->axis], pos, next, ring, n2);
    }
    /* one axis: comb is 0 + its ms, so max_comb_ms would be its max_ms (the
     * same tests on the same values; 0 + ms differs from ms only for ms = -0,
     * which neither keeps): bs_comfort_get takes that */
    if (nax != 1) {
        double mx = c->max_comb_ms;
        if (!(comb <= mx) && (comb > mx || isnan(comb)))
            c->max_comb_ms = comb;
    }
    c->pos = next;
    c->n++;
}

/* The ring holds, before this sample, the samples 1 .. win + 1 back from it:
 * ring[pos] is win + 1 back (it leaves the window), ring[next] is win back
 * (it leaves the part of weight 1 and becomes the fractional one). */
static size_t ring_next(const bs_comfort *c)
{
    return c->pos + 1 == c->len ? 0 : c->pos + 1;
}

/* Any axes, any window. */
static void push_any(bs_comfort *c, const double *a)
{
    size_t next = ring_next(c);
    if (c->win == 0)
        push_ring(c, a, next, RING_SHORT, -1, 0, 0, 0);
    else if (next == 0)
        push_ring(c, a, next, RING_WRAP, -1, 0, 0, 0);
    else
        push_ring(c, a, next, RING_PLAIN, -1, 0, 0, 0);
}

/* The usual filters (at rates above 200 Hz: Wd 3 stages, Wk 4, band 2) with
 * win > 0, straight; the ring's wrap-around goes to push_any. Not for three
 * axes: GCC then adds the axes' mean squares with other operands first, which
 * gives the other NaN's sign when two of them are NaN. With SSE2 the two-axis
 * ones give way to push_pair_3_3 and push_pair_3_4 (choose_push). */
#define PUSH_FIXED(name, nax, n0, n1, n2)                                                        \
    static void name(bs_comfort *c, const double *a)                                             \
    {                                                                                            \
        size_t next = c->pos + 1; /* ring_next, tested once */                                   \
        if (next == c->len)                                                                      \
            push_any(c, a);                                                                      \
        else                                                                                     \
            push_ring(c, a, next, RING_PLAIN, nax, n0, n1, n2);                                  \
    }
PUSH_FIXED(push_2, 1, 2, 0, 0)
PUSH_FIXED(push_3, 1, 3, 0, 0)
PUSH_FIXED(push_4, 1, 4, 0, 0)
PUSH_FIXED(push_3_3, 2, 3, 3, 0)
PUSH_FIXED(push_3_4, 2, 3, 4, 0)
#undef PUSH_FIXED

#if COMFORT_PAIRS
/* a + b and a - b on both lanes with a as the first operand of ADDPD/SUBPD,
 * whose result is the first operand's NaN when both are NaN: the order the
 * scalar code of push_3_4 compiled to, which decides a NaN result's sign and
 * payload (GCC may swap the operands of a + b written in C). */
static inline __attribute__((always_inline)) v2d add_first(v2d a, v2d b)
{
    __asm__("addpd %1, %0" : "+x"(a) : "xm"(b));
    return a;
}

static inline __attribute__((always_inline)) v2d sub_first(v2d a, v2d b)
{
    __asm__("subpd %1, %0" : "+x"(a) : "xm"(b));
    return a;
}

/* ksum2_add's step on the pairs (s, c) with the terms x, each lane as the
 * scalar code ran: t = x + s, c = ((big - t) + small) + c. */
static inline __attribute__((always_inline)) void ksum_pair(v2d *s, v2d *c, v2d x)
{
    v2d t = add_first(x, *s);
    v2d big = (v2d)_mm_max_pd((__m128d)x, (__m128d)*s);
    /* MINPD (s, x) rather than (x, s): the same value when neither is NaN (x
     * = s: both +0 or the same number, as no term or sum is -0); with a NaN,
     * t and big - t are NaN, and the sum keeps big - t's NaN, not small's */
    v2d small = (v2d)_mm_min_pd((__m128d)*s, (__m128d)x);
    *c = add_first(add_first(sub_first(big, t), small), *c);
    *s = t;
}

/* One step of the paired stage q on the inputs x (cascade_step's body on
 * both lanes); returns the outputs. */
static inline __attribute__((always_inline)) v2d biquad2_step(biquad2 *q, v2d x)
{
    v2d y = add_first(q->b0 * x, q->s1);
    q->s1 = add_first(sub_first(q->b1 * x, q->a1 * y), q->s2);
    q->s2 = sub_first(q->b2 * x, q->a2 * y);
    return y;
}

/* push_ring and axis_push for the two paired axes (c->paired): lane k of
 * every pair does axis_push's operations for act[k], in the order they ran
 * in. n1 is the second axis' stage count (3 or 4); wrap: the ring wraps
 * around with this sample (RING_WRAP; otherwise RING_PLAIN). */
static inline __attribute__((always_inline)) void
push_pair(bs_comfort *c, const double *a, size_t next, int wrap, int n1)
{
    pair_state *p = &c->pr;
    size_t pos = c->pos;
    v2d y = { a[p->axis[0]], a[p->axis[1]] };
    for (int i = 0; i < 3; i++)
        y = biquad2_step(&p->q[i], y);
    if (n1 == 4) { /* lane 0: the identity, its s1 back to -0 */
        static const union { uint64_t u[2]; v2d v; } keep1 = { { 0, ~(uint64_t)0 } };
        static const v2d mz0 = { -0.0, 0 };
        y = biquad2_step(&p->q[3], y);
        __m128d s1 = _mm_and_pd((__m128d)p->q[3].s1, (__m128d)keep1.v);
        p->q[3].s1 = (v2d)_mm_or_pd(s1, (__m128d)mz0);
    }
    v2d q = y * y;
    static const union {
        uint64_t u[2];
        v2d v;
    } absmask = { { ~(uint64_t)0 >> 1, ~(uint64_t)0 >> 1 } };
    v2d ay = y; /* fabs (ANDPD with the constant in memory, not built from a scalar) */
    __asm__("andpd %1, %0" : "+x"(ay) : "m"(absmask.v));
    /* axis_push's test: the peak becomes ay if ay > peak or ay is NaN. MAXPD
     * (peak > ay ? peak : ay) does that, and keeps a NaN peak only if ay is
     * NaN: that is always so, since a NaN output leaves the last stage's
     * state NaN, and with it every later output. */
    p->peak = (v2d)_mm_max_pd((__m128d)p->peak, (__m128d)ay);
    ksum_pair(&p->s2, &p->c2, q);
    ksum_pair(&p->s4, &p->c4, q * q);
    v2d *r = p->ring;
    v2d fsample = r[next];
    v2d full = add_first(sub_first(q, fsample), p->full); /* full += q - fsample, so compiled */
    r[pos] = q;
    if (wrap) { /* next is 0: the sum over i = 1 .. len - 1, in that order */
        v2d sum = { 0, 0 };
        size_t len = c->len, i = 1;
        for (; i + 4 <= len; i += 4) {
            sum = add_first(sum, r[i]);
            sum = add_first(sum, r[i + 1]);
            sum = add_first(sum, r[i + 2]);
            sum = add_first(sum, r[i + 3]);
        }
        for (; i < len; i++)
            sum = add_first(sum, r[i]);
        full = sum;
    }
    p->full = full;
    v2d ms = add_first(full, p->frac * fsample) * p->dt / COMFORT_TAU;
    /* if (ms < 0) ms = 0: MAXPD (0, ms) is 0 > ms ? 0 : ms, which keeps a NaN and -0 */
    ms = (v2d)_mm_max_pd(_mm_setzero_pd(), (__m128d)ms);
    double ms0 = ms[0], ms1 = ms[1];
    if (!(ms0 <= p->max_ms[0]) && (ms0 > p->max_ms[0] || isnan(ms0)))
        p->max_ms[0] = ms0;
    if (!(ms1 <= p->max_ms[1]) && (ms1 > p->max_ms[1] || isnan(ms1)))
        p->max_ms[1] = ms1;
    /* push_ring's comb = (0 + ms0) + ms1 as ms0 + ms1, keeping ms0's NaN as
     * ADDSD there did: they differ only in the sign of a zero sum, which
     * never passes the test below (max_comb_ms is +0, positive or NaN) */
    double cm = ms0, cmx = c->max_comb_ms;
    __asm__("addsd %1, %0" : "+x"(cm) : "x"(ms1));
    if (!(cm <= cmx) && (cm > cmx || isnan(cm)))
        c->max_comb_ms = cm;
    c->pos = next;
    c->n++;
}

/* (ring_next, tested once) */
#define PUSH_PAIR(name, n1)                                                                      \
    static void name(bs_comfort *c, const double *a)                                             \
    {                                                                                            \
        size_t next = c->pos + 1;                                                                \
        if (next == c->len)                                                                      \
            push_pair(c, a, 0, 1, n1);                                                           \
        else                                                                                     \
            push_pair(c, a, next, 0, n1);                                                        \
    }
PUSH_PAIR(push_pair_3_3, 3)
PUSH_PAIR(push_pair_3_4, 4)
#undef PUSH_PAIR
#endif

/* The push function for c's axes and window. */
static push_fn choose_push(const bs_comfort *c)
{
    static const struct {
        int nax, n[BS_COMFORT_AXES];
        push_fn fn;
    } fixed[] = {
        { 1, { 2, 0, 0 }, push_2 },    { 1, { 3, 0, 0 }, push_3 },
        { 1, { 4, 0, 0 }, push_4 },    { 2, { 3, 3, 0 }, push_3_3 },
        { 2, { 3, 4, 0 }, push_3_4 },
    };
#if COMFORT_PAIRS
    if (c->paired)
        return c->pr.n1 == 4 ? push_pair_3_4 : push_pair_3_3;
#endif
    if (c->win == 0)
        return push_any;
    for (size_t i = 0; i < sizeof fixed / sizeof fixed[0]; i++) {
        int match = fixed[i].nax == c->nact;
        for (int k = 0; match && k < c->nact; k++)
            match = fixed[i].n[k] == c->act[k]->filter.n;
        if (match)
            return fixed[i].fn;
    }
    return push_any;
}

void bs_comfort_push(bs_comfort *c, const double a[BS_COMFORT_AXES])
{
    c->push(c, a);
}

void bs_comfort_get(const bs_comfort *c, bs_comfort_result *res)
{
    memset(res, 0, sizeof *res);
    double c2 = 0, c4 = 0;
    for (int j = 0; j < BS_COMFORT_AXES; j++) {
        res->present[j] = c->present[j];
        res->weighting[j] = c->weighting[j];
        if (!c->present[j] || c->n == 0)
            continue;
        const axis_state *s = &c->ax[j];
        bs_comfort_metrics *m = &res->axis[j];
        double s2 = s->sums.s[0] + s->sums.c[0], s4 = s->sums.s[1] + s->sums.c[1];
        double peak = s->peak, max_ms = s->max_ms;
#if COMFORT_PAIRS
        if (c->paired) {
            int k = s == c->act[1];
            const pair_state *p = &c->pr;
            s2 = p->s2[k] + p->c2[k];
            s4 = p->s4[k] + p->c4[k];
            peak = p->peak[k];
            max_ms = p->max_ms[k];
        }
#endif
        m->peak = peak;
        m->rms = sqrt(s2 / (double)c->n);
        m->mtvv = sqrt(max_ms);
        if (!(m->mtvv >= m->rms) && !isnan(m->mtvv)) {
            m->mtvv = m->rms;
            res->mtvv_is_rms = 1;
        }
        m->vdv = pow(s4 * c->dt, 0.25);
        m->crest = m->rms > 0 ? m->peak / m->rms : 0;
        c2 += m->rms * m->rms;
        c4 += s4 * c->dt;
    }
    res->combined_rms = sqrt(c2);
    res->combined_mtvv = sqrt(c->nact == 1 ? c->act[0]->max_ms : c->max_comb_ms);
    if (!(res->combined_mtvv >= res->combined_rms) && !isnan(res->combined_mtvv)) {
        res->combined_mtvv = res->combined_rms;
        res->mtvv_is_rms = 1;
    }
    res->combined_vdv = pow(c4, 0.25);
    res->samples = c->n;
    res->duration = (double)c->n * c->dt;
    /* within rounding of 1 s counts as a full window */
    res->short_record = c->n > 0 && res->duration < COMFORT_TAU * (1 - 1e-9);
    res->comfort_value = res->combined_mtvv;
    res->comfort = bs_comfort_classify(res->comfort_value);
}

bs_status bs_comfort_analyze(double rate, const double *ax, const double *ay, const double *az,
                             size_t n, bs_comfort_result *res, bs_error *err)
{
    const double *in[BS_COMFORT_AXES] = { ax, ay, az };
    int present[BS_COMFORT_AXES] = { ax != NULL, ay != NULL, az != NULL };
    if (!res)
        return bs_error_set(err, BS_EINVAL, "comfort: the result is NULL");
    if (!ax && !ay && !az)
        return bs_error_set(err, BS_EINVAL,
                            "comfort: no axis present (give at least one of x, y, z)");
    if (n == 0)
        return bs_error_set(err, BS_EINVAL, "comfort: the record is empty (no samples)");
    bs_error local;
    bs_error_clear(&local);
    bs_comfort *c = bs_comfort_create(rate, present, DEFAULT_WEIGHTING, &local);
    if (!c) {
        if (err)
            *err = local;
        return local.status;
    }
    for (int j = 0; j < BS_COMFORT_AXES; j++)
        if (in[j])
            for (size_t i = 0; i < n; i++)
                if (!isfinite(in[j][i])) {
                    bs_comfort_free(c);
                    return bs_error_set(err, BS_EINVAL,
                                        "comfort: axis %c, sample %zu (t = %g s): %g is not a "
                                        "finite acceleration",
                                        AXIS_NAME[j], i, (double)i / rate, in[j][i]);
                }
    for (size_t i = 0; i < n; i++) {
        double a[BS_COMFORT_AXES];
        for (int j = 0; j < BS_COMFORT_AXES; j++)
            a[j] = in[j] ? in[j][i] : 0;
        bs_comfort_push(c, a);
    }
    bs_comfort_get(c, res);
    bs_comfort_free(c);
    return BS_OK;
}
