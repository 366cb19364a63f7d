/* The quarter vehicle crossing a profile: integration, sampling, events. */
#include "bumpsim/sim.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <time.h>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <gsl/gsl_errno.h>

#include "integrator.h"
#include "vehicle_internal.h"

/* States: x, x', dz_v, dz_v', dz_f, dz_f', and two energy integrals: the
 * work of the ground force on the hub and the energy the damper dissipated. */
#define NSTATE 8
enum { SX = 0, SVX, SZV, SVZV, SZF, SVZF, SWT, SWD };

/* ------------------------------------------------------------ names */

const char *bs_method_name(bs_method m)
{
    switch (m) {
    case BS_METHOD_RKF45: return "rkf45";
    case BS_METHOD_RKCK: return "rkck";
    case BS_METHOD_RK8PD: return "rk8pd";
    case BS_METHOD_RK4: return "rk4";
    }
    return "?";
}

bs_status bs_method_parse(const char *name, bs_method *m)
{
    for (int k = 0; k <= BS_METHOD_RK4; k++)
        if (!strcasecmp(name, bs_method_name((bs_method)k))) {
            *m = (bs_method)k;
            return BS_OK;
        }
    return BS_EINVAL;
}

const char *bs_speed_mode_name(bs_speed_mode m)
{
    return m == BS_SPEED_CONSTANT ? "constant" : "coast";
}

bs_status bs_speed_mode_parse(const char *name, bs_speed_mode *m)
{
    if (!strcasecmp(name, "coast"))
        *m = BS_SPEED_COAST;
    else if (!strcasecmp(name, "constant"))
        *m = BS_SPEED_CONSTANT;
    else
        return BS_EINVAL;
    return BS_OK;
}

const char *bs_sample_forces_name(bs_sample_forces m)
{
    return m == BS_SAMPLE_SOLVE ? "solve" : "interpolate";
}

bs_status bs_sample_forces_parse(const char *name, bs_sample_forces *m)
{
    if (!strcasecmp(name, "interpolate"))
        *m = BS_SAMPLE_INTERPOLATE;
    else if (!strcasecmp(name, "solve"))
        *m = BS_SAMPLE_SOLVE;
    else
        return BS_EINVAL;
    return BS_OK;
}

const char *bs_event_name(bs_event_kind k)
{
    switch (k) {
    case BS_EVENT_LIFTOFF: return "liftoff";
    case BS_EVENT_RIM_CONTACT: return "rim_contact";
    case BS_EVENT_BUMP_STOP: return "bump_stop";
    case BS_EVENT_REBOUND_STOP: return "rebound_stop";
    case BS_EVENT_STOPPED: return "stopped";
    case BS_EVENT_SCRAPE: return "scrape";
    }
    return "?";
}

/* ------------------------------------------------------------ defs */

bs_run_def bs_run_def_default(void)
{
    bs_run_def d;
    d.speed_mode = BS_SPEED_COAST;
    d.method = BS_METHOD_RKCK;
    /* Peaks of the paper's study change by < 0.05 % against 1e-6 / 1e-8 /
     * 0.002 s (bench/ and tests/test_sim.c), at about half the cost. */
    d.rel_tol = 1e-5;
    d.abs_tol = 1e-7;
    d.max_step = 0.005;
    d.step = 0.0002;
    d.sample_rate = 2000.0;
    d.lead_in = 1.0;
    d.settle_time = 4.0;
    d.max_time = 600.0;
    d.stop_speed = 0.01;
    /* 16 times what the longest default run needs at run.max_step
     * (600 s / 0.005 s = 120000 steps); rk4 at run.step = 0.0002 s: 400 s of
     * simulated time. About 50 s of work with the belt tyre (rkck), 4 s with
     * rk4 (bench/: 25 and 2 microseconds a step). */
    d.max_steps = 2000000;
    d.sample_forces = BS_SAMPLE_INTERPOLATE;
    return d;
}

static bs_status need_pos(bs_error *err, const char *key, double v, const char *unit)
{
    if (isfinite(v) && v > 0)
        return BS_OK;
    return bs_error_set(err, BS_EINVAL, "run.%s must be > 0 %s (got %g)", key, unit, v);
}

bs_status bs_run_def_validate(const bs_run_def *d, bs_error *err)
{
    bs_status st;
    if ((st = need_pos(err, "rel_tol", d->rel_tol, "")) ||
        (st = need_pos(err, "abs_tol", d->abs_tol, "")) ||
        (st = need_pos(err, "max_step", d->max_step, "s")) ||
        (st = need_pos(err, "step", d->step, "s")) ||
        (st = need_pos(err, "sample_rate", d->sample_rate, "Hz")) ||
        (st = need_pos(err, "lead_in", d->lead_in, "m")) ||
        (st = need_pos(err, "max_time", d->max_time, "s")) ||
        (st = need_pos(err, "stop_speed", d->stop_speed, "m/s")))
        return st;
    if (!(isfinite(d->settle_time) && d->settle_time >= 0))
        return bs_error_set(err, BS_EINVAL, "run.settle_time must be >= 0 s (got %g)",
                            d->settle_time);
    if (d->sample_rate < 100)
        return bs_error_set(err, BS_EINVAL,
                            "run.sample_rate must be >= 100 Hz (got %g): peaks and events are "
                            "taken on the samples, and the ISO 2631-1 weightings need it",
                            d->sample_rate);
    if (d->rel_tol >= 0.1)
        return bs_error_set(err, BS_EINVAL, "run.rel_tol must be < 0.1 (got %g)", d->rel_tol);
    if ((unsigned)d->method > BS_METHOD_RK4)
        return bs_error_set(err, BS_EINVAL, "run.method is not a known method");
    if ((unsigned)d->sample_forces > BS_SAMPLE_SOLVE)
        return bs_error_set(err, BS_EINVAL, "run.sample_forces is not interpolate or solve");
    if (d->sample_rate > BS_RUN_MAX_SAMPLE_RATE)
        return bs_error_set(err, BS_EINVAL,
                            "run.sample_rate must be <= %g Hz (got %g): a time series holds "
                            "about 100 bytes a sample, and the crossings' content lies far below",
                            BS_RUN_MAX_SAMPLE_RATE, d->sample_rate);
    if (d->max_steps < 1000)
        return bs_error_set(err, BS_EINVAL, "run.max_steps must be >= 1000 (got %d)",
                            d->max_steps);
    if (d->method == BS_METHOD_RK4 && d->settle_time / d->step > (double)d->max_steps)
        return bs_error_set(err, BS_EINVAL,
                            "run.settle_time / run.step = %.3g rk4 steps alone are more than "
                            "run.max_steps = %d",
                            d->settle_time / d->step, d->max_steps);
    return BS_OK;
}

double bs_run_stable_step(double omega)
{
    return 2.8 / omega;
}

bs_status bs_run_check_stiffness(const bs_run_def *run, double omega, const char *what,
                                 bs_error *err)
{
    if (!run)
        return bs_error_set(err, BS_EINVAL, "bs_run_check_stiffness: NULL run");
    if (!what)
        what = "the model's fastest mode";
    if (!(omega > 0))
        return BS_OK; /* nothing moves */
    if (!isfinite(omega))
        return bs_error_set(err, BS_EINVAL, "%s: its natural frequency is infinite", what);
    double f = omega / (2 * M_PI), hs = bs_run_stable_step(omega);
    if (run->method == BS_METHOD_RK4) {
        if (run->step > 2 * M_SQRT2 / omega)
            return bs_error_set(err, BS_EINVAL,
                                "%s sets a rate of omega = %.3g rad/s (%.3g Hz, a time scale of "
                                "%.3g s); run.step = %g s is above the stability limit of rk4 for "
                                "it, 2 sqrt(2)/omega = %.3g s, so the run would blow up: use "
                                "run.step <= %.2g s or an adaptive run.method, or check the "
                                "vehicle's values",
                                what, omega, f, 1 / omega, run->step, 2 * M_SQRT2 / omega,
                                0.9 * 2 * M_SQRT2 / omega);
        return BS_OK;
    }
    if (hs >= run->max_step)
        return BS_OK; /* run.max_step bounds the step, not the stiffness */
    double t_min = run->settle_time + 0.1; /* every crossing runs at least this long */
    double need = t_min / hs;
    if (need > (double)run->max_steps)
        return bs_error_set(err, BS_EINVAL,
                            "%s sets a rate of omega = %.3g rad/s (%.3g Hz, a time scale of "
                            "%.3g s): an explicit integrator (run.method %s) stays stable only "
                            "with steps below 2.8/omega = %.3g s, far below run.max_step = %g s, "
                            "so even the %g s of run.settle_time + 0.1 s need %.3g steps, more "
                            "than run.max_steps = %d; such a stiff model is not a vehicle: check "
                            "its masses and stiffnesses (or raise run.max_steps and wait)",
                            what, omega, f, 1 / omega, bs_method_name(run->method), hs, run->max_step,
                            t_min, need, run->max_steps);
    return BS_OK;
}

/* ------------------------------------------------------------ series */

void bs_series_init(bs_series *s) { memset(s, 0, sizeof *s); }

void bs_series_free(bs_series *s)
{
    if (!s)
        return;
    free(s->t);
    free(s->x);
    free(s->v);
    free(s->zb);
    free(s->zw);
    free(s->azb);
    free(s->axb);
    free(s->azw);
    free(s->fx);
    free(s->fz);
    free(s->susp);
    free(s->tdefl);
    free(s->contact);
    bs_series_init(s);
}

static int grow(void **p, size_t elem, size_t cap)
{
    void *q = realloc(*p, elem * cap);
    if (!q)
        return 0;
    *p = q;
    return 1;
}

static int series_reserve(bs_series *s, size_t cap)
{
    if (cap <= s->cap)
        return 1;
    double **cols[] = {&s->t, &s->x, &s->v, &s->zb, &s->zw, &s->azb, &s->axb,
                       &s->azw, &s->fx, &s->fz, &s->susp, &s->tdefl};
    for (size_t k = 0; k < sizeof cols / sizeof cols[0]; k++)
        if (!grow((void **)cols[k], sizeof(double), cap))
            return 0;
    if (!grow((void **)&s->contact, sizeof(int), cap))
        return 0;
    s->cap = cap;
    return 1;
}

/* ------------------------------------------------------------ the model */

struct bs_sim {
    bs_vehicle_def veh;
    bs_run_def run;
    const bs_profile *prof;
    bs_tire_model *tm;
    double rf;           /* m, free radius (the tyre's reach) */
    double mtot;         /* kg */
    double load;         /* N, static tyre load */
    double zf0;          /* m, static hub height */
    double x_begin, x_end;
    bs_integrator *it;
    /* evaluation state */
    bs_status st;
    bs_error err;
    long rhs_evals;
    bs_comfort *comfort; /* ISO 2631-1 metrics of the body, fed by the samples */
    double omega_max;    /* rad/s, the fastest mode (bs_vehicle_omega_max with the tyre) */
    char omega_what[200];
    bs_tire_result tr;   /* tyre result of the last evaluation */
    double tr_x, tr_z;   /* m, the state's x and dz_f at which tr was solved */
    double kt;           /* N/m, the tyre's radial stiffness at the static load (interpolation) */
};

/* The suspension force (N) at state y. */
static double suspension_force(const bs_sim *s, const double y[])
{
    return bs_vehicle_suspension_force_inline(&s->veh, y[SZF] - y[SZV], y[SVZF] - y[SVZV]);
}

/* Accelerations at state y with the tyre result s->tr. */
static void accelerations(bs_sim *s, const double y[], double f[])
{
    const bs_vehicle_def *v = &s->veh;
    double fs = suspension_force(s, y);
    f[SX] = y[SVX];
    f[SVX] = s->run.speed_mode == BS_SPEED_COAST ? s->tr.fx / s->mtot : 0.0;
    f[SZV] = y[SVZV];
    f[SVZV] = (fs - v->body_mass * v->gravity) / v->body_mass;
    f[SZF] = y[SVZF];
    f[SVZF] = (s->tr.fz - fs - v->wheel_mass * v->gravity) / v->wheel_mass;
    double sdot = y[SVZF] - y[SVZV];
    f[SWT] = s->tr.fx * y[SVX] + s->tr.fz * y[SVZF];
    f[SWD] = v->damping * sdot * sdot;
}

/* Accelerations at state y; the tyre is solved there (into s->tr). */
static int eval(bs_sim *s, const double y[], double f[])
{
    s->rhs_evals++;
    /* y - y is 0 for a finite y and NaN otherwise: one test for the state */
    double nf = 0.0;
    for (int k = 0; k < NSTATE; k++)
        nf += y[k] - y[k];
    if (nf != 0.0) {
        s->st = bs_error_set(&s->err, BS_ENUMERIC, "the state became non-finite (NaN or infinity)");
        return GSL_EBADFUNC;
    }
    bs_status st = bs_tire_model_force(s->tm, s->prof, y[SX], s->zf0 + y[SZF], &s->tr, &s->err);
    if (st != BS_OK) {
        s->st = st;
        return GSL_EBADFUNC;
    }
    s->tr_x = y[SX];
    s->tr_z = y[SZF];
    accelerations(s, y, f);
    return GSL_SUCCESS;
}

static int rhs(void *params, const double y[], double f[])
{
    return eval(params, y, f);
}

bs_sim *bs_sim_create(const bs_vehicle_def *vehicle, bs_tire_model_kind model,
                      const bs_tire_def *tire, double point_stiffness,
                      const bs_profile *profile, const bs_run_def *run, bs_error *err)
{
    if (bs_vehicle_def_validate(vehicle, err) != BS_OK || bs_run_def_validate(run, err) != BS_OK ||
        bs_tire_def_validate(tire, err) != BS_OK)
        return NULL;
    bs_gsl_quiet();
    bs_sim *s = calloc(1, sizeof *s);
    if (!s) {
        bs_error_set(err, BS_ENOMEM, "out of memory (simulation)");
        return NULL;
    }
    s->veh = *vehicle;
    s->run = *run;
    s->prof = profile;
    s->rf = tire->free_radius;
    s->mtot = vehicle->body_mass + vehicle->wheel_mass;
    s->load = s->mtot * vehicle->gravity;
    s->x_begin = bs_profile_x_begin(profile);
    s->x_end = bs_profile_x_end(profile);
    s->tm = bs_tire_model_create(model, tire, point_stiffness, s->load, err);
    if (!s->tm) {
        free(s);
        return NULL;
    }
    const int present[BS_COMFORT_AXES] = {1, 0, 1};
    const bs_weighting weighting[BS_COMFORT_AXES] = {BS_WEIGHT_WD, BS_WEIGHT_WD, BS_WEIGHT_WK};
    s->comfort = bs_comfort_create(run->sample_rate, present, weighting, err);
    if (!s->comfort) {
        bs_sim_free(s);
        return NULL;
    }
    double x0 = s->x_begin - run->lead_in;
    if (bs_tire_model_static_height(s->tm, profile, x0, s->load, &s->zf0, err) != BS_OK) {
        bs_sim_free(s);
        return NULL;
    }
    {
        double kt = bs_tire_model_flat_stiffness(s->tm, s->rf - s->zf0);
        s->kt = kt;
        s->omega_max = bs_vehicle_omega_max(vehicle, kt, s->omega_what, sizeof s->omega_what);
        if (bs_run_check_stiffness(run, s->omega_max, s->omega_what, err) != BS_OK) {
            bs_sim_free(s);
            return NULL;
        }
    }
    s->it = bs_integrator_create(run, NSTATE, rhs, s);
    if (!s->it) {
        bs_sim_free(s);
        bs_error_set(err, BS_ENOMEM, "out of memory (integrator)");
        return NULL;
    }
    return s;
}

void bs_sim_free(bs_sim *s)
{
    if (!s)
        return;
    bs_integrator_free(s->it);
    bs_tire_model_free(s->tm);
    if (s->comfort)
        bs_comfort_free(s->comfort);
    free(s);
}

void bs_sim_static(const bs_sim *s, double *hub_height, double *load)
{
    if (hub_height)
        *hub_height = s->zf0;
    if (load)
        *load = s->load;
}

/* ------------------------------------------------------------ events */

/* The summary's event log. */
static bs_event_log event_log(bs_run_summary *sum)
{
    bs_event_log log = {sum->events, &sum->nevents, &sum->events_dropped, BS_MAX_EVENTS};
    return log;
}

/* ------------------------------------------------------------ the run */

/* The ground's vertical force on the hub that the wheel's motion implies:
 * F_z = m_w (dv_f/dt + g) + F_s, with the state's derivative yd and its
 * suspension force fs. */
static double wheel_fz(const bs_sim *s, double fs, const double yd[])
{
    return s->veh.wheel_mass * (yd[SVZF] + s->veh.gravity) + fs;
}

/* The samples' running extremes, two at a time: hi holds the maxima of the
 * body's vertical and fore-aft accelerations, the wheel's acceleration,
 * F_z, F_x, |travel|, compression and extension; lo the minima of the
 * body's two accelerations, F_z and F_x. Copied into the summary when the
 * run ends. */
typedef struct extremes {
    double hi[8], lo[4];
} extremes;

/* h[0], h[1] = max(h[0], a), max(h[1], b) as the tests a > h[0], b > h[1]
 * take them: SSE2's MAXPD keeps its second operand when the first is not
 * greater (NaN included), as the scalar test does. */
static inline void pair_max(double *h, double a, double b)
{
#if defined(__SSE2__)
    _mm_storeu_pd(h, _mm_max_pd(_mm_set_pd(b, a), _mm_loadu_pd(h)));
#else
    if (a > h[0])
        h[0] = a;
    if (b > h[1])
        h[1] = b;
#endif
}

/* The same for minima (MINPD). */
static inline void pair_min(double *l, double a, double b)
{
#if defined(__SSE2__)
    _mm_storeu_pd(l, _mm_min_pd(_mm_set_pd(b, a), _mm_loadu_pd(l)));
#else
    if (a < l[0])
        l[0] = a;
    if (b < l[1])
        l[1] = b;
#endif
}

typedef struct sampler {
    bs_sim *s;
    bs_series *ser;
    bs_run_summary *sum;
    double dt;        /* s, sample interval */
    long next;        /* index of the next sample time */
    bs_event_log log;
    bs_event_tracker lift, rim, bump, rebound;
    double last_t;
    bs_sample_step step; /* the step being sampled: its ends' tyre results */
    const double *yd;    /* the interpolated state's derivative (inside a step) */
    extremes ext;
} sampler;

/* Records one sample at time t and state y. */
static int sample(sampler *sp, double t, const double y[])
{
    bs_sim *s = sp->s;
    double azb, axb, azw;
    if (sp->step.interpolate) {
        /* the accelerations as accelerations() gives them, the wheel's from the
         * interpolant (the tyre force is derived from it) */
        const bs_vehicle_def *v = &s->veh;
        double fs = suspension_force(s, y);
        bs_sample_step_tire(&sp->step, t, y[SZF], wheel_fz(s, fs, sp->yd), &s->tr);
        azb = (fs - v->body_mass * v->gravity) / v->body_mass;
        axb = s->run.speed_mode == BS_SPEED_COAST ? s->tr.fx / s->mtot : 0.0;
        azw = sp->yd[SVZF];
    } else {
        double f[NSTATE];
        if (eval(s, y, f) != GSL_SUCCESS)
            return 0;
        azb = f[SVZV];
        axb = f[SVX];
        azw = f[SVZF];
    }
    const bs_tire_result *tr = &s->tr;
    double susp = y[SZF] - y[SZV];
    bs_run_summary *m = sp->sum;
    extremes *e = &sp->ext;
    if (sp->next == 0) {
        e->hi[0] = e->lo[0] = azb;
        e->hi[1] = e->lo[1] = axb;
        e->hi[2] = azw;
        e->hi[3] = e->lo[2] = tr->fz;
        e->hi[4] = e->lo[3] = tr->fx;
    }
    pair_max(e->hi, azb, axb);
    pair_min(e->lo, azb, axb);
    pair_max(e->hi + 2, azw, tr->fz);
    pair_min(e->lo + 2, tr->fz, tr->fx);
    pair_max(e->hi + 4, tr->fx, fabs(susp));
    pair_max(e->hi + 6, susp, -susp);
    if (tr->rim_contact)
        m->rim_contact = 1;
    int airborne = tr->contact_nodes == 0 && tr->fz <= 0.0;
    bs_event_track(&sp->log, &sp->lift, BS_EVENT_LIFTOFF, 0, airborne, t, y[SX], &m->liftoff_s);
    bs_event_track(&sp->log, &sp->rim, BS_EVENT_RIM_CONTACT, 0, tr->rim_contact, t, y[SX], NULL);
    const bs_vehicle_def *v = &s->veh;
    bs_event_track(&sp->log, &sp->bump, BS_EVENT_BUMP_STOP, 0,
                   v->travel_compression > 0 && susp > v->travel_compression, t, y[SX], NULL);
    bs_event_track(&sp->log, &sp->rebound, BS_EVENT_REBOUND_STOP, 0,
                   v->travel_extension > 0 && -susp > v->travel_extension, t, y[SX], NULL);
    const double acc[BS_COMFORT_AXES] = {axb, 0.0, azb};
    bs_comfort_push(s->comfort, acc);
    sp->last_t = t;
    sp->next++;
    bs_series *ser = sp->ser;
    if (ser) {
        if (ser->n == ser->cap && !series_reserve(ser, ser->cap ? 2 * ser->cap : 4096)) {
            s->st = bs_error_set(&s->err, BS_ENOMEM, "out of memory (time series)");
            return 0;
        }
        size_t i = ser->n++;
        ser->t[i] = t;
        ser->x[i] = y[SX];
        ser->v[i] = y[SVX];
        ser->zb[i] = y[SZV];
        ser->zw[i] = s->zf0 + y[SZF];
        ser->azb[i] = azb;
        ser->axb[i] = axb;
        ser->azw[i] = azw;
        ser->fx[i] = tr->fx;
        ser->fz[i] = tr->fz;
        ser->susp[i] = susp;
        ser->tdefl[i] = tr->deflection;
        ser->contact[i] = tr->contact_nodes;
    }
    return 1;
}

static int sample_cb(void *user, double t, const double y[], const double yd[])
{
    sampler *sp = user;
    sp->yd = yd;
    return sample(user, t, y);
}

static double wall_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

bs_status bs_sim_run(bs_sim *s, double speed_ms, bs_series *series, bs_run_summary *sum,
                     bs_error *err)
{
    double w0 = wall_now();
    memset(sum, 0, sizeof *sum);
    if (!(isfinite(speed_ms) && speed_ms > 0))
        return bs_error_set(err, BS_EINVAL, "run.speeds_kmh: a speed must be > 0 (got %g km/h)",
                            speed_ms * 3.6);
    if (series)
        series->n = 0;
    sum->speed_kmh = speed_ms * 3.6;
    s->st = BS_OK;
    bs_error_clear(&s->err);
    s->rhs_evals = 0;
    bs_tire_model_reset(s->tm); /* every run starts cold: results do not depend on run order */
    bs_comfort_reset(s->comfort);
    long belt0, flat0;
    bs_tire_model_counts(s->tm, &belt0, &flat0);

    const bs_run_def *run = &s->run;
    double y[NSTATE] = {s->x_begin - run->lead_in, speed_ms, 0, 0, 0, 0, 0, 0};
    double f[NSTATE], yp[NSTATE], fp[NSTATE];
    sampler sp;
    memset(&sp, 0, sizeof sp);
    sp.s = s;
    sp.ser = series;
    sp.sum = sum;
    sp.dt = 1.0 / run->sample_rate;
    sp.log = event_log(sum);
    if (series) {
        size_t guess = (size_t)((run->settle_time + (s->x_end - s->x_begin + run->lead_in +
                                                     2 * s->rf) / speed_ms) *
                                run->sample_rate) + 16;
        if (guess > 4000000)
            guess = 4000000;
        if (!series_reserve(series, guess))
            return bs_error_set(err, BS_ENOMEM, "out of memory (time series)");
    }
    bs_status result = BS_OK;
    if (eval(s, y, f) != GSL_SUCCESS || !sample(&sp, 0.0, y))
        goto fail;

    double t = 0.0;
    double x_clear = s->x_end + s->rf;  /* the tyre has left the profile */
    double t_end = run->max_time;
    int cleared = 0;
    double ys[NSTATE] = {0}, yds[SWT]; /* a sample's state (its energies unused) and derivative */
    bs_sample_step_start(&sp.step, 0.0, &s->tr);
    double fe[NSTATE];
    bs_integrator_reset(s->it);
    while (t < t_end) {
        double t0 = t;
        if ((s->st = bs_integrator_budget(s->it, t, s->omega_what, s->omega_max, &s->err)) !=
            BS_OK)
            goto fail;
        memcpy(yp, y, sizeof y);
        memcpy(fp, f, sizeof f);
        int gs = bs_integrator_step(s->it, &t, t_end, y, f);
        if (gs != GSL_SUCCESS) {
            if (s->st == BS_OK)
                s->st = bs_error_set(&s->err, BS_ENUMERIC, "the integrator failed at t = %g s: %s",
                                     t, gsl_strerror(gs));
            goto fail;
        }
        /* the stepper's last evaluation is at the new state (dydt_out); if
         * it was not, solve there */
        if (!(s->tr_x == y[SX] && s->tr_z == y[SZF]) && eval(s, y, fe) != GSL_SUCCESS)
            goto fail;
        bs_sample_step_next(&sp.step, run->sample_forces == BS_SAMPLE_INTERPOLATE,
                            BS_SAMPLE_FZ_MIN * s->load, yp[SZF], t, y[SZF], &s->tr);
        if (sp.step.interpolate) {
            double ym[2 * SWT];
            bs_hermite_mid(SWT, t - t0, yp, fp, y, f, ym, ym + SWT);
            bs_sample_step_check(&sp.step, s->kt, ym[SZF],
                                 wheel_fz(s, suspension_force(s, ym), ym + SWT),
                                 BS_SAMPLE_FZ_TOL * s->load);
        }
        if (!bs_sample_hermite(SWT, SVZF, sp.dt, &sp.next, t0, yp, fp, t, y, f, ys, yds, sample_cb, &sp))
            goto fail;
        if (!cleared && y[SX] > x_clear) {
            cleared = 1;
            if (t + run->settle_time < t_end)
                t_end = t + run->settle_time;
        }
        if (!cleared && y[SVX] < run->stop_speed) {
            bs_event_tracker tk;
            bs_event_begin(&sp.log, &tk, BS_EVENT_STOPPED, 0, t, y[SX]);
            sum->stopped = 1;
            break;
        }
    }
    if (!cleared && !sum->stopped) {
        result = bs_error_set(err, BS_ENOCONV,
                              "the vehicle did not clear the profile within run.max_time = %g s",
                              run->max_time);
    }
    sum->body_az_max_ms2 = sp.ext.hi[0];
    sum->body_ax_max_ms2 = sp.ext.hi[1];
    sum->wheel_az_max_ms2 = sp.ext.hi[2];
    sum->tire_fz_max_n = sp.ext.hi[3];
    sum->tire_fx_max_n = sp.ext.hi[4];
    sum->suspension_travel_max_m = sp.ext.hi[5];
    sum->suspension_compression_max_m = sp.ext.hi[6];
    sum->suspension_extension_max_m = sp.ext.hi[7];
    sum->body_az_min_ms2 = sp.ext.lo[0];
    sum->body_ax_min_ms2 = sp.ext.lo[1];
    sum->tire_fz_min_n = sp.ext.lo[2];
    sum->tire_fx_min_n = sp.ext.lo[3];
    /* close open events */
    {
        double tl = sp.last_t;
        if (sp.lift.on)
            sum->liftoff_s += bs_event_close(&sp.log, &sp.lift, tl);
        if (sp.rim.on)
            bs_event_close(&sp.log, &sp.rim, tl);
        if (sp.bump.on)
            bs_event_close(&sp.log, &sp.bump, tl);
        if (sp.rebound.on)
            bs_event_close(&sp.log, &sp.rebound, tl);
    }
    sum->exit_speed_kmh = y[SVX] * 3.6;
    bs_comfort_get(s->comfort, &sum->comfort);
    {
        const bs_vehicle_def *v = &s->veh;
        double sd = y[SZF] - y[SZV];
        double stop = 0; /* energy in the travel stops */
        if (v->travel_compression > 0 && sd > v->travel_compression)
            stop = 0.5 * v->stop_stiffness * pow(sd - v->travel_compression, 2);
        if (v->travel_extension > 0 && sd < -v->travel_extension)
            stop = 0.5 * v->stop_stiffness * pow(sd + v->travel_extension, 2);
        sum->energy_kinetic_loss_j = 0.5 * s->mtot * (speed_ms * speed_ms - y[SVX] * y[SVX]);
        sum->energy_tire_work_j = y[SWT];
        sum->energy_damper_j = y[SWD];
        sum->energy_residual_j = 0.5 * v->body_mass * y[SVZV] * y[SVZV] +
                                 0.5 * v->wheel_mass * y[SVZF] * y[SVZF] +
                                 v->gravity * (v->body_mass * y[SZV] + v->wheel_mass * y[SZF]) +
                                 v->body_mass * v->gravity * sd + 0.5 * v->spring_stiffness * sd * sd +
                                 stop;
    }
    sum->duration_s = t;
    bs_integrator_stats(s->it, &sum->steps, &sum->failed_steps);
    sum->rhs_evals = s->rhs_evals;
    long belt1, flat1;
    bs_tire_model_counts(s->tm, &belt1, &flat1);
    sum->belt_solves = belt1 - belt0;
    sum->flat_solves = flat1 - flat0;
    sum->tire_solves = s->rhs_evals;
    sum->wall_s = wall_now() - w0;
    sum->tire_solves_per_s = sum->wall_s > 0 ? sum->tire_solves / sum->wall_s : 0;
    return result;

fail:
    if (err) {
        *err = s->err;
        if (err->status == BS_OK)
            bs_error_set(err, BS_ENUMERIC, "simulation failed");
    }
    return s->st != BS_OK ? s->st : BS_ENUMERIC;
}
