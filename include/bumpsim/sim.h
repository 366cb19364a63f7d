/* bumpsim: the quarter vehicle crossing a profile (design §4, paper §3).
 *
 * Road -> tyre (hub position -> contact -> F_x, F_z) -> vehicle ODE -> new hub
 * position, integrated with GSL odeiv2 (error-controlled Runge-Kutta with a
 * maximum step) or fixed-step RK4. Outputs are sampled on a uniform grid by
 * cubic Hermite interpolation of the state between steps, with the forces
 * and accelerations evaluated at the interpolated state.
 *
 * Usage (CVODE style): bs_sim_create once (allocates the tyre and the
 * integrator workspace), bs_sim_run per speed, bs_sim_free.
 */
#ifndef BUMPSIM_SIM_H
#define BUMPSIM_SIM_H

#include <stddef.h>

#include "bumpsim/comfort.h"
#include "bumpsim/profile.h"
#include "bumpsim/status.h"
#include "bumpsim/tire.h"
#include "bumpsim/tire_model.h"
#include "bumpsim/vehicle.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum bs_speed_mode {
    BS_SPEED_COAST = 0,   /* no drive force: the bump slows the car (the paper) */
    BS_SPEED_CONSTANT = 1 /* a drive force holds the speed */
} bs_speed_mode;

typedef enum bs_method {
    BS_METHOD_RKF45 = 0, /* Runge-Kutta-Fehlberg 4(5), adaptive */
    BS_METHOD_RKCK,      /* Runge-Kutta Cash-Karp 4(5), adaptive */
    BS_METHOD_RK8PD,     /* Runge-Kutta Prince-Dormand 8(9), adaptive */
    BS_METHOD_RK4        /* classical RK4, fixed step run.step */
} bs_method;

const char *bs_method_name(bs_method m);           /* "rkf45", "rkck", "rk8pd", "rk4" */
bs_status bs_method_parse(const char *name, bs_method *m);
const char *bs_speed_mode_name(bs_speed_mode m);   /* "coast", "constant" */
bs_status bs_speed_mode_parse(const char *name, bs_speed_mode *m);

/* How the tyre's force at an output sample is found (run.sample_forces). */
typedef enum bs_sample_forces {
    /* Interpolated inside the integrator step that holds the sample, from
     * the tyre solves at the step's two ends (linear in time, corrected by
     * the tyre's static radial stiffness for the hub's own motion), where
     * both ends are in contact, clear of the rim and carry more than a tenth
     * of the static load; solved elsewhere. The body's and occupants'
     * accelerations are computed from the sampled state as always.
     * docs/simulation.md "Output samples" gives what it moves (< 0.1 % on
     * every peak and comfort value; tests/test_sample_forces.c). */
    BS_SAMPLE_INTERPOLATE = 0,
    BS_SAMPLE_SOLVE /* the tyre solved at every sample (about 40 % more work) */
} bs_sample_forces;

const char *bs_sample_forces_name(bs_sample_forces m);
bs_status bs_sample_forces_parse(const char *name, bs_sample_forces *m);

typedef struct bs_run_def {
    bs_speed_mode speed_mode; /* default coast */
    bs_method method;         /* default rkck */
    double rel_tol;           /* relative error tolerance of the adaptive methods. Default 1e-5 */
    double abs_tol;           /* absolute error tolerance (m, m/s). Default 1e-7 */
    double max_step;          /* s, largest adaptive step. Default 0.005 */
    double step;              /* s, fixed step of rk4. Default 0.0002 */
    double sample_rate;       /* Hz, output sampling. Default 2000 */
    double lead_in;           /* m, start this far before the profile's first vertex. Default 1.0 */
    double settle_time;       /* s, run on this long after the tyre has left the profile. Default 4 */
    double max_time;          /* s, give up after this much simulated time. Default 600 */
    double stop_speed;        /* m/s, coasting below this before clearing = stopped. Default 0.01 */
    int max_steps;            /* integrator steps one crossing may take (the work budget;
                                 failed adaptive steps count). Default 2000000 */
    bs_sample_forces sample_forces; /* the tyre's force at the output samples. Default interpolate */
} bs_run_def;

/* Hz, the highest run.sample_rate (a time series holds ~100 bytes a sample). */
#define BS_RUN_MAX_SAMPLE_RATE 100000.0

bs_run_def bs_run_def_default(void);
bs_status bs_run_def_validate(const bs_run_def *def, bs_error *err);

/* Largest step (s) an explicit Runge-Kutta method can take on a mode of
 * rate omega (rad/s) and stay stable: 2.8 / omega (RK4's limit on an
 * undamped oscillator is 2 sqrt(2) / omega; the 4(5) pairs' are close). */
double bs_run_stable_step(double omega_rad_s);

/* Checks that the run can integrate a model whose fastest mode has rate
 * omega_max_rad_s (rad/s: the natural angular frequency of an oscillating
 * mode, or the rate c/m of a damped one; bs_vehicle_omega_max). what names
 * that mode for the message ("the 1e-09 kg body on the 18250 N/m spring").
 * Errors (BS_EINVAL, the message explains in physical terms and says what
 * to change):
 *   - run.method rk4 with run.step above the stable step: it would blow up;
 *   - an adaptive method that must step below the stable step for at least
 *     run.settle_time + 0.1 s (every crossing runs that long) and so needs
 *     more than run.max_steps steps: it would run out of its budget.
 * The quarter car (bs_sim_create, bs_scenario_validate) and other vehicle
 * models call it with their own fastest mode. */
bs_status bs_run_check_stiffness(const bs_run_def *run, double omega_max_rad_s, const char *what,
                                 bs_error *err);

/* Uniformly sampled time series of one crossing (SI units). */
typedef struct bs_series {
    size_t n, cap;
    double *t;        /* s */
    double *x;        /* m, hub x */
    double *v;        /* m/s, forward speed */
    double *zb;       /* m, body displacement from static equilibrium */
    double *zw;       /* m, hub height above the road datum */
    double *azb;      /* m/s^2, body vertical acceleration */
    double *axb;      /* m/s^2, longitudinal acceleration */
    double *azw;      /* m/s^2, wheel vertical acceleration */
    double *fx, *fz;  /* N, ground force on the hub */
    double *susp;     /* m, suspension compression from static (> 0 = compressed) */
    double *tdefl;    /* m, tyre deflection (free radius minus closest ground distance) */
    int *contact;     /* contact nodes */
} bs_series;

void bs_series_init(bs_series *s);
void bs_series_free(bs_series *s);

typedef enum bs_event_kind {
    BS_EVENT_LIFTOFF = 0,     /* F_z = 0: the wheel leaves the road (duration until it lands) */
    BS_EVENT_RIM_CONTACT,     /* the ground within the rim radius */
    BS_EVENT_BUMP_STOP,       /* compression travel limit reached */
    BS_EVENT_REBOUND_STOP,    /* extension travel limit reached */
    BS_EVENT_STOPPED,         /* the coasting vehicle stopped before clearing the profile */
    BS_EVENT_SCRAPE           /* half car: the body's underside touched the profile */
} bs_event_kind;

const char *bs_event_name(bs_event_kind k); /* "liftoff", "rim_contact", ... */

typedef struct bs_event {
    bs_event_kind kind;
    double t;        /* s, start */
    double x;        /* m, hub x at the start */
    double duration; /* s, how long it lasted (0 for an instant) */
    int site;        /* half car: 0 front axle, 1 rear axle, -1 the body; quarter car: 0 */
} bs_event;

#define BS_MAX_EVENTS 64

typedef struct bs_run_summary {
    double speed_kmh;                /* km/h, entry speed */
    double body_az_max_ms2, body_az_min_ms2;   /* m/s^2 */
    double body_ax_min_ms2, body_ax_max_ms2;   /* m/s^2 */
    double wheel_az_max_ms2;         /* m/s^2 */
    double tire_fz_max_n, tire_fz_min_n;       /* N */
    double tire_fx_min_n, tire_fx_max_n;       /* N */
    double suspension_travel_max_m;  /* m, largest |compression| from static */
    double suspension_compression_max_m, suspension_extension_max_m; /* m */
    double exit_speed_kmh;           /* km/h, speed at the end of the run */
    double liftoff_s;                /* s, total time the wheel was off the road */
    int rim_contact;                 /* 1 if the rim touched the ground */
    int stopped;                     /* 1 if the vehicle stopped before clearing */
    double duration_s;               /* s, simulated time */
    /* Energy audit of the crossing (J): the kinetic energy of forward motion
     * lost, the work of the ground force on the hub, the energy the damper
     * dissipated and the vertical energy left at the end (motion, springs,
     * height, relative to static equilibrium). They balance:
     *   kinetic_loss = damper + residual - tire_work (+ drive work at constant speed).
     * The belt tyre is not conservative (design §2), so tire_work is not zero
     * even when the road is level again. */
    double energy_kinetic_loss_j, energy_tire_work_j, energy_damper_j, energy_residual_j;
    /* Ride comfort of the body (ISO 2631-1): longitudinal acceleration
     * weighted Wd (axis 0), vertical weighted Wk (axis 2), over the output
     * samples of the whole run. comfort.comfort_value is the combined MTVV. */
    bs_comfort_result comfort;
    int nevents;
    int events_dropped;              /* events beyond BS_MAX_EVENTS */
    bs_event events[BS_MAX_EVENTS];
    /* Run statistics */
    long steps, failed_steps, rhs_evals;
    long tire_solves, belt_solves, flat_solves;
    double wall_s;                   /* s, wall time of the run */
    double tire_solves_per_s;        /* tyre solves per wall second */
} bs_run_summary;

typedef struct bs_sim bs_sim;

bs_sim *bs_sim_create(const bs_vehicle_def *vehicle, bs_tire_model_kind model,
                      const bs_tire_def *tire, double point_stiffness,
                      const bs_profile *profile, const bs_run_def *run, bs_error *err);
void bs_sim_free(bs_sim *s);

/* One crossing at speed_ms (m/s, > 0). series may be NULL. A vehicle that
 * stops is a result (summary->stopped), not an error. A crossing that needs
 * more than run.max_steps integrator steps stops there with BS_ENOCONV and a
 * message naming the budget, the simulated time reached and the model's
 * fastest mode; its work is bounded. */
bs_status bs_sim_run(bs_sim *s, double speed_ms, bs_series *series, bs_run_summary *summary,
                     bs_error *err);

/* Static hub height (m) and the tyre's static load (N) of the last run. */
void bs_sim_static(const bs_sim *s, double *hub_height, double *load);

#ifdef __cplusplus
}
#endif
#endif
