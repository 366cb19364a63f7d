/* The static flexible-belt tyre (design §2, paper §2.2).
 *
 * How the solve works
 * -------------------
 * 1. Ground distances. The profile segments that enter the disk of radius
 *    r_f around the hub are walked in order, and with them the node rays:
 *    each vertex inside the disk carries its ray bracket (the last ray at or
 *    before it in angle), one side test per ray passed moves it to the next
 *    vertex, and every ray passed is crossed by the segment: the exact
 *    ray-segment intersection gives a distance, and the smallest over all
 *    segments is rho_i, the first crossing. delta_i = r_f - rho_i > 0 marks
 *    a candidate. Segments outside the disk cost one distance test; a
 *    segment that passes no ray costs no division. While the rays come one
 *    after another in increasing index (a ground whose angle seen from the
 *    hub only grows, as over a smooth bump), each is crossed once and the
 *    crossings are listed as they come; otherwise the smallest distance
 *    per node is kept and the candidates gathered from it. The walk's
 *    hot loops hold (x, z) pairs in one register (v2d), each lane rounded
 *    as the scalar code. Inside a run the test for a closest point inside a
 *    segment is made only where the ends' squared distances differ by less
 *    than the longest segment's square, and only the closest distance is
 *    kept (the point itself, for the rim force's direction, by a second
 *    walk under rim contact). On level ground below the hub (beyond the
 *    profile's ends) the rays up to the end's bracket are cast directly.
 *    The runs (fan_run) have a loop of their own without calls, which
 *    keeps the list in pointers while every ray passed continues it with
 *    the next ray, and then stores only delta (the rays, consecutive, are
 *    written when asked for: fan_settle); their side tests are comparisons
 *    of the products with a (cos, -sin) ray table (the sign of a rounded sum
 *    is that of the exact one); off that path they return to a driver that
 *    casts the rays by the general code. Out of order, rho keeps per node
 *    the largest delta, which is rf minus the smallest distance (rf - r
 *    rounds monotonically in r).
 * 2. The complementarity problem. K = K1 I + k_b L is tridiagonal and
 *    cyclic, so for a given contact set A the free nodes form arcs between
 *    contact nodes, and on an arc of m free nodes with end values a and b
 *    the solution of K1 d + k_b (2 d_j - d_{j-1} - d_{j+1}) = 0 is exact:
 *      d_p = a S(m+1-p)/S(m+1) + b S(p)/S(m+1),  S(k) = sinh(k mu),
 *    cosh(mu) = 1 + K1/(2 k_b). Written with q = exp(-mu) and tables of q^k
 *    and 1 - q^k this is stable for any m. The contact force at a contact
 *    node then needs only its two neighbours, so one pass over A is
 *    O(|A|), independent of N.
 * 3. The hub force. Summing the node equations against e_i, and using
 *    e_{i-1} + e_{i+1} = 2 cos(dphi) e_i, gives
 *      sum_i d_i e_i = sum_i g_i e_i / (K1 + 2 k_b (1 - cos dphi)),
 *    so F = -K1 sum d_i e_i is a fixed multiple of the contact forces: no
 *    sum over the free nodes is needed.
 * 4. Active set. Cold: start with every candidate in contact and release
 *    nodes whose contact force is negative, one at a time, until none is. In
 *    the variables gap = d - delta (contact nodes) the problem is an LCP
 *    whose matrix (the Schur complement of K) is an M-matrix, and this is
 *    Chandrasekaran's algorithm: the released set only grows, gaps stay
 *    non-negative, and it ends at the unique solution in any order of
 *    release. A contact force depends only on the two neighbouring contact
 *    nodes, so a release recomputes two forces (a worklist over a linked
 *    list of the contact nodes): linear in the candidates. Warm: start from
 *    the previous contact set. On listed candidates it is first checked in
 *    one pass (warm_verify: every force and every free candidate, and the
 *    hub force summed on the way); a single patch whose end neighbour is
 *    inside the ground, or whose end node pulls, grows or shrinks by that
 *    node and is checked again. Otherwise each round releases negative
 *    forces as above and puts free candidates inside the ground in contact;
 *    after a few rounds without success fall back to the cold algorithm.
 *    A set that passes every check is the unique solution, and its forces
 *    and sums are computed by the same expressions in the same order
 *    whichever way it was found, so warm and cold solves agree bit for
 *    bit.
 *
 * Per-node arrays (d, delta, g, contact) are filled only when asked for.
 */
#include "bumpsim/tire.h"

#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>

#include "profile_internal.h"
#include "tire_internal.h"

#define WARM_MAX_PASSES 8

bs_tire_def bs_tire_def_default(void)
{
    bs_tire_def d;
    d.nodes = 360;
    d.free_radius = 0.3135;
    d.rim_radius = 0.1905;
    /* Calibrated at N = 360 to the flat-road load-deflection curve of
     * reference/tno_205_60R15.md (data/tno_205_60R15_flat.csv, 1 to 8 kN):
     *   bumpsim tire fit data/tno_205_60R15_flat.csv
     * gives k_r = 197935 N/m/rad and K2 = 28852.9 N, largest force error
     * 0.11 % (docs/calibration.md). */
    d.radial_stiffness = 197935.2;
    d.belt_stiffness = 28852.86;
    d.bottom_stiffness = 2.0e6;
    /* TNO_car205_60R15.tir [CONTACT_PATCH]: ELLIPS_SHIFT, ELLIPS_LENGTH,
     * ELLIPS_HEIGHT, ELLIPS_ORDER (docs/references.md) */
    d.cam_shift = 0.8328;
    d.cam_contact_length = 0.0;
    d.cam_length = 1.4634;
    d.cam_height = 0.9551;
    d.cam_order = 1.5257;
    return d;
}

static int finite_pos(double v) { return isfinite(v) && v > 0; }

bs_status bs_tire_def_validate(const bs_tire_def *d, bs_error *err)
{
    if (d->nodes < 8)
        return bs_error_set(err, BS_EINVAL, "tire.nodes must be >= 8 (got %d)", d->nodes);
    if (d->nodes > BS_TIRE_MAX_NODES)
        return bs_error_set(err, BS_EINVAL,
                            "tire.nodes must be <= %d (got %d): a belt solve's work grows about "
                            "as N^2.3 (one crossing at 20 km/h: 0.05 s with 1440 nodes, 0.65 s "
                            "with 5760, 16 s with 23040), and the results settle long before "
                            "(docs/tire-model.md)",
                            BS_TIRE_MAX_NODES, d->nodes);
    if (!finite_pos(d->free_radius))
        return bs_error_set(err, BS_EINVAL, "tire.free_radius must be > 0 m (got %g)",
                            d->free_radius);
    if (!finite_pos(d->rim_radius))
        return bs_error_set(err, BS_EINVAL, "tire.rim_radius must be > 0 m (got %g)",
                            d->rim_radius);
    if (!(d->rim_radius < d->free_radius))
        return bs_error_set(err, BS_EINVAL,
                            "tire.rim_radius must be < tire.free_radius (got %g >= %g m)",
                            d->rim_radius, d->free_radius);
    if (!finite_pos(d->radial_stiffness))
        return bs_error_set(err, BS_EINVAL,
                            "tire.radial_stiffness must be > 0 N/m/rad (got %g)",
                            d->radial_stiffness);
    if (!(isfinite(d->belt_stiffness) && d->belt_stiffness >= 0))
        return bs_error_set(err, BS_EINVAL, "tire.belt_stiffness must be >= 0 N (got %g)",
                            d->belt_stiffness);
    if (!(isfinite(d->bottom_stiffness) && d->bottom_stiffness >= 0))
        return bs_error_set(err, BS_EINVAL, "tire.bottom_stiffness must be >= 0 N/m (got %g)",
                            d->bottom_stiffness);
    if (!finite_pos(d->cam_shift))
        return bs_error_set(err, BS_EINVAL, "tire.cam_shift must be > 0 (got %g)", d->cam_shift);
    if (!(isfinite(d->cam_contact_length) && d->cam_contact_length >= 0))
        return bs_error_set(err, BS_EINVAL, "tire.cam_contact_length must be >= 0 m (got %g)",
                            d->cam_contact_length);
    if (!finite_pos(d->cam_length))
        return bs_error_set(err, BS_EINVAL, "tire.cam_length must be > 0 (got %g)", d->cam_length);
    if (!finite_pos(d->cam_height))
        return bs_error_set(err, BS_EINVAL, "tire.cam_height must be > 0 (got %g)", d->cam_height);
    if (!(isfinite(d->cam_order) && d->cam_order > 1 && d->cam_order <= 20))
        return bs_error_set(err, BS_EINVAL, "tire.cam_order must be > 1 and <= 20 (got %g)",
                            d->cam_order);
    return BS_OK;
}

/* What the flat-road solve reads for a contact run |j| <= J, in one row so
 * that one base address serves them all. The prefix sums are
 *   fc0 = sum_{|j|<=J} c_j, fp = sum_{j=-J}^{J-1} c_j,
 *   fq = sum_{j=-J}^{J-1} c_j / c_{j+1},
 * and the products and sums below are the ones flat_solve needs, rounded
 * once here exactly as they would be there. */
typedef struct flat_row {
    double c, s;  /* cos, sin of J dphi (cs[J], sn[J]) */
    double rfc0;  /* m, rf fc0 */
    double rfp;   /* m, rf fp */
    double fq;
    double fa;    /* arc_end[m] + arc_far[m], m = n - 2 J - 1: the first free node's
                     deflection per unit deflection of the run's end nodes */
    double cm, cp; /* cs[J - 1] (unused at J = 0), cs[J + 1]; also 64 bytes a row, so
                      finding row J is a shift */
} flat_row;

struct bs_tire {
    bs_tire_def def;
    int n;          /* nodes */
    double rf;      /* m, free radius */
    double dphi;    /* rad, node spacing */
    double K1;      /* N/m, per-node radial spring */
    double kb;      /* N/m, per-node belt coupling */
    double Kd;      /* N/m, K1 + 2 kb: diagonal of K */
    double fscale;  /* K1 / (K1 + 2 kb (1 - cos dphi)): hub force per contact force */
    double *sn, *cs;   /* sin phi_i, cos phi_i, i = 0..n-1 */
    double *rtab;      /* cos, sin of signed ray j at rtab[2 (j + joff)], |j| <= joff */
    double *rneg;      /* cos, -sin of the same rays (the walk's side tests as a comparison) */
    int joff;          /* n / 2 + 4 */
    int *jnode;        /* node of signed ray j at jnode[j + joff], |j| <= joff (node_of) */
    double *qpow;      /* q^k, k = 0..2n+2 */
    double *omq;       /* 1 - q^k, k = 0..2n+2 */
    /* The same values laid out for the free-candidate test in pairs
     * (list_free_inside): om2[p] = 1 - q^(2p), and reversed, rqp[s] = q^(n-s)
     * and rom2[s] = 1 - q^(2(n-s)), p, s = 0..n. */
    double *om2, *rqp, *rom2;
    double *rho;       /* m, scratch: rf minus the first-crossing distance per node, the
                          largest delta (0 = none) */

    /* Candidates of the current solve, in increasing signed index j
     * (node i = j mod n); j in (-n/2 - 1, n/2 + 1). */
    int ncand;
    int *cj;            /* signed node index */
    double *cdelta;     /* m, delta */
    double *cg;         /* N, contact force (0 if free) */
    double *cd;         /* m, deflection at the candidate */
    unsigned char *cact;/* 1 if in contact */
    int *alist;         /* scratch: positions in the candidate list of contact nodes */
    int *cprev, *cnext; /* contact nodes: positions of the previous and next contact node
                           (cyclic) while the release worklist runs */
    int *wstack;        /* release worklist (positions), at most 3 ncand entries */
    int afirst, na;     /* first contact node (candidate position, -1 if none), count */
    double *arc_end;    /* arc_end[m] = S(m)/S(m+1): an arc end's weight at its own side */
    double *arc_far;    /* arc_far[m] = S(1)/S(m+1): the far end's weight, m = 1..n-1 */

    /* Warm start: the contact nodes of the previous solve, their signed
     * indices j in increasing order (prev_list, nprev of them); prev is
     * scratch, zero between solves (prev_mark). prev_run: the set is the
     * run prev_list[0] + a and only its ends are written (prev_settle). */
    unsigned char *prev;
    int *prev_list;
    int nprev;
    int prev_run;
    int warm;
    int cact_stale;      /* cact (and cj past cj[0]) not written by the last solve
                            (warm_verify: consecutive rays from cj[0]): fill_full
                            rebuilds them from prev_list */

    /* Flat road (design §2: the answer depends on the deflection alone).
     * Over a contact run |j| <= J on flat ground, delta_j = rf - h / c_j, so
     * the force sums are prefix sums (flat_row). */
    int flat_jmax;       /* largest J the table holds (c_{J+1} > 0) */
    flat_row *frow;      /* frow[J], J = 0..flat_jmax */
    double kb2;          /* N/m, 2 kb */
    int flat_warm_J;     /* J of the last flat solve, -1 if none */
    int flat_warm_Jc;    /* its candidate half-width, -1 if none */
    int flat_pending;    /* the last solve was flat and not yet materialised (its J and Jc
                            are flat_warm_J, flat_warm_Jc) */
    double flat_h;       /* its hub height above the ground, m */
    long profile_solves, flat_solves; /* bs_tire_solve_counts */

    /* The profile searches of the last solve (bs_profile_locate_near), and
     * the profile they were on. */
    const bs_profile *hint_p;
    size_t hint[6];
    /* The ray brackets of fan_segment's last calls (ray_bracket_near): the
     * disk entry u, and v on level ground left and right of the hub. */
    int bhint[3];

    /* Last solve, for the per-node views. */
    double hx, hz;
    int full_valid;
    double *d, *delta, *g;
    unsigned char *contact;
    int *wlist;          /* scratch list of nodes written in the full arrays */
    int nw;
};

/* ---------------------------------------------------------------- setup */

static inline double arc_ratio(const bs_tire *t, int k, int m);

bs_tire *bs_tire_create(const bs_tire_def *def, bs_error *err)
{
    if (bs_tire_def_validate(def, err) != BS_OK)
        return NULL;
    bs_tire *t = calloc(1, sizeof *t);
    if (!t) {
        bs_error_set(err, BS_ENOMEM, "out of memory allocating the tyre");
        return NULL;
    }
    const int n = def->nodes;
    t->def = *def;
    t->n = n;
    t->rf = def->free_radius;
    t->dphi = 2.0 * M_PI / n;
    t->K1 = def->radial_stiffness * t->dphi;
    t->kb = def->belt_stiffness / (def->free_radius * t->dphi);
    t->Kd = t->K1 + 2.0 * t->kb;
    t->fscale = t->K1 / (t->K1 + 2.0 * t->kb * (1.0 - cos(t->dphi)));
    t->warm = 1;
    t->flat_warm_J = -1;
    t->flat_warm_Jc = -1;

    size_t nq = 2 * (size_t)n + 3;
    t->sn = malloc(n * sizeof *t->sn);
    t->cs = malloc(n * sizeof *t->cs);
    t->qpow = malloc(nq * sizeof *t->qpow);
    t->omq = malloc(nq * sizeof *t->omq);
    t->om2 = malloc(((size_t)n + 1) * sizeof *t->om2);
    t->rqp = malloc(((size_t)n + 1) * sizeof *t->rqp);
    t->rom2 = malloc(((size_t)n + 1) * sizeof *t->rom2);
    t->rho = malloc(n * sizeof *t->rho);
    t->joff = n / 2 + 4;
    /* 16-byte aligned (v2d_load_a): a whole number of pairs */
    t->rtab = aligned_alloc(16, 2 * (2 * (size_t)t->joff + 1) * sizeof *t->rtab);
    t->rneg = aligned_alloc(16, 2 * (2 * (size_t)t->joff + 1) * sizeof *t->rneg);
    t->jnode = malloc((2 * (size_t)t->joff + 1) * sizeof *t->jnode);
    /* the walk lists its crossings in cj, cdelta: at most one per ray index */
    t->cj = malloc((2 * (size_t)t->joff + 1) * sizeof *t->cj);
    t->cdelta = malloc((2 * (size_t)t->joff + 1) * sizeof *t->cdelta);
    t->cg = malloc(n * sizeof *t->cg);
    t->cd = malloc(n * sizeof *t->cd);
    t->cact = malloc(n * sizeof *t->cact);
    t->alist = malloc(n * sizeof *t->alist);
    t->cprev = malloc(n * sizeof *t->cprev);
    t->cnext = malloc(n * sizeof *t->cnext);
    t->wstack = malloc(3 * (size_t)n * sizeof *t->wstack);
    t->arc_end = malloc(n * sizeof *t->arc_end);
    t->arc_far = malloc(n * sizeof *t->arc_far);
    t->prev = calloc(n, sizeof *t->prev);
    t->prev_list = malloc(n * sizeof *t->prev_list);
    t->d = calloc(n, sizeof *t->d);
    t->delta = calloc(n, sizeof *t->delta);
    t->g = calloc(n, sizeof *t->g);
    t->contact = calloc(n, sizeof *t->contact);
    t->wlist = malloc(n * sizeof *t->wlist);
    t->flat_jmax = n / 4 - 2;
    if (t->flat_jmax < 0)
        t->flat_jmax = 0;
    t->frow = malloc((t->flat_jmax + 1) * sizeof *t->frow);
    if (!t->rtab || !t->rneg || !t->jnode || !t->frow || !t->sn || !t->cs || !t->qpow || !t->omq || !t->om2 || !t->rqp || !t->rom2 || !t->rho || !t->cj || !t->cdelta ||
        !t->cg || !t->cd || !t->cact || !t->alist || !t->cprev || !t->cnext || !t->wstack ||
        !t->arc_end || !t->arc_far || !t->prev || !t->prev_list || !t->d ||
        !t->delta || !t->g || !t->contact || !t->wlist) {
        bs_tire_free(t);
        bs_error_set(err, BS_ENOMEM, "out of memory allocating the tyre (%d nodes)", n);
        return NULL;
    }
    for (int i = 0; i < n; i++) {
        double phi = t->dphi * i;
        t->sn[i] = sin(phi);
        t->cs[i] = cos(phi);
        t->rho[i] = 0.0;
    }
    /* Exact zeros where symmetry says so keep F_x = 0 on flat road exact. */
    t->sn[0] = 0.0;
    t->cs[0] = 1.0;
    if (n % 2 == 0) {
        t->sn[n / 2] = 0.0;
        t->cs[n / 2] = -1.0;
    }
    if (n % 4 == 0) {
        t->sn[n / 4] = 1.0;
        t->cs[n / 4] = 0.0;
        t->sn[3 * n / 4] = -1.0;
        t->cs[3 * n / 4] = 0.0;
    }
    for (int i = 1; i < n / 2 + (n % 2); i++) { /* mirror: sin(-phi) = -sin(phi) */
        t->sn[n - i] = -t->sn[i];
        t->cs[n - i] = t->cs[i];
    }
    for (int j = -t->joff; j <= t->joff; j++) {
        int i = ((j % n) + n) % n;
        t->rtab[2 * (j + t->joff)] = t->cs[i];
        t->rtab[2 * (j + t->joff) + 1] = t->sn[i];
        t->rneg[2 * (j + t->joff)] = t->cs[i];
        t->rneg[2 * (j + t->joff) + 1] = -t->sn[i];
        t->jnode[j + t->joff] = i;
    }
    {
        double fc0 = 1.0, fp = 0.0, fq = 0.0;
        for (int J = 0; J <= t->flat_jmax; J++) {
            double cJ = t->cs[J];
            if (J > 0) {
                double cJm = t->cs[J - 1];
                fc0 = fc0 + 2.0 * cJ;
                fp = fp + cJ + cJm;
                fq = fq + cJ / cJm + cJm / cJ;
            }
            t->frow[J].c = cJ;
            t->frow[J].s = t->sn[J];
            t->frow[J].rfc0 = t->rf * fc0;
            t->frow[J].rfp = t->rf * fp;
            t->frow[J].fq = fq;
            t->frow[J].cm = J > 0 ? t->cs[J - 1] : 0.0;
            t->frow[J].cp = t->cs[J + 1];
        }
    }
    t->kb2 = 2.0 * t->kb;
    /* q = exp(-mu), cosh(mu) = 1 + K1 / (2 kb); q = 0 for a pure radial tyre. */
    double q, lq;
    if (t->kb > 0) {
        double beta = t->K1 / t->kb;
        double mu = acosh(1.0 + 0.5 * beta);
        q = exp(-mu);
        lq = -mu;
    } else {
        q = 0.0;
        lq = -INFINITY;
    }
    for (size_t k = 0; k < nq; k++) {
        if (q > 0) {
            t->qpow[k] = exp(lq * (double)k);
            t->omq[k] = -expm1(lq * (double)k);
        } else {
            t->qpow[k] = k == 0 ? 1.0 : 0.0;
            t->omq[k] = k == 0 ? 0.0 : 1.0;
        }
    }
    for (int k = 0; k <= n; k++) {
        t->om2[k] = t->omq[2 * k];
        t->rqp[k] = t->qpow[n - k];
        t->rom2[k] = t->omq[2 * (n - k)];
    }
    t->arc_end[0] = t->arc_far[0] = 0.0; /* unused: an arc of no free node */
    for (int m = 1; m < n; m++) {
        t->arc_end[m] = arc_ratio(t, m, m);
        t->arc_far[m] = arc_ratio(t, 1, m);
    }
    for (int J = 0; J <= t->flat_jmax; J++) {
        int m = n - 2 * J - 1;
        t->frow[J].fa = t->arc_end[m] + t->arc_far[m];
    }
    return t;
}

void bs_tire_free(bs_tire *t)
{
    if (!t)
        return;
    free(t->sn);
    free(t->cs);
    free(t->qpow);
    free(t->omq);
    free(t->om2);
    free(t->rqp);
    free(t->rom2);
    free(t->rho);
    free(t->rtab);
    free(t->rneg);
    free(t->jnode);
    free(t->cj);
    free(t->cdelta);
    free(t->cg);
    free(t->cd);
    free(t->cact);
    free(t->alist);
    free(t->cprev);
    free(t->cnext);
    free(t->wstack);
    free(t->arc_end);
    free(t->arc_far);
    free(t->prev);
    free(t->prev_list);
    free(t->d);
    free(t->delta);
    free(t->g);
    free(t->contact);
    free(t->wlist);
    free(t->frow);
    free(t);
}

const bs_tire_def *bs_tire_get_def(const bs_tire *t) { return &t->def; }

void bs_tire_solve_counts(const bs_tire *t, long *profile_solves, long *flat_solves)
{
    *profile_solves = t->profile_solves;
    *flat_solves = t->flat_solves;
}

static void flat_materialize(bs_tire *t);

void bs_tire_reset(bs_tire *t)
{
    if (t->flat_pending)
        flat_materialize(t);
    t->flat_warm_J = -1;
    t->flat_warm_Jc = -1;
    t->nprev = 0;
}

void bs_tire_set_warm_start(bs_tire *t, int on)
{
    t->warm = on ? 1 : 0;
    if (!on)
        bs_tire_reset(t);
}

/* Node index of signed index j; j is within one turn of [0, n). */
static inline int node_of(const bs_tire *t, int j)
{
    return j < 0 ? j + t->n : (j >= t->n ? j - t->n : j);
}

/* Writes prev_list in full where warm_verify wrote only a run's ends. */
static inline void prev_settle(bs_tire *t)
{
    if (t->prev_run) {
        for (int a = 1; a < t->nprev - 1; a++)
            t->prev_list[a] = t->prev_list[0] + a;
        t->prev_run = 0;
    }
}

/* Flags the previous contact nodes in prev (v = 1) or clears them (v = 0). */
static void prev_mark(bs_tire *t, unsigned char v)
{
    prev_settle(t);
    const int *jnode = t->jnode + t->joff;
    for (int k = 0; k < t->nprev; k++)
        t->prev[jnode[t->prev_list[k]]] = v;
}

/* The square root of v >= 0 (or NaN), correctly rounded as sqrt: on SSE2
 * the one instruction, without the errno branch that -fmath-errno puts
 * around sqrt. */
static inline double sqrt_nn(double v)
{
#if defined(__SSE2__) && defined(__GNUC__)
    double r;
    __asm__("sqrtsd %1, %0" : "=x"(r) : "x"(v));
    return r;
#else
    return sqrt(v);
#endif
}

static inline int floor_int(double v)
{
    int i = (int)v;
    return i - (v < (double)i);
}

static inline int ceil_int(double v)
{
    int i = (int)v;
    return i + (v > (double)i);
}

/* -------------------------------------------------- the arc closed form */

/* S(k) / S(m + 1) for 1 <= k <= m + 1, S(k) = sinh(k mu). */
static inline double arc_ratio(const bs_tire *t, int k, int m)
{
    return t->qpow[m + 1 - k] * t->omq[2 * k] / t->omq[2 * m + 2];
}

/* One pass for the current contact set: contact forces at contact nodes,
 * deflections at free candidates. Returns the number of violations (check
 * with_free = 1: negative forces and penetrating free candidates; 0: negative
 * forces only). */
static int active_pass(bs_tire *t, int with_free)
{
    const int nc = t->ncand;
    int na = 0;
    for (int k = 0; k < nc; k++)
        if (t->cact[k])
            t->alist[na++] = k;
    if (na == 0) {
        int viol = 0;
        for (int k = 0; k < nc; k++) {
            t->cg[k] = 0.0;
            t->cd[k] = 0.0;
            if (with_free && t->cdelta[k] > 0)
                viol++;
        }
        return viol;
    }
    const int n = t->n;
    const double kb = t->kb, Kd = t->Kd;
    int viol = 0;
    for (int a = 0; a < na; a++) {
        int k = t->alist[a];
        int kn = t->alist[(a + 1) % na];
        int kp = t->alist[(a + na - 1) % na];
        int j = t->cj[k];
        int jn = t->cj[kn] + (a + 1 == na ? n : 0);
        int jp = t->cj[kp] - (a == 0 ? n : 0);
        double da = t->cdelta[k];
        double dright, dleft;
        int m = jn - j - 1; /* free nodes to the right */
        if (m == 0)
            dright = t->cdelta[kn];
        else
            dright = da * t->arc_end[m] + t->cdelta[kn] * t->arc_far[m];
        m = j - jp - 1;     /* free nodes to the left */
        if (m == 0)
            dleft = t->cdelta[kp];
        else
            dleft = t->cdelta[kp] * t->arc_far[m] + da * t->arc_end[m];
        double gk = Kd * da - kb * (dleft + dright);
        t->cg[k] = gk;
        t->cd[k] = da;
        if (gk < 0)
            viol++;
    }
    if (!with_free)
        return viol;
    /* Free candidates: deflection from the arc they lie on. */
    int b = 0; /* contact nodes before candidate k */
    for (int k = 0; k < nc; k++) {
        if (t->cact[k]) {
            b++;
            continue;
        }
        t->cg[k] = 0.0;
        int kl, kr, jl, jr;
        if (b == 0) {
            kl = t->alist[na - 1];
            jl = t->cj[kl] - n;
        } else {
            kl = t->alist[b - 1];
            jl = t->cj[kl];
        }
        if (b < na) {
            kr = t->alist[b];
            jr = t->cj[kr];
        } else {
            kr = t->alist[0];
            jr = t->cj[kr] + n;
        }
        int m = jr - jl - 1;
        int p = t->cj[k] - jl;
        double dk = t->cdelta[kl] * arc_ratio(t, m + 1 - p, m) +
                    t->cdelta[kr] * arc_ratio(t, p, m);
        t->cd[k] = dk;
        if (dk < t->cdelta[k])
            viol++;
    }
    return viol;
}

/* What force_at reads, in locals (release_negative's stores to cg and
 * cact would otherwise make the compiler read each through t again). */
typedef struct lcp_view {
    const int *cj, *cnext, *cprev;
    const double *cdelta, *arc_end, *arc_far;
    double Kd, kb;
    int n;
} lcp_view;

static inline lcp_view lcp_view_of(const bs_tire *t)
{
    lcp_view v = {t->cj,      t->cnext,   t->cprev, t->cdelta, t->arc_end,
                  t->arc_far, t->Kd,      t->kb,    t->n};
    return v;
}

/* Contact force at contact node k (candidate position) from its contact
 * neighbours cprev[k], cnext[k]: the same sums as active_pass. */
static inline double force_at(const lcp_view *v, int k)
{
    const int kn = v->cnext[k], kp = v->cprev[k];
    const int j = v->cj[k];
    const int jn = v->cj[kn] + (kn <= k ? v->n : 0);
    const int jp = v->cj[kp] - (kp >= k ? v->n : 0);
    const double da = v->cdelta[k];
    double dright, dleft;
    int m = jn - j - 1; /* free nodes to the right */
    if (m == 0)
        dright = v->cdelta[kn];
    else
        dright = da * v->arc_end[m] + v->cdelta[kn] * v->arc_far[m];
    m = j - jp - 1;     /* free nodes to the left */
    if (m == 0)
        dleft = v->cdelta[kp];
    else
        dleft = v->cdelta[kp] * v->arc_far[m] + da * v->arc_end[m];
    return v->Kd * da - v->kb * (dleft + dright);
}

/* Links the contact nodes of cact into the cyclic list cprev/cnext, in
 * candidate order from t->afirst; t->na of them. */
static void link_contacts(bs_tire *t)
{
    const int nc = t->ncand;
    const unsigned char *cact = t->cact;
    int *cnext = t->cnext, *cprev = t->cprev;
    int na = 0, first = -1, last = -1;
    for (int k = 0; k < nc; k++)
        if (cact[k]) {
            if (last >= 0)
                cnext[last] = k;
            else
                first = k;
            cprev[k] = last;
            last = k;
            na++;
        }
    if (na > 0) {
        cnext[last] = first;
        cprev[first] = last;
    }
    t->afirst = first;
    t->na = na;
}

/* For the linked contact set: computes the contact forces and releases
 * negative ones one at a time, recomputing only the two neighbours of a
 * released node (releasing a node lengthens its neighbours' free arcs, so
 * their forces can only fall). Linear in the contact nodes. Started from a
 * superset of the solution's contact set it ends at that set
 * (Chandrasekaran: a node with a negative force in a superset is not in the
 * solution, and the free gaps stay >= 0). */
static void release_negative(bs_tire *t)
{
    if (t->na == 0)
        return;
    const lcp_view v = lcp_view_of(t);
    int *cnext = t->cnext, *cprev = t->cprev, *wstack = t->wstack;
    double *cg = t->cg;
    unsigned char *cact = t->cact;
    int na = t->na, afirst = t->afirst;
    int top = 0;
    int k = afirst;
    do {
        double g = force_at(&v, k);
        cg[k] = g;
        if (g < 0)
            wstack[top++] = k;
        k = cnext[k];
    } while (k != afirst);
    while (top > 0) {
        k = wstack[--top];
        if (!cact[k])
            continue;
        double g = force_at(&v, k);
        cg[k] = g;
        if (!(g < 0))
            continue;
        cact[k] = 0;
        cg[k] = 0.0;
        if (--na == 0) {
            afirst = -1;
            break;
        }
        int kp = cprev[k], kn = cnext[k];
        cnext[kp] = kn;
        cprev[kn] = kp;
        if (k == afirst)
            afirst = kn;
        if ((cg[kp] = force_at(&v, kp)) < 0)
            wstack[top++] = kp;
        if (kn != kp && (cg[kn] = force_at(&v, kn)) < 0)
            wstack[top++] = kn;
    }
    t->na = na;
    t->afirst = afirst;
}

/* Free candidates of the linked contact set: how many are inside the ground
 * (their deflection on the free arc they lie on below delta) and, if grow,
 * puts those in contact (the list is then stale). Arc by arc, one division
 * an arc. */
static int check_free(bs_tire *t, int grow)
{
    const int nc = t->ncand, n = t->n;
    int viol = 0;
    if (t->na == 0) {
        for (int k = 0; k < nc; k++)
            if (t->cdelta[k] > 0) {
                viol++;
                if (grow)
                    t->cact[k] = 1;
            }
        return viol;
    }
    const double *qp = t->qpow, *om = t->omq, *cdelta = t->cdelta;
    const int *cj = t->cj, *cnext = t->cnext;
    unsigned char *cact = t->cact;
    const int afirst = t->afirst;
    int k = afirst;
    do {
        const int kn = cnext[k];
        /* free candidates k + 1 .. kn - 1, cyclically */
        int f = k + 1 < nc ? k + 1 : 0;
        if (f != kn) {
            const int j = cj[k];
            const int jn = cj[kn] + (kn <= k ? n : 0);
            const int m = jn - j - 1;
            const double a = cdelta[k], b = cdelta[kn];
            const double inv = 1.0 / om[2 * m + 2];
            for (; f != kn; f = f + 1 < nc ? f + 1 : 0) {
                int p = cj[f] - j + (f < k ? n : 0); /* 1..m */
                /* d_p = a S(m+1-p)/S(m+1) + b S(p)/S(m+1) */
                double dk = (a * qp[p] * om[2 * (m + 1 - p)] + b * qp[m + 1 - p] * om[2 * p]) *
                            inv;
                if (dk < cdelta[f]) {
                    viol++;
                    if (grow)
                        cact[f] = 1;
                }
            }
        }
        k = kn;
    } while (k != afirst);
    return viol;
}

/* Runs the active-set solve on the gathered candidates, warm from the
 * contact flags in cact (gather and the flat path set them from the last
 * solve): release negative forces, put the free candidates inside the
 * ground in contact, and repeat until neither happens; after
 * WARM_MAX_PASSES rounds, or with no warm start, the cold algorithm (every
 * candidate in contact, then release). Every round is linear in the
 * candidates, so the solve is, whatever the node count. */
static void solve_lcp(bs_tire *t, bs_tire_result *res, int linked)
{
    int passes = 0, cold = 1;
    const int nc = t->ncand;
    if (t->warm && t->nprev > 0) {
        if (!linked)
            link_contacts(t);
        if (t->na > 0) {
            cold = 0;
            for (;;) {
                passes++;
                release_negative(t);
                if (check_free(t, passes < WARM_MAX_PASSES) == 0)
                    break;
                if (passes >= WARM_MAX_PASSES) {
                    cold = 1;
                    break;
                }
                link_contacts(t);
            }
        }
    }
    if (cold) {
        for (int k = 0; k < nc; k++)
            t->cact[k] = 1;
        link_contacts(t);
        release_negative(t);
        passes++;
    }
    /* Remember the contact set; sum the hub force (in candidate order).
     * The arrays in locals, as in gather. */
    int *prev_list = t->prev_list, nprev = 0;
    double sx = 0.0, sz = 0.0;
    double clen = 0.0;
    double px = 0, pz = 0; /* ground point of the previous contact node */
    if (t->na > 0) {
        const int *jnode = t->jnode + t->joff, *cj = t->cj, *cnext = t->cnext;
        const double *cg = t->cg, *cdelta = t->cdelta, *sn = t->sn, *cs = t->cs;
        const double rf = t->rf, dphi = t->dphi;
        const int afirst = t->afirst;
        int k = afirst, kprev = -2;
        do {
            int i = jnode[cj[k]];
            prev_list[nprev++] = cj[k];
            double g = cg[k];
            sx += g * sn[i];
            sz += g * cs[i];
            double r = rf - cdelta[k];
            double x = r * sn[i], z = -r * cs[i];
            if (kprev == k - 1 && cj[k] == cj[k - 1] + 1)
                clen += sqrt_nn((x - px) * (x - px) + (z - pz) * (z - pz));
            else
                clen += r * dphi; /* a new patch: one node spacing */
            kprev = k;
            px = x;
            pz = z;
            k = cnext[k];
        } while (k != afirst);
    }
    t->nprev = nprev;
    t->prev_run = 0;
    res->fx = -t->fscale * sx;
    res->fz = t->fscale * sz;
    res->contact_nodes = t->na;
    res->contact_length = clen;
    res->iterations = passes;
    res->cold = cold;
    res->flat = 0;
    t->full_valid = 0;
    t->cact_stale = 0;
}

/* ------------------------------------------------------ ground distances */

/* atan2(y, x) to within 1.2e-5 rad (Abramowitz & Stegun 4.4.47 on [0, 1]). */
static inline double atan2_fast(double y, double x)
{
    double ax = fabs(x), ay = fabs(y);
    double mx = ax > ay ? ax : ay, mn = ax > ay ? ay : ax;
    if (mx == 0.0)
        return 0.0;
    double a = mn / mx, s = a * a;
    double r = a * (0.9998660 + s * (-0.3302995 + s * (0.1801410 + s * (-0.0851330 + s * 0.0208351))));
    if (ay > ax)
        r = M_PI_2 - r;
    if (x < 0)
        r = M_PI - r;
    return y < 0 ? -r : r;
}

/* Two doubles in one register (GCC and Clang vector extensions): x86-64's
 * SSE2 works on both at once with the scalar operations' IEEE rounding. */
typedef double v2d __attribute__((vector_size(16)));
typedef long long v2l __attribute__((vector_size(16))); /* a v2d comparison: -1 true, 0 false */

/* Bit 0 set if lane 0 of a comparison is true, bit 1 if lane 1 is. */
static inline int v2l_mask(v2l c)
{
#if defined(__SSE2__) && defined(__GNUC__)
    return __builtin_ia32_movmskpd((v2d)c);
#else
    return (c[0] ? 1 : 0) | (c[1] ? 2 : 0);
#endif
}

static inline v2d v2d_load(const double *a)
{
    v2d v;
    memcpy(&v, a, sizeof v);
    return v;
}

/* The same from a 16-byte aligned address (a pair of the ray tables, which
 * are allocated so), which the compiler may fold into the operation. */
static inline v2d v2d_load_a(const double *a)
{
    v2d v;
    memcpy(&v, __builtin_assume_aligned(a, 16), sizeof v);
    return v;
}

typedef struct fan {
    double rmin2;     /* squared closest distance of the ground to the hub (inside the disk) */
    double cx, cz;    /* closest ground point relative to the hub */
    double lx, lz;    /* end of the last segment, if it was inside the disk */
    int lj;           /* its ray bracket (ray_bracket) */
    /* The accepted crossings (0 < r < rf). While they come in increasing ray
     * index (mono), each ray is crossed once and they are listed in walk
     * order: the ray in t->cj, delta = rf - r in t->cdelta, nc of them, the
     * last ray lastj. Otherwise (a ray crossed again, the walk turning back
     * in angle) the largest delta per node (that of the smallest distance)
     * is kept in t->rho over the rays jmin..jmax, and lastj = INT_MAX. */
    int mono, nc, lastj;
    int jmin, jmax;
    /* A run's fast path lists consecutive rays storing only delta: their
     * entries ha .. hb - 1 hold ray hbase + k, not yet written in t->cj
     * (fan_settle writes them; a warm start that succeeds needs none). */
    int ha, hb, hbase;
} fan;

/* sin(theta_p - theta_j) |p| for the point p = (x, z) relative to the hub and
 * node ray j (theta measured from straight down, toward +x): > 0 if p lies
 * beyond ray j in the direction of increasing j, < 0 before it. */
static inline double ray_side(const bs_tire *t, int j, double x, double z)
{
    const double *r = t->rtab + 2 * (j + t->joff);
    return x * r[0] + z * r[1];
}

/* Ray bracket of p: the signed index j with theta_j <= theta_p < theta_j+1
 * (ray_side(j) >= 0 > ray_side(j + 1)), from an approximate angle. */
static int ray_bracket(const bs_tire *t, double x, double z)
{
    int j = floor_int(atan2_fast(x, -z) / t->dphi);
    while (ray_side(t, j + 1, x, z) >= 0)
        j++;
    while (ray_side(t, j, x, z) < 0)
        j--;
    return j;
}

/* ray_bracket from a guess *hint (receiving the answer): below the hub (z <
 * 0) the bracket is within the signed rays |j| <= n/4 + 1, where
 * ray_side(j, p) changes from >= 0 to < 0 at one j only (the other change,
 * half a turn away, goes the other way), so a guess that passes the two
 * side tests is ray_bracket's answer. */
static int ray_bracket_near(const bs_tire *t, double x, double z, int *hint)
{
    const int j = *hint, jq = t->n / 4 + 1;
    if (z < 0 && j >= -jq && j <= jq && ray_side(t, j, x, z) >= 0 && ray_side(t, j + 1, x, z) < 0)
        return j;
    return *hint = ray_bracket(t, x, z);
}

/* Writes the rays of entries from .. nc - 1 (consecutive, nc - 1 is ray
 * lastj) in cj. */
static __attribute__((noinline)) void cj_fill(int *cj, int from, int nc, int lastj)
{
    if (from >= nc)
        return; /* (lastj may be INT_MIN or INT_MAX then) */
    const int base = lastj - (nc - 1);
    for (int k = from; k < nc; k++)
        cj[k] = base + k;
}

/* Writes the rays the runs left out of t->cj (fan: ha, hb). */
static inline void fan_settle(bs_tire *t, fan *f)
{
    if (f->hb > f->ha) {
        cj_fill(t->cj, f->ha, f->hb, f->hbase + f->hb - 1);
        f->ha = f->hb = 0;
    }
}

/* The largest delta = rf - r per node in rho (the crossings out of order):
 * rf - r rounds monotonically in r, so this is rf - r of the smallest
 * distance, as a minimum over the distances would give. */
static inline void rho_keep(bs_tire *t, fan *f, int j, double dl)
{
    int i = t->jnode[j + t->joff];
    if (dl > t->rho[i])
        t->rho[i] = dl;
    if (j < f->jmin)
        f->jmin = j;
    if (j > f->jmax)
        f->jmax = j;
}

/* An accepted crossing (0 < r < rf, dl = rf - r) of ray j that does not
 * continue the list (j <= lastj): the listed crossings move to rho, and so
 * do all later ones. */
static void fan_keep(bs_tire *t, fan *f, int j, double dl)
{
    fan_settle(t, f);
    if (f->mono) {
        f->mono = 0;
        f->lastj = INT_MAX;
        f->jmin = INT_MAX;
        f->jmax = INT_MIN;
        for (int k = 0; k < f->nc; k++)
            rho_keep(t, f, t->cj[k], t->cdelta[k]);
        f->nc = 0;
    }
    rho_keep(t, f, j, dl);
}

/* Ray j meets the ground at distance r: keep the first crossing. */
static inline void ray_hit(bs_tire *t, fan *f, int j, double r)
{
    if (!(r > 0 && r < t->rf))
        return;
    if (j > f->lastj) {
        t->cj[f->nc] = j;
        t->cdelta[f->nc] = t->rf - r;
        f->nc++;
        f->lastj = j;
    } else {
        fan_keep(t, f, j, t->rf - r);
    }
}

/* Ray j crosses the line through p with direction w (the walk has found
 * the crossing inside the segment): r = cross(p, w) / cross(e_j, w), with
 * cpw = cross(p, w) = px wz - pz wx. A ray parallel to the line (cross(e_j,
 * w) = 0) gives an infinite or NaN r, which ray_hit refuses. */
static inline void ray_cross(bs_tire *t, fan *f, int j, double cpw, double wx, double wz)
{
    const double *rt = t->rtab + 2 * (j + t->joff);
    double cew = rt[1] * wz + rt[0] * wx; /* e = (sin, -cos) */
    ray_hit(t, f, j, cpw / cew);
}

/* Casts the node rays that segment (p, q) (relative to the hub) meets: the
 * part inside the disk |.| <= rf is walked from ray to ray, each step one
 * side test, so a segment that no ray crosses costs no division. */
static void fan_segment(bs_tire *t, fan *f, double px, double pz, double qx, double qz)
{
    const double rf2 = t->rf * t->rf;
    double wx = qx - px, wz = qz - pz;
    double ww = wx * wx + wz * wz;
    if (ww == 0.0)
        return;
    /* Closest point of the segment to the hub, without a division unless
     * the segment can enter the disk |p + s w| <= rf. */
    double pw = px * wx + pz * wz;
    double pp = px * px + pz * pz;
    double qq = qx * qx + qz * qz;
    double c2;
    double sc;
    if (pw >= 0) {
        if (pp >= rf2)
            return;
        sc = 0;
        c2 = pp;
    } else if (pw <= -ww) {
        if (qq >= rf2)
            return;
        sc = 1;
        c2 = qq;
    } else {
        double num = pp * ww - pw * pw; /* c2 * ww */
        if (num >= rf2 * ww)
            return;
        sc = -pw / ww;
        c2 = num / ww;
    }
    if (c2 < f->rmin2) {
        f->rmin2 = c2;
        f->cx = px + sc * wx;
        f->cz = pz + sc * wz;
    }
    /* Clip to the disk: u -> v. */
    double ux = px, uz = pz, vx = qx, vz = qz;
    int j;
    if (pp <= rf2) {
        j = (px == f->lx && pz == f->lz) ? f->lj : ray_bracket(t, px, pz);
    } else {
        double disc = pw * pw - ww * (pp - rf2);
        double s0 = (-pw - sqrt(disc > 0 ? disc : 0.0)) / ww;
        ux = px + s0 * wx;
        uz = pz + s0 * wz;
        j = ray_bracket_near(t, ux, uz, &t->bhint[0]);
    }
    if (qq > rf2) {
        double disc = pw * pw - ww * (pp - rf2);
        double s1 = (-pw + sqrt(disc > 0 ? disc : 0.0)) / ww;
        vx = px + s1 * wx;
        vz = pz + s1 * wz;
    }
    const double cpw = px * wz - pz * wx;
    /* Walk to v's bracket, casting every ray passed: going up, ray j + 1 is
     * past u (ray_side(j + 1, u) < 0) and reached by v when
     * ray_side(j + 1, v) >= 0; going down, ray j is not past u and past v. */
    double dv = ray_side(t, j + 1, vx, vz);
    if (dv >= 0 && wz == 0 && pz < 0 && j >= f->lastj) {
        /* Level ground below the hub (the flat beyond the profile's ends),
         * every ray passed continuing the list: cross(e_j, w) = s wz + c wx
         * is c wx (s wz = +-0 adds nothing to a nonzero c wx; if c wx is 0,
         * r is infinite or NaN either way and refused), and the last ray
         * passed is v's bracket: the side tests ray_side(j + 1, v) >= 0 of
         * the walk change sign once, within a quarter turn of v, where
         * ray_bracket finds the same change. */
        const double *rt = t->rtab + 2 * t->joff, rf = t->rf;
        int *cj = t->cj;
        double *cd = t->cdelta;
        int nc = f->nc, lastj = f->lastj;
        const int jend = ray_bracket_near(t, vx, vz, &t->bhint[vx > 0 ? 2 : 1]);
        while (j < jend) {
            j++;
            double r = cpw / (rt[2 * j] * wx);
            if (r > 0 && r < rf) {
                cj[nc] = j;
                cd[nc] = rf - r;
                nc++;
                lastj = j;
            }
        }
        f->nc = nc;
        f->lastj = lastj;
    } else if (dv >= 0) {
        /* ray_cross and ray_hit, the arrays in locals */
        const double *rt = t->rtab + 2 * t->joff, rf = t->rf;
        int *cj = t->cj;
        double *cd = t->cdelta;
        int nc = f->nc, lastj = f->lastj;
        /* in pairs (v2d, as the run): the same values */
        const v2d w = {wx, wz}, v = {vx, vz};
        v2d rj = v2d_load(rt + 2 * j + 2), d;
        do {
            j++;
            const v2d ce = w * rj; /* (c wx, s wz) of ray j */
            double r = cpw / (ce[1] + ce[0]);
            if (r > 0 && r < rf) {
                if (j > lastj) {
                    cj[nc] = j;
                    cd[nc] = rf - r;
                    nc++;
                    lastj = j;
                } else {
                    f->nc = nc;
                    fan_keep(t, f, j, rf - r);
                    nc = f->nc;
                    lastj = f->lastj;
                }
            }
            rj = v2d_load(rt + 2 * j + 2);
            d = v * rj;
        } while ((dv = d[0] + d[1]) >= 0);
        f->nc = nc;
        f->lastj = lastj;
    } else {
        while ((dv = ray_side(t, j, vx, vz)) < 0) {
            ray_cross(t, f, j, cpw, wx, wz);
            j--;
        }
        if (dv == 0) /* v exactly on ray j (a turning point in angle) */
            ray_hit(t, f, j,
                    vx * t->rtab[2 * (j + t->joff) + 1] - vz * t->rtab[2 * (j + t->joff)]);
    }
    if (qq <= rf2) {
        f->lx = qx;
        f->lz = qz;
        f->lj = j;
    }
}

/* The run's ray walk off its fast path (below): the segment from p to q =
 * p + w inside the disk passes ray j + 1 (q.r_{j+1} >= 0) but ray j + 1 does
 * not continue the list; casts the rays it passes and returns q's bracket. */
static __attribute__((noinline)) int fan_walk_up(bs_tire *t, fan *f, int j, double cpw, v2d w,
                                                 v2d vq)
{
    const double *rt = t->rtab + 2 * t->joff;
    v2d r1 = v2d_load(rt + 2 * j + 2), dvv;
    do {
        j++;
        const v2d ce = w * r1;
        ray_hit(t, f, j, cpw / (ce[1] + ce[0]));
        r1 = v2d_load(rt + 2 * j + 2);
        dvv = vq * r1;
    } while (dvv[0] + dvv[1] >= 0);
    return j;
}

/* The same going down: q is not past ray j (q.r_j <= 0, the ground turning
 * back in angle); casts the rays it passes and returns q's bracket. */
static __attribute__((noinline)) int fan_walk_down(bs_tire *t, fan *f, int j, v2d vp, v2d vq)
{
    const double *rt = t->rtab + 2 * t->joff;
    const double qx = vq[0], qz = vq[1], px = vp[0], pz = vp[1];
    const double wx = qx - px, wz = qz - pz;
    double dv = qx * rt[2 * j] + qz * rt[2 * j + 1];
    if (dv < 0) {
        const double cpw = px * wz - pz * wx;
        do {
            ray_cross(t, f, j, cpw, wx, wz);
            j--;
        } while ((dv = qx * rt[2 * j] + qz * rt[2 * j + 1]) < 0);
    }
    if (dv == 0) /* q exactly on ray j */
        ray_hit(t, f, j, qx * rt[2 * j + 1] - qz * rt[2 * j]);
    return j;
}

/* The state of a run of fan_polyline between the calls of fan_run (below):
 * the next vertex, the last two (relative to the hub), |q|^2, the closest
 * distance so far and where (track), the ray bracket j of q, the list (nc
 * entries, the last ray lastj, entries from cjn on not yet in t->cj: their
 * rays are consecutive up to lastj), and the segment's w and cpw for
 * fan_walk_up. */
typedef struct fan_run_state {
    const double *vk;
    v2d vq, vp, w;
    double pp, rmin2, cpw;
    size_t best;
    int j, nc, lastj, cjn;
} fan_run_state;

/* Walks the vertices of a run from st->vk while they stay inside the disk:
 * the closest-point test and the ray walk, no clipping, no angle, no call
 * (so the loop has the registers to itself). Returns 0 at a vertex outside
 * the disk or at vend (st->vk there), else stops at the vertex st->vk whose
 * rays leave the fast path: 1 for fan_walk_up (q passes ray j + 1, which
 * does not continue the list or is refused), 2 for fan_walk_down (q is not
 * past ray j); the caller casts them and calls again from the next vertex. */
static inline __attribute__((always_inline)) int
fan_run(const bs_tire *t, fan_run_state *st, const double *XZ, const double *vend, v2d hub,
        double wskip, int track)
{
    const double rf = t->rf, rf2 = rf * rf;
    /* rt[2 j] = cos, rt[2 j + 1] = -sin of ray j: the side test x c + z s >=
     * 0 of a point (x, z) is the comparison x c >= z (-s) of the same
     * products (the sign of a rounded sum is that of the exact one), and
     * cross(e_j, w) = s wz + c wx is c wx - (-s) wz, the same sum */
    const double *rt = t->rneg + 2 * t->joff;
    double *cd = t->cdelta;
    /* The list in pointers: rp at ray j + 1, dp at the next entry, lrp at
     * ray lastj + 1 (NULL while lastj is INT_MIN, no entry yet, or INT_MAX,
     * not mono). While rp == lrp every ray passed continues the list with
     * the next ray and only its delta is stored. */
    const double *rp = rt + 2 * st->j + 2;
    double *dp = cd + st->nc;
    const int lastj0 = st->lastj;
    const double *lrp = lastj0 != INT_MIN && lastj0 != INT_MAX ? rt + 2 * lastj0 + 2 : NULL;
    double rmin2 = st->rmin2, pp = st->pp;
    size_t best = st->best;
    v2d vq = st->vq, vp = st->vp, w = st->w;
    double cpw = 0;
    v2d r1 = v2d_load(rp); /* ray j + 1 (c, -s) */
    const double *vk = st->vk;
    int why = 0;
    /* The run with (x, z) pairs in one register (v2d): each pair of
     * products is rounded as the scalar products are, and each sum of two
     * is the same sum, so every value is the scalar one bit for bit. */
    for (; vk != vend; vk += 2) {
        vp = vq;
        vq = v2d_load(vk) - hub;
        const v2d q2v = vq * vq;
        double qq = q2v[0] + q2v[1];
        if (!(qq <= rf2))
            break;
        w = vq - vp;
        /* closest point: q, or inside the segment (p was seen already) */
        if (track) {
            if (qq < rmin2) {
                rmin2 = qq;
                best = (size_t)(vk - XZ);
            }
        } else {
            rmin2 = rmin2 < qq ? rmin2 : qq; /* the same: qq is not NaN */
        }
        /* inside the segment only if -ww < p.w < 0, so (qq - pp = 2 p.w
         * + ww) only if |qq - pp| < ww <= wskip */
        if (fabs(qq - pp) < wskip) {
            const v2d pwv = vp * w;
            double pw = pwv[0] + pwv[1];
            if (pw < 0) {
                const v2d wwv = w * w;
                double ww = wwv[0] + wwv[1];
                if (pw > -ww) {
                    double num = pp * ww - pw * pw;
                    if (num < rmin2 * ww) {
                        rmin2 = num / ww;
                        if (track)
                            best = (size_t)(vk - XZ) - 1;
                    }
                }
            }
        }
        pp = qq;
        v2d dvv = vq * r1;
        if (dvv[0] >= dvv[1]) { /* q . (c, s) >= 0: q passes ray j + 1 */
            /* cpw = px wz - pz wx */
            const v2d cp = vp * (v2d){w[1], w[0]};
            cpw = cp[0] - cp[1];
            if (rp != lrp) {
                why = 1;
                break;
            }
            /* every ray passed continues the list (ray_hit, inline); a
             * refused crossing leaves this path (fan_walk_up casts that
             * ray again, refuses it again and goes on) */
            for (;;) {
                /* cross(e_j, w) = s wz + c wx, with r1 = (c, -s) */
                const v2d ce = w * r1;
                const double r = cpw / (ce[0] - ce[1]);
                if (!(r > 0 && r < rf)) {
                    why = 1;
                    break;
                }
                *dp++ = rf - r;
                rp += 2;
                r1 = v2d_load(rp);
                dvv = vq * r1;
                if (!(dvv[0] >= dvv[1]))
                    break;
            }
            lrp = rp;
            if (why)
                break;
        } else {
            const v2d d0 = vq * v2d_load_a(rp - 2); /* q . (c, s) <= 0 for ray j */
            if (d0[0] <= d0[1]) {
                why = 2;
                break;
            }
        }
    }
    st->vk = vk;
    st->vq = vq;
    st->vp = vp;
    st->w = w;
    st->cpw = cpw;
    st->pp = pp;
    st->rmin2 = rmin2;
    st->best = best;
    st->j = (int)((rp - rt) / 2) - 1;
    st->nc = (int)(dp - cd);
    if (lrp)
        st->lastj = (int)((lrp - rt) / 2) - 1;
    return why;
}

static __attribute__((noinline)) int fan_run0(const bs_tire *t, fan_run_state *st,
                                              const double *XZ, const double *vend, v2d hub,
                                              double wskip)
{
    return fan_run(t, st, XZ, vend, hub, wskip, 0);
}

static __attribute__((noinline)) int fan_run1(const bs_tire *t, fan_run_state *st,
                                              const double *XZ, const double *vend, v2d hub,
                                              double wskip)
{
    return fan_run(t, st, XZ, vend, hub, wskip, 1);
}

/* A run of fan_polyline: q = (qx, qz) (relative to the hub), the end of
 * segment k - 1, is inside the disk with its bracket in f->lj; walks the
 * segments from k on while their ends stay inside (fan_run, and
 * fan_walk_up and fan_walk_down where it leaves its fast path). Returns the
 * index k of the vertex after the last one looked at and sets pq to the
 * last segment's ends (p, q): q is outside the disk if k <= k1 (the segment
 * leaving it). */
static inline __attribute__((always_inline)) size_t
fan_run_all(bs_tire *t, fan *f, const double *X, const double *Z, const double *XZ,
            double wskip, size_t k, size_t k1, double xh, double zh, double qx, double qz,
            double *pq, int track)
{
    fan_settle(t, f); /* one gap in cj at a time */
    const v2d hub = {xh, zh};
    fan_run_state st;
    st.vk = XZ + 2 * (k + 1); /* segment k from vertex k to vertex k + 1 */
    st.vq = st.vp = (v2d){qx, qz};
    st.w = (v2d){0, 0};
    st.pp = qx * qx + qz * qz;
    st.rmin2 = f->rmin2;
    /* the closest point found in this run: 2 v for vertex v, 2 k + 1
     * inside segment k (its coordinates worked out after the run, by the
     * same expressions); kept only if track (f->cx, f->cz are otherwise
     * left stale by the run: only rmin2 is kept) */
    st.best = SIZE_MAX;
    st.j = f->lj;
    st.nc = st.cjn = f->nc;
    st.lastj = f->lastj;
    const double *const vend = XZ + 2 * (k1 + 1);
    int why;
    while ((why = track ? fan_run1(t, &st, XZ, vend, hub, wskip)
                        : fan_run0(t, &st, XZ, vend, hub, wskip)) != 0) {
        cj_fill(t->cj, st.cjn, st.nc, st.lastj);
        f->nc = st.nc;
        f->lastj = st.lastj;
        st.j = why == 1 ? fan_walk_up(t, f, st.j, st.cpw, st.w, st.vq)
                        : fan_walk_down(t, f, st.j, st.vp, st.vq);
        st.nc = st.cjn = f->nc;
        st.lastj = f->lastj;
        st.vk += 2;
    }
    const int nc = st.nc, lastj = st.lastj;
    if (nc > st.cjn) {
        f->ha = st.cjn;
        f->hb = nc;
        f->hbase = lastj - (nc - 1);
    }
    k = (size_t)(st.vk - XZ) / 2 - 1;
    const double px = st.vp[0], pz = st.vp[1];
    qx = st.vq[0];
    qz = st.vq[1];
    pq[0] = px;
    pq[1] = pz;
    pq[2] = qx;
    pq[3] = qz;
    f->rmin2 = st.rmin2;
    const size_t best = st.best;
    if (track && best != SIZE_MAX) {
        const size_t v = best / 2;
        if (best % 2 == 0) {
            f->cx = X[v] - xh;
            f->cz = Z[v] - zh;
        } else {
            double ax = X[v] - xh, az = Z[v] - zh;
            double wx = (X[v + 1] - xh) - ax, wz = (Z[v + 1] - zh) - az;
            double ww = wx * wx + wz * wz, pw = ax * wx + az * wz;
            double sc = -pw / ww;
            f->cx = ax + sc * wx;
            f->cz = az + sc * wz;
        }
    }
    f->nc = nc;
    f->lastj = lastj;
    f->lj = st.j;
    /* the point whose bracket j is: q, or p if the run stopped at a q
     * outside the disk */
    f->lx = k < k1 ? px : qx;
    f->lz = k < k1 ? pz : qz;
    return k;
}


/* Segments k0 .. k1 - 1 of the polyline (X, Z; XZ the same as pairs), the
 * hub at (xh, zh). A run
 * of segments inside the disk, continuing one another, takes the short path:
 * the closest-point test and the ray walk, no clipping, no angle. */
static inline __attribute__((always_inline)) void
fan_polyline(bs_tire *t, fan *f, const double *X, const double *Z, const double *XZ,
             double len2_max, size_t k0, size_t k1, double xh, double zh, int track)
{
    const double rf = t->rf, rf2 = rf * rf;
    /* A segment's closest point to the hub lies inside it only if -ww < p.w
     * < 0 (w = q - p), so only if |qq - pp| = |2 p.w + ww| < ww, with ww at
     * most the profile's largest squared segment length. The computed qq,
     * pp, p.w and ww differ from the exact ones by a few units in the last
     * place of (rf + |w|)^2; the margin 1e-12 (rf^2 + ww) covers that many
     * times over, so the test skips only segments the exact one would. */
    const double wskip = len2_max + 1e-12 * (rf2 + len2_max);
    /* A segment (w = q - p, ww <= len2_max) whose ends are both farther
     * than sqrt(far2) from the hub misses the disk: where its closest point
     * lies inside it, |p.w| + |q.w| = ww, so its squared distance pp -
     * (p.w)^2 / ww = qq - (q.w)^2 / ww is at least min(pp, qq) - ww / 4.
     * The margin 1e-9 (rf^2 + len2_max) is far beyond the rounding of pp,
     * qq and ww (and of fan_segment's own test, which would return at once
     * for such a segment). */
    const double far2 = rf2 + 0.25 * len2_max + 1e-9 * (rf2 + len2_max);
    size_t k = k0;
    /* vertex k relative to the hub, carried from one segment to the next */
    double px = X[k] - xh, pz = Z[k] - zh;
    double pp = px * px + pz * pz;
    while (k < k1) {
        double qx = X[k + 1] - xh, qz = Z[k + 1] - zh;
        double q2 = qx * qx + qz * qz;
        k++;
        if (!(q2 <= rf2)) {
            /* q outside the disk: the segment misses it if p is outside too
             * and the closest point is an end (fan_segment's first test) */
            if (!(pp > far2 && q2 > far2)) {
                double wx = qx - px, wz = qz - pz;
                double pw = px * wx + pz * wz;
                if (!(pp > rf2 && (pw >= 0 || pw <= -(wx * wx + wz * wz))))
                    fan_segment(t, f, px, pz, qx, qz);
            }
            px = qx;
            pz = qz;
            pp = q2;
            continue;
        }
        fan_segment(t, f, px, pz, qx, qz);
        /* q is inside the disk with its bracket in f->lj: run on */
        double pq[4];
        k = fan_run_all(t, f, X, Z, XZ, wskip, k, k1, xh, zh, qx, qz, pq, track);
        px = pq[0];
        pz = pq[1];
        qx = pq[2];
        qz = pq[3];
        if (k < k1) {
            /* the segment (p, q) leaving the disk */
            fan_segment(t, f, px, pz, qx, qz);
            k++;
        }
        px = qx;
        pz = qz;
        pp = qx * qx + qz * qz;
    }
}

/* The whole walk of a solve: the level ground before the profile if the
 * window [xl, xr] starts before it, segments k0 .. k1 - 1, the level ground
 * after it; the closest point of the runs kept only if track. */
static inline __attribute__((always_inline)) void fan_walk(bs_tire *t, const bs_profile *p,
                                                           fan *f, double xh, double zh,
                                                           double xl, double xr, size_t k0,
                                                           size_t k1, int track)
{
    const double *X = p->x, *Z = p->z;
    const size_t n = p->n;
    if (xl < X[0])
        fan_segment(t, f, xl - 1.0 - xh, Z[0] - zh, X[0] - xh, Z[0] - zh);
    fan_polyline(t, f, X, Z, p->xz, p->seg_len2_max, k0, k1, xh, zh, track);
    if (xr > X[n - 1])
        fan_segment(t, f, X[n - 1] - xh, Z[n - 1] - zh, xr + 1.0 - xh, Z[n - 1] - zh);
}

/* The candidates of the walk, in increasing signed index j: from the list
 * or from rho over [jmin, jmax] (reset there); the warm-started contact nodes among them are
 * linked (link_contacts). */
/* Links candidate k, warm-started in contact, after the last one linked
 * (as link_contacts would); *na counts them. */
static inline void link_warm(int k, int *cnext, int *cprev, int *first, int *last, int *na)
{
    if (*last >= 0)
        cnext[*last] = k;
    else
        *first = k;
    cprev[k] = *last;
    *last = k;
    (*na)++;
}

static void gather(bs_tire *t, fan *f)
{
    const int n = t->n;
    /* the arrays in locals: the byte stores to cact would otherwise make
     * the compiler read every pointer of t again */
    const int *jnode = t->jnode + t->joff;
    const unsigned char *prev = t->prev;
    double *rho = t->rho, *cdelta = t->cdelta;
    int *cj = t->cj, *cnext = t->cnext, *cprev = t->cprev;
    unsigned char *cact = t->cact;
    int na = 0, first = -1, last = -1;
    int nc = f->nc;
    prev_mark(t, 1);
    if (f->mono && nc > 0 && cj[nc - 1] - cj[0] >= n) /* cannot happen without a hub in the ground */
        fan_keep(t, f, cj[0], cdelta[0]); /* to rho, as out of order */
    if (f->mono) {
        for (int k = 0; k < nc; k++) {
            int i = jnode[cj[k]];
            unsigned char a = prev[i]; /* warm start */
            cact[k] = a;
            if (a)
                link_warm(k, cnext, cprev, &first, &last, &na);
        }
    } else {
        nc = 0;
        int j0 = f->jmin, j1 = f->jmax;
        if (j1 - j0 + 1 > n) /* cannot happen without a hub in the ground */
            j1 = j0 + n - 1;
        for (int j = j0; j <= j1; j++) {
            int i = jnode[j];
            double dl = rho[i];
            if (dl > 0) {
                cj[nc] = j;
                cdelta[nc] = dl;
                unsigned char a = prev[i]; /* warm start */
                cact[nc] = a;
                if (a)
                    link_warm(nc, cnext, cprev, &first, &last, &na);
                nc++;
                rho[i] = 0.0;
            }
        }
    }
    prev_mark(t, 0);
    if (na > 0) {
        cnext[last] = first;
        cprev[first] = last;
    }
    t->afirst = first;
    t->na = na;
    t->ncand = nc;
}

/* Contact force at candidate position k of the listed candidates
 * (cj[k] = j0 + k) between the contact positions kp and kn: force_at. */
static inline double list_force(const bs_tire *t, int k, int kp, int kn)
{
    const int n = t->n;
    const double *cdelta = t->cdelta;
    const int m_r = kn - k - 1 + (kn <= k ? n : 0); /* free nodes to the right */
    const int m_l = k - kp - 1 + (kp >= k ? n : 0); /* free nodes to the left */
    const double da = cdelta[k];
    double dright, dleft;
    if (m_r == 0)
        dright = cdelta[kn];
    else
        dright = da * t->arc_end[m_r] + cdelta[kn] * t->arc_far[m_r];
    if (m_l == 0)
        dleft = cdelta[kp];
    else
        dleft = cdelta[kp] * t->arc_far[m_l] + da * t->arc_end[m_l];
    return t->Kd * da - t->kb * (dleft + dright);
}

/* The position of a free candidate of the listed candidates between the
 * contact positions k and kn (cyclically) inside the ground (check_free's
 * test), -1 if none: the nearest to k past it, else (round the turn) the
 * nearest to kn before it. */
static int list_free_inside(const bs_tire *t, int k, int kn)
{
    const int n = t->n, nc = t->ncand;
    const double *cdelta = t->cdelta, *qp = t->qpow, *om = t->omq;
    const int m = kn - k - 1 + (kn <= k ? n : 0);
    if (m == 0)
        return -1;
    const double a = cdelta[k], b = cdelta[kn];
    const double inv = 1.0 / om[2 * m + 2];
    /* Two candidates at a time (v2d), p and p + 1: the tables om2, rqp and
     * rom2 hold the same values as qp and om, so that qp[p], om[2 (m + 1 -
     * p)], qp[m + 1 - p] and om[2 p] of consecutive p sit side by side
     * (om[2 (m + 1 - p)] = rom2[s0 + p], qp[m + 1 - p] = rqp[s0 + p]); each
     * lane is the scalar expression, operation for operation. */
    const double *om2 = t->om2, *rqp = t->rqp + (n - m - 1), *rom2 = t->rom2 + (n - m - 1);
    const v2d av = {a, a}, bv = {b, b}, iv = {inv, inv};
#define FREE_DK(p) ((a * qp[p] * om[2 * (m + 1 - (p))] + b * qp[m + 1 - (p)] * om[2 * (p)]) * inv)
#define FREE_DK2(p)                                                                               \
    ((av * v2d_load(qp + (p)) * v2d_load(rom2 + (p)) + bv * v2d_load(rqp + (p)) * v2d_load(om2 + (p))) * iv)
    const int fend = kn > k ? kn : nc;
    int f = k + 1;
    for (; f + 1 < fend; f += 2) {
        const int in = v2l_mask(FREE_DK2(f - k) < v2d_load(cdelta + f));
        if (in)
            return in & 1 ? f : f + 1;
    }
    if (f < fend && FREE_DK(f - k) < cdelta[f])
        return f;
    if (kn <= k) {
        /* nearest to kn first: the pairs (f - 1, f) going down */
        for (f = kn - 1; f >= 1; f -= 2) {
            const int in = v2l_mask(FREE_DK2(f - 1 - k + n) < v2d_load(cdelta + f - 1));
            if (in)
                return in & 2 ? f : f - 1;
        }
        if (f == 0 && FREE_DK(n - k) < cdelta[0])
            return 0;
    }
#undef FREE_DK
#undef FREE_DK2
    return -1;
}

/* The warm start's common case, checked in one pass: the candidates are
 * the listed crossings with consecutive ray indices (cj[k] = cj[0] + k), the
 * previous contact nodes among them sit at positions A[0..na) (increasing;
 * A = NULL: the positions k0 .. k1, na of them),
 * and with that contact set no contact force is negative and no free
 * candidate is inside the ground. That set is then the solution
 * (release_negative and check_free would change nothing: the same forces
 * and deflections, computed here by the same expressions), and the hub
 * force and contact length are summed as solve_lcp sums them, node by node
 * in candidate order. Returns 1 if solved, 0 if a check fails. */
/* warm_verify's answers: solved, or why not (for one patch, the next contact
 * set to try: a neighbour inside the ground joins, an end node with a
 * negative force leaves), or 0 (some other check failed). */
enum { WARM_FAIL, WARM_OK, WARM_GROW_RIGHT, WARM_GROW_LEFT, WARM_SHRINK_LEFT, WARM_SHRINK_RIGHT };

static int warm_verify(bs_tire *t, const int *A, int na, int k0, int k1, bs_tire_result *res)
{
    const double *cdelta = t->cdelta, *rt = t->rtab + 2 * t->joff;
    const double Kd = t->Kd, kb = t->kb, rf = t->rf, dphi = t->dphi;
    const int j0 = t->cj[0];
    double *cg = t->cg;
    double sx = 0.0, sz = 0.0, clen = 0.0;
    double px = 0, pz = 0; /* ground point of the previous contact node */
    int kprev = -2;
    /* one contact node's share of the sums (solve_lcp's loop) */
#define WARM_SUM(k, g)                                                                            \
    do {                                                                                          \
        const double c_ = rt[2 * (j0 + (k))], s_ = rt[2 * (j0 + (k)) + 1];                        \
        sx += (g) * s_;                                                                           \
        sz += (g) * c_;                                                                           \
        double r_ = rf - cdelta[k];                                                               \
        double x_ = r_ * s_, z_ = -r_ * c_;                                                       \
        if (kprev == (k) - 1)                                                                     \
            clen += sqrt_nn((x_ - px) * (x_ - px) + (z_ - pz) * (z_ - pz));                       \
        else                                                                                      \
            clen += r_ * dphi; /* a new patch: one node spacing */                                \
        kprev = (k);                                                                              \
        px = x_;                                                                                  \
        pz = z_;                                                                                  \
    } while (0)
    if (A) {
        k0 = A[0];
        k1 = A[na - 1];
    }
    if (k1 - k0 == na - 1) {
        /* one patch k0 .. k1: its inner nodes have both neighbours in contact */
        const int fin = list_free_inside(t, k1, k0);
        if (fin >= 0) /* a neighbour of the patch inside the ground: it joins */
            return fin == k1 + 1 ? WARM_GROW_RIGHT : (fin == k0 - 1 ? WARM_GROW_LEFT : 0);
        double g = list_force(t, k0, k1, na > 1 ? k0 + 1 : k0);
        if (g < 0) /* the patch's first node pulls: it leaves */
            return na > 1 ? WARM_SHRINK_LEFT : 0;
        cg[k0] = g;
        WARM_SUM(k0, g);
        if (na > 1) {
            double dl = cdelta[k0], da = cdelta[k0 + 1];
            /* in pairs (v2d): (sz, sx) += g (c, s) lane by lane; (-z, x) =
             * r (c, s), and -z and the previous -pz differ only in sign from
             * z - pz, so the square is the same */
            v2d scx = {sz, sx}, pnx = {-pz, px};
            /* node k: the left, own and right delta dl, da, dr; two nodes a
             * turn (the same operations in the same order as one at a
             * time, without moving the values round) */
#define WARM_NODE(k, dl, da, dr, pnx, nx)                                                          \
    do {                                                                                          \
        g = Kd * (da) - kb * ((dl) + (dr));                                                       \
        if (g < 0)                                                                                \
            return 0;                                                                             \
        cg[k] = g;                                                                                \
        const v2d cs_ = v2d_load_a(rt + 2 * (j0 + (k)));                                          \
        scx += g * cs_;                                                                           \
        nx = ((rf - (da)) * cs_);                                                                 \
        const v2d dd_ = (nx - (pnx)) * (nx - (pnx));                                              \
        clen += sqrt_nn(dd_[1] + dd_[0]);                                                         \
    } while (0)
            int k = k0 + 1;
            for (; k + 1 < k1; k += 2) {
                const double d2 = cdelta[k + 1], d3 = cdelta[k + 2];
                v2d n1, n2;
                WARM_NODE(k, dl, da, d2, pnx, n1);
                WARM_NODE(k + 1, da, d2, d3, n1, n2);
                pnx = n2;
                dl = d2;
                da = d3;
            }
            if (k < k1) {
                const double dr = cdelta[k + 1];
                v2d n1;
                WARM_NODE(k, dl, da, dr, pnx, n1);
                pnx = n1;
            }
#undef WARM_NODE
            sz = scx[0];
            sx = scx[1];
            pz = -pnx[0];
            px = pnx[1];
            kprev = k1 - 1;
            g = list_force(t, k1, k1 - 1, k0);
            if (g < 0) /* the patch's last node pulls: it leaves */
                return WARM_SHRINK_RIGHT;
            cg[k1] = g;
            WARM_SUM(k1, g);
        }
    } else {
        for (int a = 0; a < na; a++) {
            const int k = A[a];
            const int kn = A[a + 1 < na ? a + 1 : 0], kp = A[a > 0 ? a - 1 : na - 1];
            const double g = list_force(t, k, kp, kn);
            /* (no free candidate between neighbours: no call) */
            if (g < 0 || (kn != k + 1 && list_free_inside(t, k, kn) >= 0))
                return 0;
            cg[k] = g;
            WARM_SUM(k, g);
        }
    }
#undef WARM_SUM
    int *prev_list = t->prev_list;
    if (A) {
        for (int a = 0; a < na; a++)
            prev_list[a] = j0 + A[a];
        t->prev_run = 0;
    } else {
        prev_list[0] = j0 + k0; /* the rest by prev_settle when asked for */
        prev_list[na - 1] = j0 + k0 + na - 1;
        t->prev_run = 1;
    }
    t->nprev = na;
    t->na = na;
    t->afirst = k0;
    t->cact_stale = 1;
    res->fx = -t->fscale * sx;
    res->fz = t->fscale * sz;
    res->contact_nodes = na;
    res->contact_length = clen;
    res->iterations = 1;
    res->cold = 0;
    res->flat = 0;
    t->full_valid = 0;
    return WARM_OK;
}

/* The warm start from the walk's list (warm_verify). Returns 0 if it does
 * not apply (gather then collects the candidates), 1 if solved, 2 if the
 * candidates and the warm contact set are set up (flags and links, as
 * gather sets them) for solve_lcp. */
static int warm_solve(bs_tire *t, const fan *f, bs_tire_result *res)
{
    const int nc = f->nc, n = t->n;
    const int *cj = t->cj;
    /* the list's last ray is lastj (cj itself may not hold it yet: fan_settle) */
    if (!f->mono || nc == 0 || !t->warm || t->nprev == 0 || f->lastj - cj[0] != nc - 1)
        return 0;
    /* the previous contact nodes among the candidates: positions, in order */
    const int j0 = cj[0], np = t->nprev;
    const int *pl = t->prev_list;
    int *A = NULL;
    int na = 0, k0 = 0, k1 = -1;
    if (pl[np - 1] - pl[0] == np - 1) {
        /* one run of nodes: its positions (shifted by a turn or not) */
        int hits = 0;
        for (int s = -n; s <= n; s += n) {
            int lo = pl[0] - j0 + s, hi = lo + np - 1;
            lo = lo > 0 ? lo : 0;
            hi = hi < nc - 1 ? hi : nc - 1;
            if (lo <= hi) {
                hits++;
                k0 = lo;
                k1 = hi;
            }
        }
        if (hits > 1)
            return 0; /* wrapped round: gather sorts it out */
        na = k1 - k0 + 1;
    } else {
        A = t->alist;
        int last = -1;
        for (int k = 0; k < np; k++) {
            int pos = pl[k] - j0;
            if (pos < 0)
                pos += n;
            else if (pos >= nc)
                pos -= n;
            if (pos >= 0 && pos < nc) {
                if (pos <= last)
                    return 0; /* not in order: gather sorts it out */
                A[na++] = pos;
                last = pos;
            }
        }
    }
    if (na == 0)
        return 0;
    t->ncand = nc;
    /* One patch: a neighbour that enters the ground joins it, an end node
     * that pulls leaves it, and the set is checked again, a few times at
     * most. Whatever the steps, a set that passes every check is the
     * unique solution; if none does, the rounds of solve_lcp start from
     * the warm set as before. */
    int a0 = k0, a1 = k1;
    for (int round = 1;; round++) {
        int why = warm_verify(t, A, A ? na : a1 - a0 + 1, a0, a1, res);
        if (why == WARM_OK) {
            res->iterations = round;
            return 1;
        }
        if (A || why == WARM_FAIL || round >= WARM_MAX_PASSES)
            break;
        if (why == WARM_GROW_RIGHT)
            a1++;
        else if (why == WARM_GROW_LEFT)
            a0--;
        else if (why == WARM_SHRINK_LEFT)
            a0++;
        else
            a1--;
    }
    unsigned char *cact = t->cact;
    memset(cact, 0, nc);
    if (A)
        for (int a = 0; a < na; a++)
            cact[A[a]] = 1;
    else
        memset(cact + k0, 1, na);
    link_contacts(t);
    return 2;
}

static void rim_force(const bs_tire *t, double rmin, double ux, double uz, bs_tire_result *res)
{
    /* (ux, uz): unit vector from the hub toward the closest ground point. */
    res->rim_penetration = 0;
    res->deflection = rmin < t->rf ? t->rf - rmin : 0.0;
    res->fx_rim = res->fz_rim = 0;
    res->rim_contact = 0;
    if (rmin < t->def.rim_radius) {
        double pen = t->def.rim_radius - rmin;
        res->rim_contact = 1;
        res->rim_penetration = pen;
        double f = t->def.bottom_stiffness * pen;
        res->fx_rim = -f * ux;
        res->fz_rim = -f * uz;
        res->fx += res->fx_rim;
        res->fz += res->fz_rim;
    }
}

/* Flat-road contact set: the run |j| <= J (design: on flat ground the
 * contact set is one interval, symmetric about straight down, because
 * delta_j is concave in j while a free belt arc is convex). Builds the
 * candidate arrays so the per-node views and warm starts see it. */
static void flat_materialize(bs_tire *t)
{
    const double rf = t->rf, h = t->flat_h;
    const int J = t->flat_warm_J, Jc = t->flat_warm_Jc;
    int nc = 0;
    for (int j = -Jc; j <= Jc; j++) {
        int i = node_of(t, j);
        t->cj[nc] = j;
        t->cdelta[nc] = rf - h / t->cs[i];
        t->cact[nc] = (j >= -J && j <= J);
        nc++;
    }
    t->ncand = nc;
    active_pass(t, 1);
    t->nprev = 0;
    t->prev_run = 0;
    for (int k = 0; k < nc; k++)
        if (t->cact[k])
            t->prev_list[t->nprev++] = t->cj[k];
    t->flat_pending = 0;
    t->cact_stale = 0;
}

/* Deflection of the first free node next to the run |j| <= J (r =
 * frow + J, hJ = h / c_J), and whether every free candidate J < j <= Jc
 * stays on or above the ground. Checking j = J + 1 is enough: on the free
 * arc d_j is a positive sum of exponentials (convex in j) and delta_j =
 * rf - h / cos(j dphi) is concave, so their difference is convex, zero at
 * J and >= 0 at J + 1, hence >= 0 beyond. */
static inline double flat_free(const bs_tire *t, const flat_row *r, int J, int Jc, double h,
                               double hJ, int *feasible)
{
    const double rf = t->rf;
    double d1 = (rf - hJ) * r->fa;
    *feasible = J + 1 > Jc || d1 >= rf - h / r->cp;
    return d1;
}

/* Contact force at the end node J of the run. */
static inline double flat_end_force(const bs_tire *t, const flat_row *r, int J, double h,
                                    double hJ, double d1)
{
    const double rf = t->rf;
    double inner = J == 0 ? d1 : rf - h / r->cm;
    return t->Kd * (rf - hJ) - t->kb * (inner + d1);
}

/* Contact reaching the horizontal (Jc > flat_jmax): not a tyre any more,
 * but solved with the general path all the same. Out of line: it never
 * happens in a crossing. */
static __attribute__((noinline)) bs_status flat_wide(bs_tire *t, double h, int Jc,
                                                     bs_tire_result *res, int count)
{
    const double rf = t->rf;
    memset(res, 0, sizeof *res);
    res->flat = 1;
    int nc = 0;
    prev_mark(t, 1);
    for (int j = -Jc; j <= Jc; j++) {
        int i = node_of(t, j);
        t->cj[nc] = j;
        t->cdelta[nc] = rf - h / t->cs[i];
        t->cact[nc] = t->prev[i]; /* warm start */
        nc++;
    }
    prev_mark(t, 0);
    t->ncand = nc;
    t->flat_pending = 0;
    t->flat_warm_J = -1;
    t->flat_warm_Jc = -1;
    solve_lcp(t, res, 0);
    rim_force(t, h, 0.0, -1.0, res);
    if (count)
        t->profile_solves++; /* as solve_lcp reports it: res->flat = 0 */
    return BS_OK;
}

/* The closed form at a deflection (design §7); count: counted in
 * bs_tire_solve_counts (bs_tire_solve's, not bs_tire_solve_flat's). */
static inline __attribute__((always_inline)) bs_status
flat_solve(bs_tire *t, double deflection, bs_tire_result *res, bs_error *err, int count)
{
    const double rf = t->rf;
    double h = rf - deflection;
    if (!isfinite(deflection))
        return bs_error_set(err, BS_ENUMERIC, "tyre: deflection is not finite");
    if (!(h > 0))
        return bs_error_set(err, BS_EBOTTOM,
                            "tyre bottomed out: deflection %.6g m puts the hub in the ground "
                            "(free radius %.6g m)", deflection, rf);
    /* res is written at the end (a store through it would make the
     * compiler read t's fields again) */
    t->full_valid = 0;
    const double *cs = t->cs;
    /* Candidates: |j| <= Jc with c_j > h / rf (the ray meets the ground
     * inside the free radius). */
    double cmin = h / rf;
    int Jc = -1;
    if (deflection > 0) {
        /* Start from the last flat solve's candidates (a time step moves
         * them by a node at most), else from straight down. Both tests are
         * true on a prefix 0..Jc of 0..half (c_j does not increase there),
         * so the two walks end at its end from any start; the first needs
         * no bound: c_{half + 1} = -cos(dphi) (n even) or -cos(dphi / 2)
         * (n odd) is < 0 < cmin. */
        Jc = t->flat_warm_Jc >= 0 ? t->flat_warm_Jc : 0;
        while (cs[Jc + 1] > cmin)
            Jc++;
        while (Jc >= 0 && !(cs[Jc] > cmin && h / cs[Jc] < rf))
            Jc--;
    }
    if (Jc > t->flat_jmax)
        return flat_wide(t, h, Jc, res, count);
    if (count)
        t->flat_solves++;
    int J = -1, passes = 0, cold = 1;
    double fz = 0.0, clen = 0.0;
    if (Jc >= 0) {
        J = Jc;
        if (t->warm && t->flat_warm_J >= 0) {
            J = t->flat_warm_J < Jc ? t->flat_warm_J : Jc;
            cold = 0;
        }
        const flat_row *frow = t->frow;
        int feasible;
        double hJ = h / frow[J].c; /* h / c_J, the same division each use */
        double d1 = flat_free(t, frow + J, J, Jc, h, hJ, &feasible);
        double g = flat_end_force(t, frow + J, J, h, hJ, d1);
        passes = 1;
        if (g < 0) {
            /* release from the ends (the cold algorithm, by symmetry) */
            while (g < 0 && J > 0) {
                J--;
                hJ = h / frow[J].c;
                d1 = flat_free(t, frow + J, J, Jc, h, hJ, &feasible);
                g = flat_end_force(t, frow + J, J, h, hJ, d1);
                passes++;
            }
        } else {
            while (!feasible && J < Jc) {
                J++;
                hJ = h / frow[J].c;
                d1 = flat_free(t, frow + J, J, Jc, h, hJ, &feasible);
                g = flat_end_force(t, frow + J, J, h, hJ, d1);
                passes++;
            }
        }
        const flat_row *r = frow + J;
        double sum = t->Kd * (r->rfc0 - h * (2 * J + 1)) -
                     t->kb2 * (r->rfp - h * r->fq + r->c * d1);
        fz = t->fscale * sum;
        clen = 2.0 * h * r->s / r->c + hJ * t->dphi;
    }
    t->flat_warm_J = J;
    t->flat_warm_Jc = Jc;
    t->flat_h = h;
    t->flat_pending = 1;
    t->ncand = 0;
    /* every field of res, as rim_force(t, h, 0, -1, res) would leave it
     * (the flat path has no memset of res to pay for) */
    res->fx = 0.0;
    res->fz = fz;
    res->contact_nodes = Jc >= 0 ? 2 * J + 1 : 0;
    res->contact_length = clen;
    res->iterations = passes;
    res->cold = cold;
    res->flat = 1;
    if (h < t->def.rim_radius) {
        rim_force(t, h, 0.0, -1.0, res);
    } else {
        res->deflection = h < rf ? rf - h : 0.0;
        res->rim_contact = 0;
        res->rim_penetration = 0.0;
        res->fx_rim = res->fz_rim = 0.0;
    }
    return BS_OK;
}

bs_status bs_tire_solve_flat(bs_tire *t, double deflection, bs_tire_result *res, bs_error *err)
{
    t->hx = 0.0;
    t->hz = t->rf - deflection;
    return flat_solve(t, deflection, res, err, 0);
}

/* The hub at (xh, zh) over level ground at height zflat. */
static inline __attribute__((always_inline)) bs_status
flat_hub(bs_tire *t, double xh, double zh, double zflat, bs_tire_result *res, bs_error *err)
{
    if (!(zh > zflat))
        return bs_error_set(err, BS_EBOTTOM,
                            "tyre bottomed out: the hub (x %.6g m, z %.6g m) is in the ground "
                            "(height %.6g m there)", xh, zh, zflat);
    t->hx = xh;
    t->hz = zh;
    return flat_solve(t, t->rf - (zh - zflat), res, err, 1);
}

/* flat_hub out of line, for profile_solve (inlined there it costs the
 * general path instructions). */
static __attribute__((noinline)) bs_status flat_hub_out(bs_tire *t, double xh, double zh,
                                                        double zflat, bs_tire_result *res,
                                                        bs_error *err)
{
    return flat_hub(t, xh, zh, zflat, res, err);
}

/* bs_tire_solve with the tyre's window [xh - rf, xh + rf] reaching onto
 * the profile (bs_tire_solve has tested the ends): level there (a plateau)
 * or not, then the walk and the contact problem. Out of line so that
 * bs_tire_solve's level-road path, most of a crossing, saves none of the
 * registers this one needs. */
static __attribute__((noinline)) bs_status profile_solve(bs_tire *t, const bs_profile *p,
                                                         double xh, double zh,
                                                         bs_tire_result *res, bs_error *err)
{
    const double rf = t->rf;
    double zflat;
    if (bs_profile_flat_under_within(p, xh - rf, xh + rf, &zflat, &t->hint[0]))
        return flat_hub_out(t, xh, zh, zflat, res, err);
    /* Only the ground inside the disk |.| <= rf about the hub acts on the
     * tyre: a node's ray is a candidate only where it meets the ground
     * inside the free radius, and the rim is smaller. When that ground is
     * the level line under the hub (the bump within the window but not yet
     * within reach, on the road before or after it), the tyre is on flat
     * road and the closed form is its exact solution. */
    if (bs_profile_level_in_disk_near(p, xh, zh, rf, &zflat, &t->hint[5])) {
        bs_status st = flat_hub_out(t, xh, zh, zflat, res, err);
        if (st == BS_OK && res->flat == 1)
            res->flat = 2; /* the closed form, with other ground in the window */
        return st;
    }
    double zmax = bs_profile_height_max_near(p, xh - rf, xh + rf, &t->hint[1], &t->hint[2]);
    /* the height under the hub is at most zmax, so well above zmax (beyond
     * any rounding of the two) the hub is clear without asking */
    if (!(zh > zmax + 1e-9 * (1 + fabs(zmax)))) {
        double zg = bs_profile_height(p, xh);
        if (!(zh > zg))
            return bs_error_set(err, BS_EBOTTOM,
                                "tyre bottomed out: the hub (x %.6g m, z %.6g m) is in the ground "
                                "(height %.6g m there)", xh, zh, zg);
    }
    if (t->flat_pending)
        flat_materialize(t); /* its contact set warm-starts this solve */
    const double *X = p->x;
    const size_t n = p->n;
    fan f = {INFINITY, 0, 0, NAN, NAN, 0, 1, 0, INT_MIN, INT_MAX, INT_MIN, 0, 0, 0};
    double xl = xh - rf, xr = xh + rf;
    /* Narrow the window: ground no higher than zmax enters the disk only
     * within sqrt(rf^2 - (zh - zmax)^2) of the hub. */
    if (zh - zmax > 0) {
        double hw = rf * rf - (zh - zmax) * (zh - zmax);
        hw = hw > 0 ? sqrt(hw) * (1 + 1e-12) + 1e-12 : 0.0;
        xl = xh - hw;
        xr = xh + hw;
    }
    const size_t k0 = xl < X[0] ? 0 : bs_profile_locate_near(p, xl, &t->hint[3]);
    /* segments k0..k1-1 between vertices whose x reaches into [xl, xr] */
    size_t k1 = xr < X[n - 1] ? bs_profile_locate_near(p, xr, &t->hint[4]) + 1 : n - 1;
    if (k1 > n - 1)
        k1 = n - 1;
    fan_walk(t, p, &f, xh, zh, xl, xr, k0, k1, 0);
    double rmin = sqrt_nn(f.rmin2);
    if (rmin > 0 && isfinite(rmin) && rmin < t->def.rim_radius) {
        /* rim contact: its direction needs the closest point, which the
         * walk above kept only outside runs. The same walk again, keeping
         * it: every crossing, distance and decision comes out the same
         * (the listed ones overwritten by themselves, rho's maxima taken
         * again over the same values). */
        fan f1 = {INFINITY, 0, 0, NAN, NAN, 0, 1, 0, INT_MIN, INT_MAX, INT_MIN, 0, 0, 0};
        fan_walk(t, p, &f1, xh, zh, xl, xr, k0, k1, 1);
        f = f1;
    }
    t->hx = xh;
    t->hz = zh;
    int w = warm_solve(t, &f, res);
    if (w != 1)
        fan_settle(t, &f);
    if (w == 0)
        gather(t, &f);
    if (w != 1)
        solve_lcp(t, res, 1);
    if (rmin > 0 && isfinite(rmin))
        rim_force(t, rmin, f.cx / rmin, f.cz / rmin, res);
    else
        rim_force(t, INFINITY, 0, -1, res);
    if (!isfinite(res->fx) || !isfinite(res->fz))
        return bs_error_set(err, BS_ENUMERIC, "tyre: the hub force is not finite at x %g m", xh);
    t->profile_solves++;
    return BS_OK;
}

bs_status bs_tire_solve(bs_tire *t, const bs_profile *p, double xh, double zh,
                        bs_tire_result *res, bs_error *err)
{
    if (!isfinite(xh) || !isfinite(zh))
        return bs_error_set(err, BS_ENUMERIC, "tyre: hub position is not finite (x %g, z %g)",
                            xh, zh);
    /* Most solves of a crossing have the whole tyre beyond an end of the
     * profile, on its level extension (bs_profile_flat_under_near's first
     * answers, without the call): decided here, the rest out of line. */
    const double rf = t->rf;
    double zflat;
    if (xh - rf > p->x_last) {
        zflat = p->z_last;
    } else if (xh + rf < p->x_first) {
        zflat = p->z_first;
    } else {
        if (t->hint_p != p) { /* the searches' hints (only profile_solve searches) */
            t->hint_p = p;
            for (int k = 0; k < 6; k++)
                t->hint[k] = SIZE_MAX;
        }
        return profile_solve(t, p, xh, zh, res, err);
    }
    return flat_hub(t, xh, zh, zflat, res, err);
}

/* ------------------------------------------------------------ load mode */

typedef struct load_ctx {
    bs_tire *t;
    const bs_profile *p;
    double x, load;
    bs_status st;
    bs_error *err;
    bs_tire_result res;
} load_ctx;

static double load_residual(double z, void *arg)
{
    load_ctx *c = arg;
    if (c->st != BS_OK)
        return 0.0;
    c->st = bs_tire_solve(c->t, c->p, c->x, z, &c->res, c->err);
    return c->res.fz - c->load;
}

bs_status bs_tire_solve_load(bs_tire *t, const bs_profile *p, double x, double load,
                             double *z_hub, bs_tire_result *res, bs_error *err)
{
    if (!(isfinite(load) && load > 0))
        return bs_error_set(err, BS_EINVAL, "tyre: the load must be > 0 N (got %g)", load);
    const double rf = t->rf;
    load_ctx c;
    memset(&c, 0, sizeof c);
    c.t = t;
    c.p = p;
    c.x = x;
    c.load = load;
    c.st = BS_OK;
    c.err = err;
    /* Upper bracket: no ground within rf, so F_z = 0. */
    double zhi = bs_profile_height_max(p, x - rf, x + rf) + rf;
    double fhi = load_residual(zhi, &c);
    if (c.st != BS_OK)
        return c.st;
    /* Lower bracket: step down until the force exceeds the load. */
    double zg = bs_profile_height(p, x);
    double step = 0.002 * rf, zlo = zhi, flo = fhi;
    while (flo < 0) {
        zhi = zlo;
        fhi = flo;
        zlo -= step;
        step *= 2;
        if (zlo <= zg)
            zlo = zg + 0.5 * (zhi - zg);
        if (zhi - zg < 1e-9 * rf)
            return bs_error_set(err, BS_EBOTTOM,
                                "tyre bottomed out: a load of %g N cannot be carried at x %g m",
                                load, x);
        flo = load_residual(zlo, &c);
        if (c.st != BS_OK)
            return c.st;
    }
    if (flo == 0) {
        *z_hub = zlo;
    } else {
        bs_gsl_quiet();
        gsl_root_fsolver *s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
        if (!s) {
            return bs_error_set(err, BS_ENOMEM, "out of memory (root finder)");
        }
        gsl_function F = {load_residual, &c};
        gsl_root_fsolver_set(s, &F, zlo, zhi);
        int status = GSL_CONTINUE, it;
        for (it = 0; it < 200 && status == GSL_CONTINUE && c.st == BS_OK; it++) {
            gsl_root_fsolver_iterate(s);
            status = gsl_root_test_interval(gsl_root_fsolver_x_lower(s),
                                            gsl_root_fsolver_x_upper(s), 1e-12, 0);
        }
        double z = gsl_root_fsolver_root(s);
        gsl_root_fsolver_free(s);
        if (c.st != BS_OK)
            return c.st;
        if (status != GSL_SUCCESS)
            return bs_error_set(err, BS_ENOCONV,
                                "tyre: no hub height found for a load of %g N at x %g m", load, x);
        *z_hub = z;
    }
    return bs_tire_solve(t, p, x, *z_hub, res, err);
}

/* ------------------------------------------------------- per-node views */

static void fill_full(bs_tire *t)
{
    if (t->full_valid)
        return;
    if (t->flat_pending)
        flat_materialize(t);
    if (t->cact_stale) { /* warm_verify: consecutive candidates, prev_list the contact set */
        for (int k = 1; k < t->ncand; k++) /* the walk may have left them out (fan_settle) */
            t->cj[k] = t->cj[0] + k;
        memset(t->cact, 0, t->ncand);
        prev_settle(t);
        for (int a = 0; a < t->nprev; a++)
            t->cact[t->prev_list[a] - t->cj[0]] = 1;
        t->cact_stale = 0;
    }
    const int n = t->n;
    memset(t->d, 0, n * sizeof *t->d);
    memset(t->delta, 0, n * sizeof *t->delta);
    memset(t->g, 0, n * sizeof *t->g);
    memset(t->contact, 0, n * sizeof *t->contact);
    int na = 0;
    for (int k = 0; k < t->ncand; k++) {
        int i = node_of(t, t->cj[k]);
        t->delta[i] = t->cdelta[k];
        if (t->cact[k]) {
            t->alist[na++] = k;
            t->contact[i] = 1;
            t->g[i] = t->cg[k];
            t->d[i] = t->cdelta[k];
        }
    }
    for (int a = 0; a < na; a++) {
        int k = t->alist[a], kn = t->alist[(a + 1) % na];
        int j = t->cj[k], jn = t->cj[kn] + (a + 1 == na ? n : 0);
        int m = jn - j - 1;
        for (int pidx = 1; pidx <= m; pidx++) {
            int i = node_of(t, j + pidx);
            t->d[i] = t->cdelta[k] * arc_ratio(t, m + 1 - pidx, m) +
                      t->cdelta[kn] * arc_ratio(t, pidx, m);
        }
    }
    t->full_valid = 1;
}

const double *bs_tire_deflection(bs_tire *t)
{
    fill_full(t);
    return t->d;
}

const double *bs_tire_ground_deflection(bs_tire *t)
{
    fill_full(t);
    return t->delta;
}

const double *bs_tire_contact_force(bs_tire *t)
{
    fill_full(t);
    return t->g;
}

const unsigned char *bs_tire_contact(bs_tire *t)
{
    fill_full(t);
    return t->contact;
}

double bs_tire_node_angle(const bs_tire *t, int i) { return t->dphi * i; }

void bs_tire_node_position(bs_tire *t, int i, int deformed, double *x, double *z)
{
    double r = t->rf;
    if (deformed) {
        fill_full(t);
        r -= t->d[i];
    }
    *x = t->hx + r * t->sn[i];
    *z = t->hz - r * t->cs[i];
}

double bs_tire_radial_flat_closed_form(double kr, double rf, double deflection)
{
    if (!(deflection > 0))
        return 0.0;
    double h = rf - deflection;
    double th = acos(h / rf);
    return kr * (2.0 * rf * sin(th) - 2.0 * h * th);
}
