/* The Dynamic Response Index (dri.h, docs/dri.md).
 *
 * State x = (delta, delta'), x' = A x + B u with A = [0 1; -w^2 -2 zeta w],
 * B = (0, 1), u = a_z. Over one sample step h the input is the straight line
 * u(s) = u_k + s (u_{k+1} - u_k) / h. The augmented system z = (x, u, u')
 * with u'' = 0 is z' = M z, M = [A B 0; 0 0 1; 0 0 0], so that
 *
 *   x_{k+1} = Phi x_k + G0 u_k + G1 (u_{k+1} - u_k) / h
 *
 * with Phi, G0 and G1 the blocks of exp(M h): the exact solution for the
 * piecewise-linear input, whatever h. exp(M h) is computed once at create
 * (GSL's scaling and squaring, gsl_linalg_exponential_ss); G1 is stored
 * divided by h.
 *
 * The peak between two samples: the cubic Hermite interpolant of delta from
 * delta and delta' at both ends, whose stationary points in the step are
 * checked (error O(h^4), against O(h^2) for the largest sample). */
#include "bumpsim/dri.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_poly.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

bs_dri_def bs_dri_def_default(void)
{
    bs_dri_def d;
    d.omega_n = 52.9; /* rad/s, Stech & Payne (1969) */
    d.zeta = 0.224;
    d.gravity = 9.80665; /* standard gravity */
    return d;
}

bs_status bs_dri_def_validate(const bs_dri_def *def, bs_error *err)
{
    if (!def)
        return bs_error_set(err, BS_EINVAL, "DRI: the parameters are NULL");
    if (!(def->omega_n > 0) || !isfinite(def->omega_n))
        return bs_error_set(err, BS_EINVAL,
                            "DRI: omega_n = %g rad/s: must be a finite number > 0", def->omega_n);
    if (!(def->zeta >= 0) || !isfinite(def->zeta))
        return bs_error_set(err, BS_EINVAL, "DRI: zeta = %g: must be a finite number >= 0",
                            def->zeta);
    if (!(def->gravity > 0) || !isfinite(def->gravity))
        return bs_error_set(err, BS_EINVAL,
                            "DRI: gravity = %g m/s^2: must be a finite number > 0", def->gravity);
    return BS_OK;
}

struct bs_dri {
    bs_dri_def def;
    double rate, h;
    double phi[2][2]; /* state transition over one step */
    double g0[2];     /* response to the step's starting input */
    double g1[2];     /* response to the input's change over the step (already / h) */
    /* the record */
    double x[2];      /* delta (m), delta' (m/s) */
    double u;         /* the last sample */
    size_t n;
    double max_c, t_c; /* largest delta and when */
    double max_e, t_e; /* largest -delta and when */
};

bs_dri *bs_dri_create(const bs_dri_def *def, double rate_hz, bs_error *err)
{
    bs_dri_def d = def ? *def : bs_dri_def_default();
    if (bs_dri_def_validate(&d, err) != BS_OK)
        return NULL;
    if (!(rate_hz > 0) || !isfinite(rate_hz)) {
        bs_error_set(err, BS_EINVAL, "DRI: sample rate %g Hz: must be a finite number > 0",
                     rate_hz);
        return NULL;
    }
    if (!(rate_hz > d.omega_n / M_PI)) {
        bs_error_set(err, BS_EINVAL,
                     "DRI: sample rate %g Hz is too low for the spine model: its natural "
                     "frequency %g Hz must be below the Nyquist frequency (rate > %g Hz)",
                     rate_hz, d.omega_n / (2 * M_PI), d.omega_n / M_PI);
        return NULL;
    }
    bs_dri *p = calloc(1, sizeof *p);
    if (!p) {
        bs_error_set(err, BS_ENOMEM, "DRI: out of memory");
        return NULL;
    }
    p->def = d;
    p->rate = rate_hz;
    p->h = 1.0 / rate_hz;

    bs_gsl_quiet();
    gsl_matrix *m = gsl_matrix_calloc(4, 4), *em = gsl_matrix_alloc(4, 4);
    int gst = GSL_ENOMEM;
    if (m && em) {
        const double w = d.omega_n, h = p->h;
        gsl_matrix_set(m, 0, 1, h);
        gsl_matrix_set(m, 1, 0, -w * w * h);
        gsl_matrix_set(m, 1, 1, -2 * d.zeta * w * h);
        gsl_matrix_set(m, 1, 2, h);
        gsl_matrix_set(m, 2, 3, h);
        gst = gsl_linalg_exponential_ss(m, em, GSL_PREC_DOUBLE);
    }
    if (gst == GSL_SUCCESS) {
        for (int i = 0; i < 2; i++) {
            for (int j = 0; j < 2; j++)
                p->phi[i][j] = gsl_matrix_get(em, (size_t)i, (size_t)j);
            p->g0[i] = gsl_matrix_get(em, (size_t)i, 2);
            /* the augmented input's slope is (u_{k+1} - u_k) / h */
            p->g1[i] = gsl_matrix_get(em, (size_t)i, 3) / p->h;
        }
    }
    gsl_matrix_free(m);
    gsl_matrix_free(em);
    if (gst != GSL_SUCCESS) {
        free(p);
        if (gst == GSL_ENOMEM)
            bs_error_set(err, BS_ENOMEM, "DRI: out of memory");
        else
            bs_error_set(err, BS_ENUMERIC, "DRI: matrix exponential failed: %s",
                         gsl_strerror(gst));
        return NULL;
    }
    bs_dri_reset(p);
    return p;
}

void bs_dri_free(bs_dri *d)
{
    free(d);
}

void bs_dri_reset(bs_dri *d)
{
    if (!d)
        return;
    d->x[0] = d->x[1] = 0;
    d->u = 0;
    d->n = 0;
    d->max_c = d->max_e = 0;
    d->t_c = d->t_e = 0;
}

/* The time of the point s in [0, 1] of the step that starts at sample k:
 * t0 + s h with t0 = k h. */
static double step_time(const bs_dri *d, size_t k, double s)
{
    const double h = d->h, t0 = (double)k * h;
    return t0 + s * h;
}

/* Keeps the extremes of delta at the point s of the step from sample k. The
 * time is worked out only when an extreme moves. Each test is tried only when
 * its first comparison fails the other way (the same outcome, fewer
 * instructions in the usual case). */
static inline void note(bs_dri *d, double delta, size_t k, double s)
{
    if (!(delta <= d->max_c) && (delta > d->max_c || (isnan(delta) && !isnan(d->max_c)))) {
        d->max_c = delta;
        d->t_c = step_time(d, k, s);
    }
    if (!(-delta <= d->max_e) && (-delta > d->max_e || (isnan(delta) && !isnan(d->max_e)))) {
        d->max_e = -delta;
        d->t_e = step_time(d, k, s);
    }
}

/* 1 if gsl_poly_solve_quadratic(qa, qb, qc) certainly finds no root in (0, 1),
 * so that calling it can be skipped (the roots are in the step only about
 * once a hundred steps): |qc| > 16 (|qa| + |qb|), 1e-150 <= |qc| <= 1e150 and
 * qa = 0 or |qa| + |qb| >= 1e-150. Then every exact root has |s| > 2, and so
 * have the roots GSL computes (poly/solve_quadratic.c), since qb^2 or 4 qa qc
 * (the larger of them, that sets disc) does not underflow and each operation
 * errs by a relative 2^-53 at most: the linear root -qc / qb is above 16 in
 * magnitude and +-sqrt(-qc / qa) (qb = 0) above 4; otherwise
 * temp = -(qb + sgn(qb) sqrt(disc)) / 2 has no cancellation and
 * |temp| <= (|qb| + sqrt(|qa qc|)) (1 + 3 eps) < 0.32 |qc|, so |qc / temp| > 3,
 * while |temp| >= 4 |qa| (from sqrt(disc) >= 2 sqrt(|qa qc|) when qa qc < 0,
 * from disc >= 0 needing qb^2 >= 4 qa qc (1 - 3 eps) otherwise), so
 * |temp / qa| >= 4; disc = 0 gives |qb / (2 qa)| >= 4 the same way. NaN and
 * infinities fail the test. A 30-million-case random check (scales 1e-300 to
 * 1e300, near-double roots, tiny qa and qb) found no skipped call that would
 * have returned a root in (0, 1). */
static int no_root_in_step(double qa, double qb, double qc)
{
    const double lo = 1e-150, hi = 1e150;
    double fa = fabs(qa), fb = fabs(qb), fc = fabs(qc), fab = fa + fb;
    return fc > 16 * fab && fc >= lo && fc <= hi && (fa == 0 || fab >= lo);
}

void bs_dri_push(bs_dri *d, double a_z)
{
    if (d->n == 0) { /* at rest at the first sample */
        d->u = a_z;
        d->n = 1;
        if (isnan(a_z))
            note(d, NAN, 0, 0);
        return;
    }
    const double h = d->h;
    const size_t k = d->n - 1; /* the step starts at sample k, t0 = k h */
    const double x0 = d->x[0], v0 = d->x[1];
    const double du = a_z - d->u;
    double x1 = d->phi[0][0] * x0 + d->phi[0][1] * v0 + d->g0[0] * d->u + d->g1[0] * du;
    double v1 = d->phi[1][0] * x0 + d->phi[1][1] * v0 + d->g0[1] * d->u + d->g1[1] * du;
    /* Hermite cubic p(s) = a s^3 + b s^2 + c s + x0 on s in [0, 1]; its
     * stationary points inside the step */
    double a = 2 * (x0 - x1) + h * (v0 + v1);
    double b = 3 * (x1 - x0) - h * (2 * v0 + v1);
    double c = h * v0;
    if (!no_root_in_step(3 * a, 2 * b, c)) {
        double r[2];
        int nr = gsl_poly_solve_quadratic(3 * a, 2 * b, c, &r[0], &r[1]);
        for (int i = 0; i < nr; i++)
            if (r[i] > 0 && r[i] < 1) {
                double s = r[i];
                note(d, ((a * s + b) * s + c) * s + x0, k, s);
            }
    }
    /* t0 + h, as t0 + s h with s = 1 */
    note(d, x1, k, 1);
    d->x[0] = x1;
    d->x[1] = v1;
    d->u = a_z;
    d->n++;
}

void bs_dri_get(const bs_dri *d, bs_dri_result *res)
{
    memset(res, 0, sizeof *res);
    const double k = d->def.omega_n * d->def.omega_n / d->def.gravity;
    res->max_compression_m = d->max_c;
    res->t_peak_s = d->t_c;
    res->dri = k * d->max_c;
    res->max_extension_m = d->max_e;
    res->t_extension_s = d->t_e;
    res->dri_extension = k * d->max_e;
    res->samples = d->n;
    res->duration_s = d->n > 0 ? (double)(d->n - 1) * d->h : 0;
}

double bs_dri_compression(const bs_dri *d)
{
    return d ? d->x[0] : 0;
}

bs_status bs_dri_analyze(const bs_dri_def *def, double rate_hz, const double *az, size_t n,
                         bs_dri_result *res, bs_error *err)
{
    if (!res)
        return bs_error_set(err, BS_EINVAL, "DRI: the result is NULL");
    if (n == 0)
        return bs_error_set(err, BS_EINVAL, "DRI: the record is empty (no samples)");
    if (!az)
        return bs_error_set(err, BS_EINVAL, "DRI: the acceleration record is NULL");
    bs_error local;
    bs_error_clear(&local);
    bs_dri *d = bs_dri_create(def, rate_hz, &local);
    if (!d) {
        if (err)
            *err = local;
        return local.status;
    }
    for (size_t i = 0; i < n; i++)
        if (!isfinite(az[i])) {
            bs_dri_free(d);
            return bs_error_set(err, BS_EINVAL,
                                "DRI: sample %zu (t = %g s): %g is not a finite acceleration", i,
                                (double)i / rate_hz, az[i]);
        }
    for (size_t i = 0; i < n; i++)
        bs_dri_push(d, az[i]);
    bs_dri_get(d, res);
    bs_dri_free(d);
    return BS_OK;
}
