/* Time integration, output sampling and event logs of a crossing. */
#include "integrator.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

struct bs_integrator {
    bs_run_def run;
    size_t n;
    bs_ode_fn fn;
    void *user;
    gsl_odeiv2_system sys;
    gsl_odeiv2_step *step;
    unsigned ord;   /* the stepper's order, as GSL's control uses it */
    double h;       /* s, the adaptive step size carried from step to step */
    long rk4_steps;
    long tries;     /* adaptive: steps tried (the rejected ones included) */
    long failed;    /* adaptive: steps rejected */
    long used;      /* steps counted against run.max_steps */
    double *k2, *k3, *k4, *yt;
    double *y0, *yerr; /* adaptive: the state before a try, its error estimate */
};

static int rhs(double t, const double y[], double f[], void *params)
{
    (void)t;
    bs_integrator *it = params;
    return it->fn(it->user, y, f);
}

bs_integrator *bs_integrator_create(const bs_run_def *run, size_t n, bs_ode_fn fn, void *user)
{
    bs_integrator *it = calloc(1, sizeof *it);
    if (!it)
        return NULL;
    it->run = *run;
    it->n = n;
    it->fn = fn;
    it->user = user;
    const gsl_odeiv2_step_type *T = gsl_odeiv2_step_rkck;
    switch (run->method) {
    case BS_METHOD_RKF45: T = gsl_odeiv2_step_rkf45; break;
    case BS_METHOD_RKCK: T = gsl_odeiv2_step_rkck; break;
    case BS_METHOD_RK8PD: T = gsl_odeiv2_step_rk8pd; break;
    case BS_METHOD_RK4: T = gsl_odeiv2_step_rk4; break;
    }
    it->sys.function = rhs;
    it->sys.jacobian = NULL;
    it->sys.dimension = n;
    it->sys.params = it;
    it->step = gsl_odeiv2_step_alloc(T, n);
    it->k2 = malloc(6 * n * sizeof *it->k2);
    if (!it->step || !it->k2) {
        bs_integrator_free(it);
        return NULL;
    }
    it->ord = gsl_odeiv2_step_order(it->step);
    it->k3 = it->k2 + n;
    it->k4 = it->k3 + n;
    it->yt = it->k4 + n;
    it->y0 = it->yt + n;
    it->yerr = it->y0 + n;
    return it;
}

void bs_integrator_free(bs_integrator *it)
{
    if (!it)
        return;
    if (it->step)
        gsl_odeiv2_step_free(it->step);
    free(it->k2);
    free(it);
}

void bs_integrator_reset(bs_integrator *it)
{
    it->h = it->run.method == BS_METHOD_RK4 ? it->run.step : it->run.max_step * 0.25;
    it->rk4_steps = 0;
    it->used = 0;
    it->tries = 0;
    it->failed = 0;
    gsl_odeiv2_step_reset(it->step);
}

/* One classical RK4 step of length h from (y, f0 = f(y)); y is replaced by
 * the new state and f1 receives f there (the next step's first stage).
 * Written here rather than taken from GSL because GSL's rk4 stepper always
 * estimates its error by step doubling: it returns the result of two half
 * steps at 11 evaluations, so its step would not be run.step. */
static int rk4_step(bs_integrator *it, double h, double y[], const double f0[], double f1[])
{
    size_t n = it->n;
    double *k2 = it->k2, *k3 = it->k3, *k4 = it->k4, *yt = it->yt;
    for (size_t k = 0; k < n; k++)
        yt[k] = y[k] + 0.5 * h * f0[k];
    if (it->fn(it->user, yt, k2) != GSL_SUCCESS)
        return GSL_EBADFUNC;
    for (size_t k = 0; k < n; k++)
        yt[k] = y[k] + 0.5 * h * k2[k];
    if (it->fn(it->user, yt, k3) != GSL_SUCCESS)
        return GSL_EBADFUNC;
    for (size_t k = 0; k < n; k++)
        yt[k] = y[k] + h * k3[k];
    if (it->fn(it->user, yt, k4) != GSL_SUCCESS)
        return GSL_EBADFUNC;
    for (size_t k = 0; k < n; k++)
        y[k] += h / 6.0 * (f0[k] + 2.0 * k2[k] + 2.0 * k3[k] + k4[k]);
    return it->fn(it->user, y, f1);
}

/* The largest ratio of a try's error estimate to its error level, as GSL's
 * y control (gsl_odeiv2_control_y_new) measures it: D0 = abs_tol + rel_tol |y|. */
static double error_ratio(const bs_integrator *it, const double y[], const double yerr[])
{
    const double ea = it->run.abs_tol, er = it->run.rel_tol;
    double rmax = DBL_MIN;
    for (size_t i = 0; i < it->n; i++) {
        double r = fabs(yerr[i]) / fabs(er * fabs(y[i]) + ea);
        rmax = r > rmax ? r : rmax;
    }
    return rmax;
}

/* The try is undone (y back to the state before it) to be retried with
 * the step h_new, if that is smaller than *h0 and moves t_ref by at least
 * an ulp, as gsl_odeiv2_evolve_apply checks; returns 0 otherwise. *h0
 * becomes h_new either way. */
static int retry(bs_integrator *it, double *h0, double h_new, double t_ref, double y[])
{
    int ok = fabs(h_new) < fabs(*h0) && t_ref + h_new != t_ref;
    *h0 = h_new;
    if (!ok)
        return 0;
    memcpy(y, it->y0, it->n * sizeof y[0]);
    it->failed++;
    return 1;
}

/* One adaptive step from (*t, y, f = f(y)) toward t1: GSL's stepper, tried
 * and retried as gsl_odeiv2_evolve_apply does with GSL's standard step-size
 * control (accept at error ratio <= 1.1; shrink by 0.9 r^(-1/q), at most 5x;
 * grow by 0.9 r^(-1/(q+1)), at most 5x, below ratio 0.5), except that f is
 * evaluated at the end of an accepted try only: a rejected try costs the
 * stepper's stages and no more. */
static int adaptive_step(bs_integrator *it, double *t, double t1, double y[], double f[])
{
    const size_t n = it->n;
    const double t0 = *t, dt = t1 - t0;
    double h0 = it->h;
    memcpy(it->y0, y, n * sizeof y[0]);
    for (;;) {
        int final_step = h0 > dt;
        if (final_step)
            h0 = dt;
        int st = gsl_odeiv2_step_apply(it->step, t0, h0, y, it->yerr,
                                       it->step->type->can_use_dydt_in ? f : NULL, NULL, &it->sys);
        if (st == GSL_EFAULT || st == GSL_EBADFUNC)
            return st;
        if (st != GSL_SUCCESS) { /* the stepper could not take it: halve */
            if (retry(it, &h0, 0.5 * h0, t0, y))
                continue;
            it->h = h0;
            return st;
        }
        it->tries++;
        double t_new = final_step ? t1 : t0 + h0;
        double rmax = error_ratio(it, y, it->yerr);
        if (rmax > 1.1) {
            double r = 0.9 / pow(rmax, 1.0 / it->ord);
            if (r < 0.2)
                r = 0.2;
            if (retry(it, &h0, r * h0, t_new, y))
                continue;
            it->h = h0;
            return GSL_FAILURE;
        }
        /* accepted: f (the try's first stage) is not needed again */
        st = it->fn(it->user, y, f);
        if (st != GSL_SUCCESS) {
            memcpy(y, it->y0, n * sizeof y[0]);
            return st;
        }
        *t = t_new;
        if (final_step) /* the step to t1: its size is not carried on (as GSL) */
            return GSL_SUCCESS;
        if (rmax < 0.5) {
            double r = 0.9 / pow(rmax, 1.0 / (it->ord + 1.0));
            if (r > 5.0)
                r = 5.0;
            if (r < 1.0)
                r = 1.0;
            h0 *= r;
        }
        it->h = h0;
        return GSL_SUCCESS;
    }
}

int bs_integrator_step(bs_integrator *it, double *t, double t_end, double y[], double f[])
{
    if (it->run.method == BS_METHOD_RK4) {
        double t0 = *t, hs = it->run.step;
        if (t0 + hs > t_end)
            hs = t_end - t0;
        int gs = rk4_step(it, hs, y, f, f);
        if (gs == GSL_SUCCESS)
            *t = t0 + hs;
        it->rk4_steps++;
        return gs;
    }
    double t1 = *t + it->run.max_step;
    if (t1 > t_end)
        t1 = t_end;
    return adaptive_step(it, t, t1, y, f);
}

void bs_integrator_stats(const bs_integrator *it, long *steps, long *failed)
{
    if (it->run.method == BS_METHOD_RK4) {
        *steps = it->rk4_steps;
        *failed = 0;
    } else {
        *steps = it->tries;
        *failed = it->failed;
    }
}

/* bs_sample_hermite's any-size path: the interpolant's weights worked out
 * at each sample. */
int bs_sample_hermite_any(size_t n, size_t d0, double dt, long *next, double t0,
                          const double *restrict y0, const double *restrict f0, double t1,
                          const double *restrict y1, const double *restrict f1,
                          double *restrict y, double *restrict yd, bs_sample_fn fn, void *user)
{
    double h = t1 - t0;
    double ts = *next * dt;
    for (;;) {
        if (ts > t1 * (1 + 1e-15))
            break;
        if (ts < t0) { /* cannot happen: grid times are visited in order */
            (*next)++;
            ts = *next * dt;
            continue;
        }
        double th = h > 0 ? (ts - t0) / h : 1.0;
        double th2 = th * th, th3 = th2 * th;
        double h00 = 2 * th3 - 3 * th2 + 1, h10 = (th3 - 2 * th2 + th) * h;
        double h01 = -2 * th3 + 3 * th2, h11 = (th3 - th2) * h;
        /* d/dt: (6 th^2 - 6 th) (y1 - y0) / h + (3 th^2 - 4 th + 1) f0 + (3 th^2 - 2 th) f1 */
        double g = h > 0 ? 6 * (th - th2) / h : 0.0, g0 = 3 * th2 - 4 * th + 1, g1 = 3 * th2 - 2 * th;
        for (size_t k = 0; k < n; k++)
            y[k] = h00 * y0[k] + h10 * f0[k] + h01 * y1[k] + h11 * f1[k];
        for (size_t k = d0; k < n; k++)
            yd[k] = g * (y1[k] - y0[k]) + g0 * f0[k] + g1 * f1[k];
        if (!fn(user, ts, y, yd)) /* fn moves *next on */
            return 0;
        ts = *next * dt;
    }
    return 1;
}

void bs_sample_step_start(bs_sample_step *st, double t, const bs_tire_result *tr)
{
    memset(st, 0, sizeof *st);
    st->t1 = t;
    st->b = *tr;
}

/* The tyre's window on one level stretch (flat == 1: not the level ground
 * next to a bump, flat == 2, where the wheel may still ring from it), in
 * contact, clear of the rim, loaded. */
static int firm(const bs_tire_result *tr, double fz_min)
{
    return tr->flat == 1 && tr->contact_nodes > 0 && !tr->rim_contact && tr->fz > fz_min;
}

void bs_sample_step_next(bs_sample_step *st, int allow, double fz_min, double z0, double t1,
                         double z1, const bs_tire_result *b)
{
    /* three firm ends in a row: the step before's start, this step's ends */
    int before = st->t0 < st->t1 && firm(&st->a, fz_min) && firm(&st->b, fz_min);
    st->t_before = st->t0;
    st->fz_before = st->a.fz;
    st->a = st->b;
    st->b = *b;
    st->t0 = st->t1;
    st->t1 = t1;
    st->z0 = z0;
    st->z1 = z1;
    st->interpolate = allow && before && t1 > st->t0 && firm(b, fz_min);
    st->inv_h = st->interpolate ? 1.0 / (t1 - st->t0) : 0.0;
}

void bs_sample_step_check(bs_sample_step *st, double kt, double z_mid, double fz_mid, double tol)
{
    /* the parabola through (t_before, fz_before), (t0, a.fz), (t1, b.fz) in
     * th = (t - t0) / h: a.fz + (rise - c2) th + c2 th^2, with the step's rise,
     * the step before's slope (in units of h; q = its length over h) and
     * c2 from the two */
    double h = st->t1 - st->t0, q = (st->t0 - st->t_before) / h;
    double rise = st->b.fz - st->a.fz, slope_before = (st->a.fz - st->fz_before) / q;
    double c2 = (rise - slope_before) / (1.0 + q);
    double mid = st->a.fz + 0.5 * (rise - c2) + 0.25 * c2;
    mid -= kt * (z_mid - 0.5 * (st->z0 + st->z1));
    if (!(fabs(fz_mid - mid) <= tol))
        st->interpolate = 0;
}

void bs_event_begin(const bs_event_log *log, bs_event_tracker *tk, bs_event_kind k, int site,
                    double t, double x)
{
    tk->on = 1;
    tk->t0 = t;
    tk->idx = -1;
    if (*log->nevents < log->max) {
        bs_event *e = &log->events[*log->nevents];
        memset(e, 0, sizeof *e);
        e->kind = k;
        e->site = site;
        e->t = t;
        e->x = x;
        tk->idx = (*log->nevents)++;
    } else {
        (*log->dropped)++;
    }
}

double bs_event_close(const bs_event_log *log, bs_event_tracker *tk, double t)
{
    double d = t - tk->t0;
    if (tk->idx >= 0)
        log->events[tk->idx].duration = d;
    tk->on = 0;
    return d;
}

long bs_integrator_attempts(const bs_integrator *it)
{
    long steps, failed;
    bs_integrator_stats(it, &steps, &failed);
    return steps + failed;
}

bs_status bs_integrator_budget(bs_integrator *it, double t, const char *what, double omega,
                               bs_error *err)
{
    it->used++;
    long tried = bs_integrator_attempts(it);
    if (tried > it->used)
        it->used = tried;
    long budget = it->run.max_steps;
    if (it->used <= budget)
        return BS_OK;
    return bs_error_set(err, BS_ENOCONV,
                        "stopped after run.max_steps = %ld integrator steps at t = %.3g s of "
                        "simulated time (steps of %.3g s on average, run.max_step = %g s); the "
                        "fastest mode, %s, sets a rate of %.3g rad/s; check the vehicle, or raise "
                        "run.max_steps",
                        budget, t, t / (double)budget, it->run.max_step, what, omega);
}
