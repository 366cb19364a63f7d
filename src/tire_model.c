/* Tyre models behind one interface: belt, point, disk, cam (tire_model.h). */
#include "bumpsim/tire_model.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "profile_internal.h"
#include "tire_internal.h"

/* Tables of the cam shape, so a cam evaluation costs no pow() per segment. */
#define CAM_PHI_N 4097    /* samples of phi(t) = (1 - t^c)^(1/c), t in [0, 1] */
#define CAM_USTAR_N 4097  /* samples of the touching point u_star / a over v = s / (1 + |s|) in [-1, 1] */

struct bs_tire_model {
    bs_tire_model_kind kind;
    bs_tire_def def;
    bs_tire *belt;       /* the belt workspace: the belt model, and F_flat for all */
    double kp;           /* N/m, linear point model (0: the curve) */
    long profile_solves, flat_solves; /* point, disk, cam (the belt counts its own) */
    /* cam geometry */
    double contact_length; /* m, 2a, the contact length that scales the cams' shift */
    double ls;           /* m, half the distance between the cams: cam_shift * a */
    double ca, cb, cc;   /* m, m, -: semi-axes and exponent */
    double *phi;         /* phi(t) */
    double *ustar;       /* u_star / a as a function of v */
};

const char *bs_tire_model_name(bs_tire_model_kind kind)
{
    switch (kind) {
    case BS_TIRE_MODEL_BELT: return "belt";
    case BS_TIRE_MODEL_POINT: return "point";
    case BS_TIRE_MODEL_DISK: return "disk";
    case BS_TIRE_MODEL_CAM: return "cam";
    }
    return "?";
}

bs_status bs_tire_model_parse(const char *name, bs_tire_model_kind *kind)
{
    for (int k = 0; k < BS_TIRE_MODEL_COUNT; k++)
        if (!strcasecmp(name, bs_tire_model_name((bs_tire_model_kind)k))) {
            *kind = (bs_tire_model_kind)k;
            return BS_OK;
        }
    return BS_EINVAL;
}

/* The cam's touching point for a road of slope s: the u maximising
 * s u + b phi(u/a), from b d/du phi = -s:
 *   t = |u|/a = (K / (1 + K))^(1/c),  K = (|s| a / b)^(c / (c - 1)),  sign(u) = sign(s). */
static double cam_touch(double s, double a, double b, double c)
{
    if (s == 0)
        return 0.0;
    double K = pow(fabs(s) * a / b, c / (c - 1.0));
    double t = isinf(K) ? 1.0 : pow(K / (1.0 + K), 1.0 / c);
    return s > 0 ? t : -t;
}

double bs_tire_model_mf_contact_length(double free_radius, double load)
{
    /* MF-Tyre 6.2 contact length, TNO_car205_60R15.tir [CONTACT_PATCH]
     * Q_RA1, Q_RA2 and VERTICAL_STIFFNESS (reference/tno_205_60R15.md):
     *   2a = 2 R0 (Q_RA2 Fz/(Cz R0) + Q_RA1 sqrt(Fz/(Cz R0))) */
    const double q_ra1 = 0.6715, q_ra2 = 0.7308, cz = 209651.5;
    if (!(load > 0))
        return 0.0;
    double zeta = load / (cz * free_radius);
    return 2.0 * free_radius * (q_ra2 * zeta + q_ra1 * sqrt(zeta));
}

bs_tire_model *bs_tire_model_create(bs_tire_model_kind kind, const bs_tire_def *def,
                                    double point_stiffness, double static_load, bs_error *err)
{
    if (bs_tire_def_validate(def, err) != BS_OK)
        return NULL;
    if (kind == BS_TIRE_MODEL_CAM && def->cam_contact_length == 0 &&
        !(isfinite(static_load) && static_load > 0)) {
        bs_error_set(err, BS_EINVAL,
                     "tire.cam_contact_length: 0 needs a static load to size the cams (got %g N)",
                     static_load);
        return NULL;
    }
    if ((unsigned)kind >= BS_TIRE_MODEL_COUNT) {
        bs_error_set(err, BS_EINVAL, "tire.model: unknown model %d", (int)kind);
        return NULL;
    }
    if (!(isfinite(point_stiffness) && point_stiffness >= 0)) {
        bs_error_set(err, BS_EINVAL, "tire.point_stiffness must be >= 0 N/m (got %g)",
                     point_stiffness);
        return NULL;
    }
    bs_tire_model *m = calloc(1, sizeof *m);
    if (!m) {
        bs_error_set(err, BS_ENOMEM, "out of memory (tyre model)");
        return NULL;
    }
    m->kind = kind;
    m->def = *def;
    m->belt = bs_tire_create(def, err);
    if (!m->belt) {
        free(m);
        return NULL;
    }
    m->kp = point_stiffness;
    const double rf = def->free_radius;
    m->contact_length = def->cam_contact_length > 0
                            ? def->cam_contact_length
                            : bs_tire_model_mf_contact_length(rf, static_load);
    m->ls = def->cam_shift * 0.5 * m->contact_length;
    m->ca = def->cam_length * rf;
    m->cb = def->cam_height * rf;
    m->cc = def->cam_order;
    if (kind == BS_TIRE_MODEL_CAM) {
        m->phi = malloc(CAM_PHI_N * sizeof *m->phi);
        m->ustar = malloc(CAM_USTAR_N * sizeof *m->ustar);
        if (!m->phi || !m->ustar) {
            bs_tire_model_free(m);
            bs_error_set(err, BS_ENOMEM, "out of memory (cam tables)");
            return NULL;
        }
        for (int i = 0; i < CAM_PHI_N; i++) {
            double t = (double)i / (CAM_PHI_N - 1);
            double r = 1.0 - pow(t, m->cc);
            m->phi[i] = r > 0 ? pow(r, 1.0 / m->cc) : 0.0;
        }
        for (int i = 0; i < CAM_USTAR_N; i++) {
            double v = -1.0 + 2.0 * i / (CAM_USTAR_N - 1);
            double s = fabs(v) < 1 ? v / (1.0 - fabs(v)) : (v > 0 ? INFINITY : -INFINITY);
            m->ustar[i] = cam_touch(s, m->ca, m->cb, m->cc);
        }
    }
    return m;
}

void bs_tire_model_free(bs_tire_model *m)
{
    if (!m)
        return;
    bs_tire_free(m->belt);
    free(m->phi);
    free(m->ustar);
    free(m);
}

bs_tire_model_kind bs_tire_model_get_kind(const bs_tire_model *m) { return m->kind; }

double bs_tire_model_flat_force(bs_tire_model *m, double deflection)
{
    if (!(deflection > 0))
        return 0.0;
    if (deflection >= m->def.free_radius)
        deflection = m->def.free_radius * (1 - 1e-12);
    bs_tire_result r;
    if (bs_tire_solve_flat(m->belt, deflection, &r, NULL) != BS_OK)
        return 0.0;
    return r.fz - r.fz_rim; /* the tyre's curve; the rim is added by the caller */
}

/* ------------------------------------------------------------ the cam */

static inline double table(const double *tab, int n, double t)
{
    double f = t * (n - 1);
    if (f <= 0)
        return tab[0];
    if (f >= n - 1)
        return tab[n - 1];
    int i = (int)f;
    double w = f - i;
    return tab[i] + w * (tab[i + 1] - tab[i]);
}

typedef struct cam_ctx {
    const bs_tire_model *m;
    double xc;    /* m, the cam's centre */
    double best;  /* m, the largest z(x') + b phi(x' - xc) so far */
} cam_ctx;

/* z(x) + b phi((x - xc)/a) on a segment: concave, so its maximum over the
 * part of the segment under the cam is the touching point clamped to it. */
static void cam_segment(double x0, double z0, double x1, double z1, void *user)
{
    cam_ctx *c = user;
    const bs_tire_model *m = c->m;
    const double a = m->ca, b = m->cb;
    double xa = x0 > c->xc - a ? x0 : c->xc - a;
    double xb = x1 < c->xc + a ? x1 : c->xc + a;
    if (xa > xb)
        return;
    double x, z;
    if (x1 == x0) { /* a vertical face: its top */
        x = x0;
        z = z0 > z1 ? z0 : z1;
    } else {
        double s = (z1 - z0) / (x1 - x0);
        double v = s / (1.0 + fabs(s));
        x = c->xc + a * table(m->ustar, CAM_USTAR_N, 0.5 * (v + 1.0));
        if (x < xa)
            x = xa;
        else if (x > xb)
            x = xb;
        z = z0 + s * (x - x0);
    }
    double g = z + b * table(m->phi, CAM_PHI_N, fabs(x - c->xc) / a);
    if (g > c->best)
        c->best = g;
}

/* Height of the lowest point of a cam centred at xc resting on the road. */
static double cam_height(const bs_tire_model *m, const bs_profile *p, double xc)
{
    cam_ctx c = {m, xc, -INFINITY};
    bs_profile_segments(p, xc - m->ca, xc + m->ca, cam_segment, &c);
    return c.best - m->cb;
}

void bs_tire_model_effective_road(bs_tire_model *m, const bs_profile *p, double x, double *w,
                                  double *slope)
{
    double zf = cam_height(m, p, x + m->ls), zr = cam_height(m, p, x - m->ls);
    *w = 0.5 * (zf + zr);
    *slope = (zf - zr) / (2.0 * m->ls);
}

/* ------------------------------------------------------------ forces */

/* The rim and its bottoming spring, from the ground's closest point. */
static void add_rim(const bs_tire_model *m, const bs_profile *p, double x, double z,
                    bs_tire_result *res)
{
    double d, cx, cz;
    const double rr = m->def.rim_radius;
    res->rim_contact = 0;
    res->rim_penetration = res->fx_rim = res->fz_rim = 0;
    if (!bs_profile_closest(p, x, z, rr, &d, &cx, &cz) || !(d < rr))
        return;
    double pen = rr - d, f = m->def.bottom_stiffness * pen;
    double ux = d > 0 ? (cx - x) / d : 0.0, uz = d > 0 ? (cz - z) / d : -1.0;
    res->rim_contact = 1;
    res->rim_penetration = pen;
    res->fx_rim = -f * ux;
    res->fz_rim = -f * uz;
    res->fx += res->fx_rim;
    res->fz += res->fz_rim;
}

static bs_status simple_force(bs_tire_model *m, const bs_profile *p, double x, double z,
                              bs_tire_result *res, bs_error *err);

bs_status bs_tire_model_force(bs_tire_model *m, const bs_profile *p, double x, double z,
                              bs_tire_result *res, bs_error *err)
{
    if (m->kind != BS_TIRE_MODEL_BELT)
        return simple_force(m, p, x, z, res, err);
    /* a tail call: the tyre counts its solves (bs_tire_solve_counts) */
    return bs_tire_solve(m->belt, p, x, z, res, err);
}

/* The point, disk and cam models. Out of line so that the belt's call
 * above sets up no frame for them. */
static __attribute__((noinline)) bs_status simple_force(bs_tire_model *m, const bs_profile *p,
                                                        double x, double z, bs_tire_result *res,
                                                        bs_error *err)
{
    const double rf = m->def.free_radius;
    if (!isfinite(z) || !isfinite(x))
        return bs_error_set(err, BS_ENUMERIC, "tyre: hub position is not finite (x %g, z %g)", x,
                            z);
    double zg = bs_profile_height(p, x);
    if (!(z > zg))
        return bs_error_set(err, BS_EBOTTOM,
                            "tyre bottomed out: the hub (x %.6g m, z %.6g m) is in the ground "
                            "(height %.6g m there)", x, z, zg);
    memset(res, 0, sizeof *res);
    /* level ground under the model's whole reach: the flat curve */
    double reach = m->kind == BS_TIRE_MODEL_CAM ? m->ls + m->ca : rf;
    double zflat;
    if (bs_profile_flat_under(p, x - reach, x + reach, &zflat)) {
        m->flat_solves++;
        res->flat = 1;
        double pen = rf - (z - zflat);
        if (pen > 0) {
            res->fz = m->kp > 0 ? m->kp * pen : bs_tire_model_flat_force(m, pen);
            res->contact_nodes = 1;
            res->deflection = pen;
        }
        add_rim(m, p, x, z, res);
        return BS_OK;
    }
    m->profile_solves++;
    switch (m->kind) {
    case BS_TIRE_MODEL_POINT: {
        double pen = rf - (z - zg);
        if (pen > 0) {
            res->fz = m->kp > 0 ? m->kp * pen : bs_tire_model_flat_force(m, pen);
            res->contact_nodes = 1;
            res->deflection = pen;
        }
        break;
    }
    case BS_TIRE_MODEL_DISK: {
        double d, cx, cz;
        if (bs_profile_closest(p, x, z, rf, &d, &cx, &cz) && d < rf) {
            double pen = rf - d, f = bs_tire_model_flat_force(m, pen);
            double ux = d > 0 ? (x - cx) / d : 0.0, uz = d > 0 ? (z - cz) / d : 1.0;
            res->fx = f * ux;
            res->fz = f * uz;
            res->contact_nodes = 1;
            res->deflection = pen;
        }
        break;
    }
    case BS_TIRE_MODEL_CAM: {
        double w, slope;
        bs_tire_model_effective_road(m, p, x, &w, &slope);
        double cb = 1.0 / sqrt(1.0 + slope * slope), sb = slope * cb;
        double pen = rf - (z - w) * cb;
        if (pen > 0) {
            double f = bs_tire_model_flat_force(m, pen);
            res->fx = -f * sb;
            res->fz = f * cb;
            res->contact_nodes = 1;
            res->deflection = pen;
        }
        break;
    }
    case BS_TIRE_MODEL_BELT:
        break;
    }
    add_rim(m, p, x, z, res);
    if (!isfinite(res->fx) || !isfinite(res->fz))
        return bs_error_set(err, BS_ENUMERIC, "tyre: the hub force is not finite at x %g m", x);
    return BS_OK;
}

bs_status bs_tire_model_static_height(bs_tire_model *m, const bs_profile *p, double x,
                                      double load, double *z, bs_error *err)
{
    const double rf = m->def.free_radius;
    double reach = m->kind == BS_TIRE_MODEL_CAM ? m->ls + m->ca : rf;
    double zg;
    if (!bs_profile_flat_under(p, x - reach, x + reach, &zg))
        return bs_error_set(err, BS_EINVAL,
                            "the vehicle must start on flat road: the tyre at x %g m already "
                            "reaches the profile (increase run.lead_in)", x);
    if (m->kind == BS_TIRE_MODEL_POINT && m->kp > 0) {
        *z = zg + rf - load / m->kp;
        return BS_OK;
    }
    /* Root of F_flat(deflection) = load (bisection on the closed-form flat
     * curve; F_z rises with deflection). */
    double lo = 0.0, hi = rf - m->def.rim_radius;
    if (bs_tire_model_flat_force(m, hi) < load)
        return bs_error_set(err, BS_EBOTTOM,
                            "tyre bottomed out: a static load of %g N needs more deflection than "
                            "the rim allows", load);
    for (int it = 0; it < 200 && hi - lo > 1e-15; it++) {
        double mid = 0.5 * (lo + hi);
        if (bs_tire_model_flat_force(m, mid) < load)
            lo = mid;
        else
            hi = mid;
    }
    double fa = bs_tire_model_flat_force(m, lo), fb = bs_tire_model_flat_force(m, hi);
    double d = fb > fa ? lo + (load - fa) * (hi - lo) / (fb - fa) : hi;
    *z = zg + rf - d;
    return BS_OK;
}

void bs_tire_model_reset(bs_tire_model *m)
{
    bs_tire_reset(m->belt);
}

void bs_tire_model_counts(const bs_tire_model *m, long *belt_solves, long *flat_solves)
{
    if (m->kind == BS_TIRE_MODEL_BELT) {
        bs_tire_solve_counts(m->belt, belt_solves, flat_solves);
        return;
    }
    *belt_solves = m->profile_solves;
    *flat_solves = m->flat_solves;
}

double bs_tire_model_point_stiffness(const bs_tire_model *m) { return m->kp; }

double bs_tire_model_flat_stiffness(bs_tire_model *m, double static_deflection)
{
    double d0 = fmax(static_deflection, 1e-4), e = 1e-4 * d0, kt = 0;
    for (int k = 1; k <= 3; k += 2) {
        double slope = (bs_tire_model_flat_force(m, k * d0 + e) -
                        bs_tire_model_flat_force(m, k * d0 - e)) / (2 * e);
        if (isfinite(slope) && slope > kt)
            kt = slope;
    }
    return kt;
}
