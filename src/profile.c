/* Road profile core: the polyline, its accessors, height queries and the
 * ray-polyline intersection the tyre uses.
 *
 * The road is the polyline (x_k, z_k), k = 0..n-1, x non-decreasing, extended
 * by two horizontal half-lines: z = z_0 for x <= x_0 and z = z_{n-1} for
 * x >= x_{n-1}. All lengths in metres.
 */
#include "profile_internal.h"
#include "bumpsim/output.h"

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* ---- construction -------------------------------------------------------- */

/* Block maxima of z (BS_PROFILE_BLOCK vertices a block) and the segment tree
 * over them. Returns 0 on success, -1 when out of memory. */
static int profile_build_blocks(bs_profile *p)
{
    const size_t B = BS_PROFILE_BLOCK;
    p->nblocks = (p->n + B - 1) / B;
    p->block_zmax = malloc(p->nblocks * sizeof *p->block_zmax);
    p->block_tree = malloc(2 * p->nblocks * sizeof *p->block_tree);
    p->block_pre = malloc(p->n * sizeof *p->block_pre);
    p->block_suf = malloc(p->n * sizeof *p->block_suf);
    if (!p->block_zmax || !p->block_tree || !p->block_pre || !p->block_suf)
        return -1;
    for (size_t b = 0; b < p->nblocks; b++) {
        size_t lo = b * B, hi = lo + B < p->n ? lo + B : p->n;
        double m = p->z[lo];
        for (size_t k = lo + 1; k < hi; k++)
            if (p->z[k] > m)
                m = p->z[k];
        p->block_zmax[b] = m;
        p->block_tree[p->nblocks + b] = m;
        double run = -INFINITY;
        for (size_t k = lo; k < hi; k++)
            p->block_pre[k] = run = p->z[k] > run ? p->z[k] : run;
        run = -INFINITY;
        for (size_t k = hi; k-- > lo;)
            p->block_suf[k] = run = p->z[k] > run ? p->z[k] : run;
    }
    for (size_t i = p->nblocks - 1; i >= 1; i--)
        p->block_tree[i] = fmax(p->block_tree[2 * i], p->block_tree[2 * i + 1]);
    p->block_tree[0] = -INFINITY; /* unused */
    return 0;
}

bs_profile *bs_profile_create_polyline(const double *x, const double *z, size_t n, bs_error *err)
{
    if (n < 1) {
        bs_error_set(err, BS_EINVAL, "profile: a polyline needs at least one vertex (got 0)");
        return NULL;
    }
    if (!x || !z) {
        bs_error_set(err, BS_EINVAL, "profile: no vertex coordinates given (NULL array)");
        return NULL;
    }
    for (size_t k = 0; k < n; k++) {
        if (!isfinite(x[k]) || !isfinite(z[k])) {
            bs_error_set(err, BS_EINVAL, "profile: vertex %zu is not finite (x = %g, z = %g)",
                         k, x[k], z[k]);
            return NULL;
        }
        if (k > 0 && x[k] < x[k - 1]) {
            char a[32], b[32];
            bs_format_shortest(a, x[k]);
            bs_format_shortest(b, x[k - 1]);
            bs_error_set(err, BS_EINVAL,
                         "profile: vertex %zu has x = %s, less than x = %s of vertex %zu "
                         "(x must not decrease)",
                         k, a, b, k - 1);
            return NULL;
        }
    }
    if (n > SIZE_MAX / (2 * sizeof(double))) {
        bs_error_set(err, BS_ENOMEM, "profile: too many vertices (%zu)", n);
        return NULL;
    }
    bs_profile *p = calloc(1, sizeof *p);
    if (!p) {
        bs_error_set(err, BS_ENOMEM, "profile: out of memory");
        return NULL;
    }
    p->n = n;
    p->x = malloc(n * sizeof *p->x);
    p->z = malloc(n * sizeof *p->z);
    if (!p->x || !p->z) {
        bs_profile_free(p);
        bs_error_set(err, BS_ENOMEM, "profile: out of memory for %zu vertices", n);
        return NULL;
    }
    memcpy(p->x, x, n * sizeof *x);
    memcpy(p->z, z, n * sizeof *z);
    p->xz = malloc(2 * n * sizeof *p->xz);
    if (!p->xz) {
        bs_profile_free(p);
        bs_error_set(err, BS_ENOMEM, "profile: out of memory for %zu vertices", n);
        return NULL;
    }
    for (size_t k = 0; k < n; k++) {
        p->xz[2 * k] = x[k];
        p->xz[2 * k + 1] = z[k];
    }
    p->x_first = x[0];
    p->x_last = x[n - 1];
    p->z_first = z[0];
    p->z_last = z[n - 1];
    p->seg_len2_max = 0;
    for (size_t k = 0; k + 1 < n; k++) {
        double dx = x[k + 1] - x[k], dz = z[k + 1] - z[k], l2 = dx * dx + dz * dz;
        if (l2 > p->seg_len2_max)
            p->seg_len2_max = l2;
    }
    if (profile_build_blocks(p) != 0) {
        bs_profile_free(p);
        bs_error_set(err, BS_ENOMEM, "profile: out of memory for %zu vertices", n);
        return NULL;
    }
    return p;
}

void bs_profile_free(bs_profile *p)
{
    if (!p)
        return;
    free(p->x);
    free(p->z);
    free(p->block_zmax);
    free(p->block_tree);
    free(p->block_pre);
    free(p->block_suf);
    free(p->xz);
    free(p);
}

/* ---- accessors ----------------------------------------------------------- */

size_t bs_profile_vertex_count(const bs_profile *p) { return p->n; }
const double *bs_profile_x(const bs_profile *p) { return p->x; }
const double *bs_profile_z(const bs_profile *p) { return p->z; }
double bs_profile_x_begin(const bs_profile *p) { return p->x[0]; }
double bs_profile_x_end(const bs_profile *p) { return p->x[p->n - 1]; }

/* ---- searching ----------------------------------------------------------- */

size_t bs_profile_locate(const bs_profile *p, double xq)
{
    /* First index with x > xq, then one back. */
    size_t lo = 0, hi = p->n;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        if (p->x[mid] <= xq)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo == 0 ? 0 : lo - 1;
}

size_t bs_profile_locate_near(const bs_profile *p, double xq, size_t *hint)
{
    /* From the last answer: a few steps either way, else the search. The
     * answer is the last index with x <= xq (0 if none), which the steps
     * reach as the search does (x is non-decreasing). */
    const double *x = p->x;
    const size_t n = p->n;
    size_t k = *hint;
    if (k < n && !isnan(xq)) {
        int steps = 0;
        if (x[k] <= xq) {
            while (k + 1 < n && x[k + 1] <= xq && steps < 8) {
                k++;
                steps++;
            }
            if (k + 1 == n || x[k + 1] > xq)
                return *hint = k;
        } else {
            while (k > 0 && x[k] > xq && steps < 8) {
                k--;
                steps++;
            }
            if (x[k] <= xq || k == 0)
                return *hint = k;
        }
    }
    return *hint = bs_profile_locate(p, xq);
}

/* First index with x >= xq (n if none). */
static size_t profile_lower_bound(const bs_profile *p, double xq)
{
    size_t lo = 0, hi = p->n;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        if (p->x[mid] < xq)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo;
}

/* Largest z over the vertices i..j (inclusive, i <= j < n): within one
 * block scanned, else the partial blocks at the ends from their suffix and
 * prefix maxima and the whole blocks between from the segment tree. */
static double profile_range_max(const bs_profile *p, size_t i, size_t j)
{
    const size_t B = BS_PROFILE_BLOCK;
    size_t bi = i / B, bj = j / B;
    double m = -INFINITY;
    /* the heights are finite (checked at creation): a comparison is fmax */
    const double *z = p->z;
    if (bi == bj) {
        for (size_t k = i; k <= j; k++)
            m = z[k] > m ? z[k] : m;
        return m;
    }
    m = p->block_suf[i] > m ? p->block_suf[i] : m; /* i .. the end of block bi */
    m = p->block_pre[j] > m ? p->block_pre[j] : m; /* the start of block bj .. j */
    /* Whole blocks bi+1 .. bj-1: leaves [l, r) of the tree. */
    const double *tree = p->block_tree;
    size_t l = bi + 1 + p->nblocks, r = bj + p->nblocks;
    while (l < r) {
        if (l & 1) {
            m = tree[l] > m ? tree[l] : m;
            l++;
        }
        if (r & 1) {
            --r;
            m = tree[r] > m ? tree[r] : m;
        }
        l >>= 1;
        r >>= 1;
    }
    return m;
}

/* ---- heights ------------------------------------------------------------- */

/* Height at x[0] <= xq <= x[n-1], k = bs_profile_locate(p, xq). */
static double height_at(const bs_profile *p, double xq, size_t k)
{
    const double *x = p->x, *z = p->z;
    if (x[k] == xq) {
        /* On a vertex, possibly the top or foot of a vertical face: the
         * higher side of every vertex at this x. */
        double m = z[k];
        for (size_t j = k; j > 0 && x[j - 1] == xq; j--)
            m = fmax(m, z[j - 1]);
        return m;
    }
    /* x[k] < xq < x[k+1] */
    double t = (xq - x[k]) / (x[k + 1] - x[k]);
    double zq = z[k] + t * (z[k + 1] - z[k]);
    /* Keep rounding from stepping outside the segment's z range. */
    double zlo = fmin(z[k], z[k + 1]), zhi = fmax(z[k], z[k + 1]);
    return zq < zlo ? zlo : (zq > zhi ? zhi : zq);
}

double bs_profile_height(const bs_profile *p, double xq)
{
    const double *x = p->x, *z = p->z;
    size_t n = p->n;
    if (isnan(xq))
        return xq;
    if (xq < x[0])
        return z[0];
    if (xq > x[n - 1])
        return z[n - 1];
    return height_at(p, xq, bs_profile_locate(p, xq));
}

double bs_profile_height_max(const bs_profile *p, double x0, double x1)
{
    size_t h0 = SIZE_MAX, h1 = SIZE_MAX;
    return bs_profile_height_max_near(p, x0, x1, &h0, &h1);
}

double bs_profile_height_max_near(const bs_profile *p, double x0, double x1, size_t *hint0,
                                  size_t *hint1)
{
    if (isnan(x0) || isnan(x1))
        return NAN;
    if (x1 < x0) {
        double tmp = x0;
        x0 = x1;
        x1 = tmp;
    }
    const double *X = p->x, *Z = p->z;
    const size_t n = p->n;
    if (x1 < X[0] || x0 > X[n - 1]) /* wholly on a flat extension */
        return x1 < X[0] ? Z[0] : Z[n - 1];
    /* The heights at the ends and the vertices i..j between them (the
     * first with x >= x0, the last with x <= x1): two searches, each end's
     * height from its own. Heights are finite, so comparisons are fmax. */
    double h0, h1;
    size_t i, j;
    if (x0 < X[0]) {
        h0 = Z[0];
        i = 0;
    } else {
        size_t k = bs_profile_locate_near(p, x0, hint0);
        h0 = height_at(p, x0, k);
        i = k + 1;
        if (X[k] == x0)
            for (i = k; i > 0 && X[i - 1] == x0; i--)
                ;
    }
    if (x1 > X[n - 1]) {
        h1 = Z[n - 1];
        j = n - 1;
    } else {
        j = bs_profile_locate_near(p, x1, hint1);
        h1 = height_at(p, x1, j);
    }
    double m = h0 > h1 ? h0 : h1;
    if (i < n && i <= j) {
        double r = profile_range_max(p, i, j);
        m = r > m ? r : m;
    }
    return m;
}

/* ---- ray intersection ---------------------------------------------------- */

/* The ray is P + rho u. For a point Q: s(Q) = u x (Q - P) tells the side of
 * the ray's line (0 on it) and r(Q) = u . (Q - P) / |u|^2 the ray parameter
 * of its projection. Both are computed from the vertex alone, so a vertex
 * shared by two segments gets the same values in both and no crossing
 * through a vertex is lost to rounding. */
typedef struct ray {
    double px, pz, ux, uz, uu, rho_max;
} ray;

static double ray_side(const ray *r, double qx, double qz)
{
    return r->ux * (qz - r->pz) - r->uz * (qx - r->px);
}

static double ray_param(const ray *r, double qx, double qz)
{
    return (r->ux * (qx - r->px) + r->uz * (qz - r->pz)) / r->uu;
}

/* Crossing of the line with the segment whose ends have sides sa, sb and
 * parameters ra, rb. Returns 1 and the crossing's parameter in *rho (for a
 * segment lying on the line: the parameter of its nearer end), else 0. */
static int ray_cross(double sa, double sb, double ra, double rb, double *rho)
{
    if ((sa > 0 && sb > 0) || (sa < 0 && sb < 0))
        return 0;
    if (sa == 0 && sb == 0)
        *rho = fmin(ra, rb);
    else if (sa == 0)
        *rho = ra;
    else if (sb == 0)
        *rho = rb;
    else
        *rho = ra + sa / (sa - sb) * (rb - ra);
    return 1;
}

/* Keeps the smallest accepted crossing (0 < rho <= rho_max) in *best. */
static void ray_accept(const ray *r, double rho, double *best)
{
    if (rho > 0 && rho <= r->rho_max && rho < *best)
        *best = rho;
}

/* Segment k (vertex k to k+1). */
static void ray_segment(const ray *r, const bs_profile *p, size_t k, double *best)
{
    double ax = p->x[k], az = p->z[k], bx = p->x[k + 1], bz = p->z[k + 1];
    double rho;
    if (ray_cross(ray_side(r, ax, az), ray_side(r, bx, bz), ray_param(r, ax, az),
                  ray_param(r, bx, bz), &rho))
        ray_accept(r, rho, best);
}

/* A horizontal half-line z = ze from the end vertex (xe, ze) toward
 * dir * infinity (dir = -1: before the first vertex, +1: after the last). */
static void ray_halfline(const ray *r, double xe, double ze, int dir, double *best)
{
    double se = ray_side(r, xe, ze);
    double re = ray_param(r, xe, ze);
    /* Side of the far end: s = ux (ze - pz) - uz (dir * inf - px). */
    double sf = r->uz != 0 ? -dir * r->uz : r->ux * (ze - r->pz);
    if ((sf > 0 && se > 0) || (sf < 0 && se < 0))
        return;
    double rho;
    if (se == 0 && sf == 0) {
        /* The ray runs along the half-line (uz = 0, so ux != 0): nearer end. */
        if ((r->ux > 0) == (dir > 0))
            rho = re; /* moving out along it: it starts at the end vertex */
        else
            return; /* it came from infinity: no first point */
    } else if (se == 0) {
        rho = re;
    } else {
        rho = (ze - r->pz) / r->uz; /* uz != 0 here: sf has the sign of -dir uz */
    }
    ray_accept(r, rho, best);
}

/* z of the ray at x (ux != 0), the ray clamped to rho in [0, rho_max]. */
static double ray_z_at(const ray *r, double xq)
{
    double rho = (xq - r->px) / r->ux;
    if (rho < 0)
        rho = 0;
    if (rho > r->rho_max)
        rho = r->rho_max;
    return r->pz + rho * r->uz;
}

int bs_profile_ray(const bs_profile *p, double x0, double z0, double ux, double uz,
                   double rho_max, double *rho)
{
    const size_t B = BS_PROFILE_BLOCK;
    const double *x = p->x, *z = p->z;
    size_t n = p->n;
    ray r = {x0, z0, ux, uz, ux * ux + uz * uz, rho_max};
    double best = INFINITY;

    if (!(rho_max > 0) || !(r.uu > 0) || !isfinite(x0) || !isfinite(z0) ||
        !isfinite(rho_max) || !isfinite(r.uu))
        return 0;

    double x1 = x0 + rho_max * ux;
    double xa = fmin(x0, x1), xb = fmax(x0, x1); /* m, x-range of the ray */
    /* Segments k with x[k+1] >= xa and x[k] <= xb, if there are any. */
    int have_segments = n >= 2 && xb >= x[0] && xa <= x[n - 1];
    size_t ks = 0, ke = 0;
    if (have_segments) {
        size_t lb = profile_lower_bound(p, xa);
        ks = lb == 0 ? 0 : lb - 1;
        ke = bs_profile_locate(p, xb);
        if (ke > n - 2)
            ke = n - 2;
        if (ks > ke)
            have_segments = 0;
    }

    if (ux == 0) {
        /* Vertical ray: every segment touching x0 (vertical faces at x0
         * included) and the half-lines that reach x0. Few; take the least. */
        if (x0 <= x[0])
            ray_halfline(&r, x[0], z[0], -1, &best);
        if (x0 >= x[n - 1])
            ray_halfline(&r, x[n - 1], z[n - 1], +1, &best);
        if (have_segments)
            for (size_t k = ks; k <= ke; k++)
                ray_segment(&r, p, k, &best);
    } else {
        /* Along the ray rho grows with x when ux > 0 (falls when ux < 0), and
         * the pieces of the road are ordered in x: visit them in the ray's
         * direction and stop at the first piece with a crossing. */
        int fwd = ux > 0;
        ray_halfline(&r, fwd ? x[0] : x[n - 1], fwd ? z[0] : z[n - 1], fwd ? -1 : +1, &best);
        if (best == INFINITY && have_segments) {
            size_t bs = ks / B, be = ke / B, nb = be - bs + 1;
            /* m, generous bound on the rounding of the ray's z below, so
             * that no block the ray touches is skipped. */
            double slack = 16 * DBL_EPSILON * (fabs(z0) + fabs(uz) * rho_max + 1);
            for (size_t i = 0; i < nb && best == INFINITY; i++) {
                size_t b = fwd ? bs + i : be - i;
                size_t klo = b * B > ks ? b * B : ks;
                size_t khi = b * B + B - 1 < ke ? b * B + B - 1 : ke;
                /* The block's segments use vertices klo..khi+1, within the
                 * block's vertices plus the next block's first. */
                double zmax = p->block_zmax[b];
                if (b * B + B < n)
                    zmax = fmax(zmax, z[b * B + B]);
                double xl = fmax(xa, x[klo]), xr = fmin(xb, x[khi + 1]);
                double zray = fmin(ray_z_at(&r, xl), ray_z_at(&r, xr));
                if (zmax < zray - slack * (1 + fabs(zmax)))
                    continue; /* the ray stays above this block */
                for (size_t k = klo; k <= khi; k++)
                    ray_segment(&r, p, k, &best);
            }
        }
        if (best == INFINITY)
            ray_halfline(&r, fwd ? x[n - 1] : x[0], fwd ? z[n - 1] : z[0], fwd ? +1 : -1, &best);
    }

    if (best == INFINITY)
        return 0;
    if (rho)
        *rho = best;
    return 1;
}

int bs_profile_flat_under(const bs_profile *p, double xl, double xr, double *zg)
{
    size_t h = SIZE_MAX;
    return bs_profile_flat_under_near(p, xl, xr, zg, &h);
}

int bs_profile_flat_under_near(const bs_profile *p, double xl, double xr, double *zg,
                               size_t *hint)
{
    const double *X = p->x, *Z = p->z;
    size_t n = p->n;
    if (xr < X[0]) {
        *zg = Z[0];
        return 1;
    }
    if (xl > X[n - 1]) {
        *zg = Z[n - 1];
        return 1;
    }
    return bs_profile_flat_under_within(p, xl, xr, zg, hint);
}

int bs_profile_flat_under_within(const bs_profile *p, double xl, double xr, double *zg,
                                 size_t *hint)
{
    const double *X = p->x, *Z = p->z;
    size_t n = p->n;
    /* vertices k0..k1 bound the window (the flat extensions continue the
     * end heights); it is level if they all share one height */
    size_t k0 = xl < X[0] ? 0 : bs_profile_locate_near(p, xl, hint);
    const double z0 = Z[k0];
    /* walk to the last vertex k1 (x < xr, then a face right at xr), giving
     * up at the first other height or past 16 vertices (not worth scanning:
     * the general path is exact too) */
    size_t k1 = k0;
    while (k1 + 1 < n && X[k1] < xr) {
        k1++;
        if (Z[k1] != z0 || k1 - k0 > 16)
            return 0;
    }
    while (k1 + 1 < n && X[k1 + 1] == X[k1]) { /* a face right at xr */
        k1++;
        if (Z[k1] != z0 || k1 - k0 > 16)
            return 0;
    }
    *zg = z0;
    return 1;
}

/* Squared distance from (px, pz) to the segment from a to b. */
static double segment_dist2(double ax, double az, double bx, double bz, double px, double pz)
{
    double wx = bx - ax, wz = bz - az, ux = px - ax, uz = pz - az;
    double ww = wx * wx + wz * wz, uw = ux * wx + uz * wz;
    if (uw <= 0 || ww == 0)
        return ux * ux + uz * uz;
    if (uw >= ww)
        return (px - bx) * (px - bx) + (pz - bz) * (pz - bz);
    double c = ux * wz - uz * wx;
    return c * c / ww;
}

/* The segments bs_profile_level_in_disk_near looks at on each side before
 * it gives up (the general path is exact too): a bound on its work. */
#define LEVEL_SCAN_MAX 256

/* The ground of segments i from k on, stepping by dir (+1 right, -1 left,
 * segment i from vertex i to i + dir), while they reach into the disk's
 * x-range: 0 at the first that is not level at z0 and comes within r2 of
 * the centre, or past LEVEL_SCAN_MAX of them. The flat extension past the end vertex needs no test: it
 * starts at that vertex, whose distance the last segment's covers (or it
 * is the level z0 itself). */
static int level_side(const bs_profile *p, long k, int dir, double xc, double zc, double r,
                      double r2, double z0)
{
    const double *X = p->x, *Z = p->z;
    const long n = (long)p->n;
    for (long i = k; i + dir >= 0 && i + dir < n; i += dir) {
        if (dir > 0 ? !(X[i] < xc + r) : !(X[i] > xc - r))
            return 1;
        if ((i - k) * dir >= LEVEL_SCAN_MAX)
            return 0;
        if (Z[i] == z0 && Z[i + dir] == z0)
            continue;
        if (!(segment_dist2(X[i], Z[i], X[i + dir], Z[i + dir], xc, zc) > r2))
            return 0;
    }
    return 1;
}

int bs_profile_level_in_disk_near(const bs_profile *p, double xc, double zc, double r,
                                  double *zg, size_t *hint)
{
    const double *X = p->x, *Z = p->z;
    const long n = (long)p->n;
    double z0;
    long kl, kr; /* the first vertices left and right of the level stretch under xc */
    if (xc < X[0]) {
        z0 = Z[0];
        kl = -1;
        kr = 0;
    } else if (xc > X[n - 1]) {
        z0 = Z[n - 1];
        kl = n - 1;
        kr = n;
    } else {
        long k = (long)bs_profile_locate_near(p, xc, hint);
        if (k + 1 >= n || Z[k] != Z[k + 1] || X[k] == xc)
            return 0; /* not inside a level segment: the general path decides */
        z0 = Z[k];
        kl = k;
        kr = k + 1;
    }
    if (!(zc > z0) || !(r > 0))
        return 0;
    /* a margin far above the rounding of the distances: closer than that
     * counts as inside */
    const double r2 = r * r * (1 + 1e-9);
    if (kr < n && !level_side(p, kr, 1, xc, zc, r, r2, z0))
        return 0;
    if (kl >= 0 && !level_side(p, kl, -1, xc, zc, r, r2, z0))
        return 0;
    *zg = z0;
    return 1;
}

size_t bs_profile_segments(const bs_profile *p, double xl, double xr, bs_segment_fn fn, void *user)
{
    const double *X = p->x, *Z = p->z;
    size_t n = p->n, count = 0;
    if (xl < X[0]) {
        fn(xl - 1.0, Z[0], X[0], Z[0], user);
        count++;
    }
    size_t k = xl < X[0] ? 0 : bs_profile_locate(p, xl);
    for (; k + 1 < n && X[k] < xr; k++) {
        fn(X[k], Z[k], X[k + 1], Z[k + 1], user);
        count++;
    }
    if (xr > X[n - 1]) {
        fn(X[n - 1], Z[n - 1], xr + 1.0, Z[n - 1], user);
        count++;
    }
    return count;
}

typedef struct closest_ctx {
    double x0, z0, best2, cx, cz;
} closest_ctx;

static void closest_segment(double ax, double az, double bx, double bz, void *user)
{
    closest_ctx *c = user;
    double wx = bx - ax, wz = bz - az, px = ax - c->x0, pz = az - c->z0;
    double ww = wx * wx + wz * wz;
    double s = ww > 0 ? -(px * wx + pz * wz) / ww : 0.0;
    if (s < 0)
        s = 0;
    else if (s > 1)
        s = 1;
    double qx = px + s * wx, qz = pz + s * wz;
    double d2 = qx * qx + qz * qz;
    if (d2 < c->best2) {
        c->best2 = d2;
        c->cx = c->x0 + qx;
        c->cz = c->z0 + qz;
    }
}

int bs_profile_closest(const bs_profile *p, double x0, double z0, double rmax, double *dist,
                       double *cx, double *cz)
{
    closest_ctx c = {x0, z0, rmax * rmax, 0, 0};
    int found = 0;
    double before = c.best2;
    bs_profile_segments(p, x0 - rmax, x0 + rmax, closest_segment, &c);
    found = c.best2 < before;
    if (found) {
        *dist = sqrt(c.best2);
        *cx = c.cx;
        *cz = c.cz;
    }
    return found;
}
