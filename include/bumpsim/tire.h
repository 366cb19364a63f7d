/* bumpsim: the static flexible-belt tyre (design §2, paper §2.2).
 *
 * N belt nodes on radial springs around the hub, coupled by a belt
 * stiffness. Node i sits at angle phi_i = 2 pi i / N from straight down,
 * positive toward +x; e_i = (sin phi_i, -cos phi_i). Given a hub position and
 * a profile, the solver finds the exact complementarity solution of
 *   K1 d_i + k_b (2 d_i - d_{i-1} - d_{i+1}) = g_i,
 *   d_i >= delta_i, g_i >= 0, g_i (d_i - delta_i) = 0 (nodes with ground),
 * with K1 = k_r dphi and k_b = K2 / (r_f dphi), and from it the force on the
 * hub F_x = -sum K1 d_i sin phi_i, F_z = sum K1 d_i cos phi_i.
 *
 * Usage (CVODE style): create a workspace once, solve many times (each solve
 * warm-starts from the previous contact set), read results, free.
 */
#ifndef BUMPSIM_TIRE_H
#define BUMPSIM_TIRE_H

#include "bumpsim/profile.h"
#include "bumpsim/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The most belt nodes tire.nodes accepts: the work of a belt solve grows
 * about as N^2.3 (measured, one crossing of the paper's bump at 20 km/h on
 * this project's 2-core machine: 1440 nodes 0.05 s, 5760 0.65 s, 23040
 * 16 s), so 8192 nodes cost about 1.5 s a crossing. */
#define BS_TIRE_MAX_NODES 8192

typedef struct bs_tire_def {
    int nodes;               /* N, number of belt nodes (8 .. BS_TIRE_MAX_NODES). Default 360 */
    double free_radius;      /* r_f, m, load-free radius. Default 0.3135 (205/60 R15) */
    double rim_radius;       /* m, rim contact below this distance from the hub (< free_radius). Default 0.1905 */
    double radial_stiffness; /* k_r, N/m/rad, radial stiffness per radian of belt (> 0). Default: calibrated */
    double belt_stiffness;   /* K2, N, inter-radial belt stiffness (>= 0; 0 = pure radial springs). Default: calibrated */
    double bottom_stiffness; /* N/m, stiffness of the rim on the ground once bottomed out (>= 0; 0 = none). Default 2e6 */
    /* The cam model's tandem elliptical cams (tire_model.h); dimensionless,
     * the semi-axes scaled by free_radius, the shift by the half contact
     * length; defaults from the TNO 205/60 R15 property file. */
    double cam_shift;        /* half distance between the front and rear cam / the half contact
                                length a (> 0). Default 0.8328 */
    double cam_contact_length; /* m, the contact length 2a that scales cam_shift; 0 = the
                                MF-Tyre formula at the static load (tire_model.h). Default 0 */
    double cam_length;       /* cam semi-axis along the road / r_f (> 0). Default 1.4634 */
    double cam_height;       /* cam semi-axis upward / r_f (> 0). Default 0.9551 */
    double cam_order;        /* cam exponent c in |x/a|^c + |z/b|^c = 1 (> 1). Default 1.5257 */
} bs_tire_def;

/* The paper's 0.3135 m tyre, calibrated to reference/tno_205_60R15.md. */
bs_tire_def bs_tire_def_default(void);

/* Checks a definition; the message names the scenario key ("tire.nodes ..."). */
bs_status bs_tire_def_validate(const bs_tire_def *def, bs_error *err);

typedef struct bs_tire bs_tire;

/* Allocates the workspace for one tyre (all memory the solves need). */
bs_tire *bs_tire_create(const bs_tire_def *def, bs_error *err);
void bs_tire_free(bs_tire *t);
const bs_tire_def *bs_tire_get_def(const bs_tire *t);

/* Forget the previous contact set: the next solve is a cold solve. */
void bs_tire_reset(bs_tire *t);
/* Warm starting on (default) or off (every solve cold). */
void bs_tire_set_warm_start(bs_tire *t, int on);

typedef struct bs_tire_result {
    double fx;             /* N, longitudinal force of the ground on the hub (bump ahead: < 0) */
    double fz;             /* N, vertical force of the ground on the hub */
    int contact_nodes;     /* nodes in contact (g_i > 0 or d_i = delta_i > 0) */
    double contact_length; /* m, belt length in contact: per contact patch, the length of the
                              polyline through its nodes plus one node spacing; summed */
    double deflection;     /* m, free radius minus the ground's closest distance to the hub (0 if none) */
    int rim_contact;       /* 1 if the ground came within rim_radius of the hub */
    double rim_penetration;/* m, rim_radius minus the ground's closest distance (0 if none) */
    double fx_rim, fz_rim; /* N, part of fx, fz from the bottoming spring (0 if none) */
    int iterations;        /* active-set iterations of this solve */
    int cold;              /* 1 if this solve ran (or fell back to) the cold algorithm */
    int flat;              /* the closed-form path: 1 if the ground under the tyre's window
                              [x - r_f, x + r_f] was one level stretch, 2 if only the ground
                              within r_f of the hub was (other ground in the window, out of
                              reach); 0 the general path */
} bs_tire_result;

/* Solves the belt for the hub at (x_hub, z_hub) over profile p.
 * BS_EBOTTOM if the hub itself is in the ground. */
bs_status bs_tire_solve(bs_tire *t, const bs_profile *p, double x_hub, double z_hub,
                        bs_tire_result *res, bs_error *err);

/* Solves on flat ground at z = 0 with the hub at height free_radius - deflection. */
bs_status bs_tire_solve_flat(bs_tire *t, double deflection, bs_tire_result *res, bs_error *err);

/* Finds the hub height at which F_z equals load (N > 0) at x_hub, and solves
 * there. *z_hub receives the height (m). */
bs_status bs_tire_solve_load(bs_tire *t, const bs_profile *p, double x_hub, double load,
                             double *z_hub, bs_tire_result *res, bs_error *err);

/* Per-node results of the last solve, arrays of N values (valid until the next solve). */
const double *bs_tire_deflection(bs_tire *t);     /* d_i, m */
const double *bs_tire_ground_deflection(bs_tire *t); /* delta_i, m: deflection to reach the ground (0 if none) */
const double *bs_tire_contact_force(bs_tire *t);  /* g_i, N, the ground's push on node i */
const unsigned char *bs_tire_contact(bs_tire *t); /* 1 where node i is in contact */
double bs_tire_node_angle(const bs_tire *t, int i); /* phi_i, rad */
/* Position of node i after deformation (deformed = 1) or free (0), m. */
void bs_tire_node_position(bs_tire *t, int i, int deformed, double *x, double *z);

/* Pure radial tyre (K2 = 0) on flat ground, closed form (design §7):
 * F_z = k_r [2 r_f sin(theta) - 2 h theta], cos(theta) = h / r_f, h = r_f - deflection. */
double bs_tire_radial_flat_closed_form(double radial_stiffness, double free_radius, double deflection);

#ifdef __cplusplus
}
#endif
#endif
