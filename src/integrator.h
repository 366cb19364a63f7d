/* The time integration shared by the vehicle models (sim.c, halfcar.c):
 * GSL odeiv2's adaptive steppers or classical fixed-step RK4 as run.method
 * says, cubic Hermite sampling of the state on the output grid, and the
 * event log of a run. Internal to the library. */
#ifndef BUMPSIM_INTEGRATOR_H
#define BUMPSIM_INTEGRATOR_H

#include <stddef.h>

#include "bumpsim/sim.h"
#include "bumpsim/tire.h"

/* f = dy/dt at y; GSL_SUCCESS, or GSL_EBADFUNC with the model's own error set. */
typedef int (*bs_ode_fn)(void *user, const double y[], double f[]);

typedef struct bs_integrator bs_integrator;

/* NULL when out of memory. n: the number of states. */
bs_integrator *bs_integrator_create(const bs_run_def *run, size_t n, bs_ode_fn fn, void *user);
void bs_integrator_free(bs_integrator *it);
/* Forgets the step size and the statistics: call before each run. */
void bs_integrator_reset(bs_integrator *it);
/* One step from *t toward t_end (adaptive: at most run.max_step ahead;
 * rk4: run.step). y and f (f(y) on entry) become the new state and its
 * derivative. Returns a GSL status. */
int bs_integrator_step(bs_integrator *it, double *t, double t_end, double y[], double f[]);
/* Steps and rejected steps since the last reset. */
void bs_integrator_stats(const bs_integrator *it, long *steps, long *failed);
/* Steps tried since the last reset, the rejected ones included (the work a
 * step budget bounds). */
long bs_integrator_attempts(const bs_integrator *it);

/* The step budget (run.max_steps) before the next step: BS_OK, or
 * BS_ENOCONV with a message at time t naming the model's fastest mode
 * (what, omega in rad/s). Counts a step per call and an adaptive step's
 * rejected tries. */
bs_status bs_integrator_budget(bs_integrator *it, double t, const char *what, double omega,
                               bs_error *err);

/* Called at each output time with the interpolated state y and its time
 * derivative yd; 0 stops. */
typedef int (*bs_sample_fn)(void *user, double t, const double y[], const double yd[]);

/* The states whose interpolant's coefficients bs_sample_hermite keeps on
 * the stack; more take bs_sample_hermite_any (the same polynomial, summed
 * another way, at each sample). */
#define BS_HERMITE_MAX 64

/* bs_sample_hermite for any n (the inline path below takes n <= BS_HERMITE_MAX). */
int bs_sample_hermite_any(size_t n, size_t d0, double dt, long *next, double t0,
                          const double *restrict y0, const double *restrict f0, double t1,
                          const double *restrict y1, const double *restrict f1,
                          double *restrict y, double *restrict yd, bs_sample_fn fn, void *user);

/* Calls fn at every grid time next*dt in (t0, t1] (next counts up) with the
 * cubic Hermite interpolant of the step (t0, y0, f0) -> (t1, y1, f1) and its
 * derivative (which meets f0 and f1 at the ends and has the step's mean
 * slope (y1 - y0) / h), for the first n states (the samples need no more:
 * the energy integrals come last and are read at the end of the run) into
 * y and yd (room for n values each; the rest of y is left as it is); the
 * derivative only from state d0 on (the samples need the wheels' and what
 * follows them; yd[k] for k < d0 is left as it is). Returns 0 when fn
 * stopped. Inline, so that n and fn are the caller's constants. */
static inline __attribute__((always_inline)) int
bs_sample_hermite(size_t n, size_t d0, double dt, long *next, double t0, const double *restrict y0,
                  const double *restrict f0, double t1, const double *restrict y1,
                  const double *restrict f1, double *restrict y, double *restrict yd,
                  bs_sample_fn fn, void *user)
{
    double h = t1 - t0;
    double ts = *next * dt;
    if (ts > t1 * (1 + 1e-15)) /* no sample in this step */
        return 1;
    if (n <= BS_HERMITE_MAX && h > 0) {
        /* The interpolant in powers of th = (t - t0) / h, worked out once a
         * step: y = a + th (b + th (c + th d)) with a = y0, b = h f0,
         * c = 3 D - h (2 f0 + f1), d = h (f0 + f1) - 2 D, D = y1 - y0; its
         * derivative (b + th (2 c + 3 th d)) / h. */
        double cb[BS_HERMITE_MAX], cc[BS_HERMITE_MAX], cdd[BS_HERMITE_MAX];
        double eb[BS_HERMITE_MAX], ec[BS_HERMITE_MAX], ed[BS_HERMITE_MAX];
        const double inv_h = 1.0 / h;
        for (size_t k = 0; k < n; k++) {
            double D = y1[k] - y0[k], b = h * f0[k], e = h * f1[k];
            cb[k] = b;
            cc[k] = 3 * D - (2 * b + e);
            cdd[k] = (b + e) - 2 * D;
        }
        for (size_t k = d0; k < n; k++) {
            eb[k] = f0[k];
            ec[k] = 2 * cc[k] * inv_h;
            ed[k] = 3 * cdd[k] * inv_h;
        }
        for (;;) {
            if (ts < t0) { /* cannot happen: grid times are visited in order */
                (*next)++;
                ts = *next * dt;
                continue;
            }
            double th = (ts - t0) * inv_h;
            for (size_t k = 0; k < n; k++)
                y[k] = y0[k] + th * (cb[k] + th * (cc[k] + th * cdd[k]));
            for (size_t k = d0; k < n; k++)
                yd[k] = eb[k] + th * (ec[k] + th * ed[k]);
            if (!fn(user, ts, y, yd)) /* fn moves *next on */
                return 0;
            ts = *next * dt;
            if (ts > t1 * (1 + 1e-15))
                return 1;
        }
    }
    return bs_sample_hermite_any(n, d0, dt, next, t0, y0, f0, t1, y1, f1, y, yd, fn, user);
}

/* The tyre between the ends of an integrator step, for the output samples
 * inside it (run.sample_forces = interpolate; one per tyre). The ends are
 * solved (the stepper's last evaluation is at the new state). A step
 * qualifies when the ground under the tyre is one level stretch at both
 * ends and at the start of the step before (the tyre's flat path), the
 * tyre is in contact, clear of the rim and carries more than fz_min at all
 * three, and the mid-step check below passes; its
 * samples are then not solved: the model derives the vertical force from
 * its own interpolated state (the wheel's acceleration is the derivative of
 * the step's Hermite interpolant, which meets the solved accelerations at
 * the ends and has the step's mean, so F_z = m_w a_w + suspension force +
 * weight honours the impulse the integrator applied), and the rest is
 * linear in time. Elsewhere (on the profile, near lift-off or the rim) every
 * sample is solved: there the force has kinks (a contact patch that starts,
 * ends or meets a corner) that no interpolation between step ends catches
 * to 0.1 %. docs/simulation.md "Output samples"; tests/test_sample_forces.c. */
typedef struct bs_sample_step {
    int interpolate;     /* 1: the samples in the step take the interpolated tyre */
    double t_before;     /* s, the start of the step before */
    double fz_before;    /* N, the solved F_z there */
    double t0, t1;       /* s, the step's ends */
    double inv_h;        /* 1/s, 1 / (t1 - t0) */
    double z0, z1;       /* m, the hub's height at the ends (any fixed datum) */
    bs_tire_result a, b; /* the solved tyre at t0 and t1 */
} bs_sample_step;

/* Output samples inside a step interpolate the tyre when both ends carry
 * more than this share of the tyre's static load, and the mid-step check
 * agrees to within this share of it. Over the shipped vehicles and bumps at
 * 10-60 km/h every peak and comfort value stays within 1.1e-6 of solving at
 * every sample (make sample-forces-sweep; tests/test_sample_forces.c,
 * docs/simulation.md); at 1e-3 instead of 1e-4 the city bus's rear F_z
 * moved by 1.9e-4 (the check's tolerance, 30 N on its tyre, let a step's
 * derived force be 7 N off). */
#define BS_SAMPLE_FZ_MIN 0.1
#define BS_SAMPLE_FZ_TOL 1e-4

/* Starts a run at time t with the tyre tr solved there. */
void bs_sample_step_start(bs_sample_step *st, double t, const bs_tire_result *tr);
/* The next step, from the previous end to (t1, z1, b); z0 is the hub's
 * height at its start; allow: the run interpolates at all. Sets interpolate
 * from the ends alone; the caller then checks the step with
 * bs_sample_step_check. */
void bs_sample_step_next(bs_sample_step *st, int allow, double fz_min, double z0, double t1,
                         double z1, const bs_tire_result *b);
/* The mid-step check: fz_mid (N) is the model's derived F_z at mid-step with
 * the hub at z_mid; it must agree to within tol (N) with the parabola
 * through the solved F_z at the last three step ends, corrected for the
 * hub's departure from the chord by the radial stiffness kt (N/m). Both
 * are third-order estimates with different error terms, so their
 * difference measures the error of either (a kink, or a wheel-hop
 * oscillation too fast for the step). Clears interpolate when they
 * disagree. */
void bs_sample_step_check(bs_sample_step *st, double kt, double z_mid, double fz_mid, double tol);
/* The tyre at time t inside the step with the derived vertical force fz
 * (N) and the hub at z: fz; F_x, the contact length linear in time; the
 * deflection linear less the hub's departure from the chord; the contact
 * nodes rounded; no rim contact. */
static inline void bs_sample_step_tire(const bs_sample_step *st, double t, double z, double fz,
                                       bs_tire_result *out)
{
    const bs_tire_result *a = &st->a, *b = &st->b;
    double th = (t - st->t0) * st->inv_h, u = 1.0 - th;
    double dz = z - (u * st->z0 + th * st->z1); /* the hub off the chord */
    out->fx = u * a->fx + th * b->fx;
    out->fz = fz;
    out->contact_nodes = (int)(u * a->contact_nodes + th * b->contact_nodes + 0.5);
    out->contact_length = u * a->contact_length + th * b->contact_length;
    out->deflection = u * a->deflection + th * b->deflection - dz;
    out->rim_contact = 0;
    out->rim_penetration = 0.0;
    out->fx_rim = out->fz_rim = 0.0;
    out->iterations = 0;
    out->cold = 0;
    out->flat = 1;
}

/* The Hermite interpolant at mid-step: y (n values) and its derivative yd. */
static inline void bs_hermite_mid(size_t n, double h, const double y0[], const double f0[],
                                  const double y1[], const double f1[], double y[], double yd[])
{
    for (size_t k = 0; k < n; k++) {
        y[k] = 0.5 * (y0[k] + y1[k]) + 0.125 * h * (f0[k] - f1[k]);
        yd[k] = 1.5 * (y1[k] - y0[k]) / h - 0.25 * (f0[k] + f1[k]);
    }
}

/* The events of a run: starts, durations, the count dropped past max. */
typedef struct bs_event_log {
    bs_event *events;
    int *nevents;
    int *dropped;
    int max;
} bs_event_log;

typedef struct bs_event_tracker {
    int on;       /* 1 while the condition holds */
    double t0;    /* s, when it began */
    int idx;      /* its event in the log, -1 if dropped */
} bs_event_tracker;

/* Opens an event of kind k at (t, x) on site. */
void bs_event_begin(const bs_event_log *log, bs_event_tracker *tk, bs_event_kind k, int site,
                    double t, double x);
/* Closes it at t; returns its duration (s). */
double bs_event_close(const bs_event_log *log, bs_event_tracker *tk, double t);
/* Opens or closes on cond; adds a closed event's duration to *total (if
 * not NULL); returns 1 when an event opens. Inline: every output sample
 * tracks several events, and most of the time nothing changes. */
static inline int bs_event_track(const bs_event_log *log, bs_event_tracker *tk, bs_event_kind k,
                                 int site, int cond, double t, double x, double *total)
{
    if (cond && !tk->on) {
        bs_event_begin(log, tk, k, site, t, x);
        return 1;
    }
    if (!cond && tk->on) {
        double d = bs_event_close(log, tk, t);
        if (total)
            *total += d;
    }
    return 0;
}

#endif
