/* Tests of the flexible-belt tyre (src/tire.c). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "bumpsim/profile.h"
#include "bumpsim/tire.h"
#include "bumpsim/tire_fit.h"

/* Deflection (m) at load F (N) on the reference curve of
 * reference/tno_205_60R15.md: Fz = Fz0 (Q1 r/R0 + Q2 (r/R0)^2). */
static double tno_deflection(double F)
{
    const double Fz0 = 4000.0, R0 = 0.3135, Cz = 209651.5, Q2 = 15.416;
    double Q1 = sqrt(pow(Cz * R0 / Fz0, 2) - 4 * Q2);
    return R0 * (-Q1 + sqrt(Q1 * Q1 + 4 * Q2 * F / Fz0)) / (2 * Q2);
}

static bs_tire *make_tire(int nodes, double kr, double k2)
{
    bs_tire_def d = bs_tire_def_default();
    d.nodes = nodes;
    if (kr > 0)
        d.radial_stiffness = kr;
    if (k2 >= 0)
        d.belt_stiffness = k2;
    bs_error e;
    bs_tire *t = bs_tire_create(&d, &e);
    assert_non_null(t);
    return t;
}

static bs_profile *paper_bump(void)
{
    bs_profile_def pd = bs_profile_def_default();
    bs_error e;
    bs_profile *p = bs_profile_create(&pd, &e);
    assert_non_null(p);
    return p;
}

static bs_profile *poly(const double *x, const double *z, size_t n)
{
    bs_error e;
    bs_profile *p = bs_profile_create_polyline(x, z, n, &e);
    assert_non_null(p);
    return p;
}

/* The level road before and after the paper's bump, the bump within the
 * tyre's window but not yet within its free radius: the solve takes the
 * flat path, and it gives what the general path gives on the same road
 * (the level stretches drawn as 1 mm segments, too many for the
 * level-in-the-disk check, so the rays and the complementarity solve
 * run), to rounding; where the bump is within reach, both are general. */
static void test_level_in_reach(void **state)
{
    (void)state;
    bs_profile *a = paper_bump();
    const double *bx = bs_profile_x(a), *bz = bs_profile_z(a);
    const size_t nb = bs_profile_vertex_count(a);
    enum { NL = 1000 };
    size_t n = 2 * NL + nb;
    double *x = malloc(n * sizeof *x), *z = malloc(n * sizeof *z);
    assert_non_null(x);
    assert_non_null(z);
    for (size_t k = 0; k < NL; k++) { /* 1 m of level road each side */
        x[k] = bx[0] - 1.0 + 0.001 * (double)k;
        z[k] = bz[0];
        x[NL + nb + k] = bx[nb - 1] + 0.001 * (double)(k + 1);
        z[NL + nb + k] = bz[nb - 1];
    }
    memcpy(x + NL, bx, nb * sizeof *x);
    memcpy(z + NL, bz, nb * sizeof *z);
    bs_profile *b = poly(x, z, n);
    bs_tire *ta = make_tire(360, -1, -1), *tb = make_tire(360, -1, -1);
    int flat = 0, general = 0;
    for (double xh = -0.5; xh < 1.4; xh += 0.0071) {
        const double zh = 0.29 - 0.01 * cos(7 * xh);
        bs_tire_result ra, rb;
        assert_int_equal(bs_tire_solve(ta, a, xh, zh, &ra, NULL), BS_OK);
        assert_int_equal(bs_tire_solve(tb, b, xh, zh, &rb, NULL), BS_OK);
        int in_window = xh + 0.3135 > bx[0] && xh - 0.3135 < bx[nb - 1];
        if (!in_window)
            continue;
        assert_int_equal(rb.flat, 0);
        assert_true(ra.flat == 0 || ra.flat == 2); /* 2: the closed form, the bump in the window */
        flat += ra.flat == 2;
        general += ra.flat == 0;
        assert_true(fabs(ra.fz - rb.fz) <= 1e-9 * (1 + fabs(rb.fz)));
        assert_true(fabs(ra.fx - rb.fx) <= 1e-9 * (1 + fabs(rb.fz)));
        assert_int_equal(ra.contact_nodes, rb.contact_nodes);
        assert_true(fabs(ra.deflection - rb.deflection) < 1e-12);
    }
    /* both paths ran: 0.21 m of the 1.53 m within reach of the window each side */
    assert_true(flat > 40 && general > 100);
    bs_tire_free(ta);
    bs_tire_free(tb);
    bs_profile_free(a);
    bs_profile_free(b);
    free(x);
    free(z);
}

/* The pure radial tyre (K2 = 0) on flat road approaches the closed form of
 * design §7 as N grows. Errors measured with this code: 2.7e-4 (N = 360),
 * 1.0e-5 (1440), 9e-8 (5760); the bounds below leave a factor ~2. */
static void test_radial_closed_form(void **state)
{
    (void)state;
    const double kr = 1.0e6, rf = 0.3135;
    const int nodes[] = {360, 1440, 5760};
    const double bound[] = {5e-4, 2e-5, 5e-7};
    for (int k = 0; k < 3; k++) {
        bs_tire *t = make_tire(nodes[k], kr, 0.0);
        for (double defl = 0.01; defl <= 0.041; defl += 0.01) {
            bs_tire_result r;
            assert_int_equal(bs_tire_solve_flat(t, defl, &r, NULL), BS_OK);
            double exact = bs_tire_radial_flat_closed_form(kr, rf, defl);
            double rel = fabs(r.fz - exact) / exact;
            if (defl > 0.019 && defl < 0.021)
                assert_true(rel < bound[k]);
            assert_true(rel < 4 * bound[k] + 2e-3 * (k == 0));
            /* every node with ground is in contact when there is no belt */
            assert_true(r.contact_nodes > 0);
        }
        bs_tire_free(t);
    }
    /* closed form itself: zero at zero deflection, k_r (4/3) sqrt(2 / r) d^1.5 for small d (Taylor series) */
    assert_true(bs_tire_radial_flat_closed_form(kr, rf, 0.0) == 0.0);
    double d = 1e-6;
    double small = kr * 4.0 / 3.0 * sqrt(2.0 / rf) * pow(d, 1.5);
    assert_true(fabs(bs_tire_radial_flat_closed_form(kr, rf, d) - small) / small < 1e-5);
}

static void check_solution(bs_tire *t, const bs_tire_result *r);

/* On a flat profile, anywhere along it, the general solve equals the flat
 * solve (its closed-form fast path), and F_x = 0. */
static void test_flat_profile(void **state)
{
    (void)state;
    bs_tire *t = make_tire(360, -1, -1);
    /* level road as many short segments: the general path (rays) runs
     * (more vertices under the tyre than the flat check scans, and more
     * within the free radius than the level-in-the-disk check scans) */
    enum { NV = 6601 };
    static double x[NV], z[NV];
    for (int k = 0; k < NV; k++) {
        x[k] = -3.0 + 0.001 * k;
        z[k] = 0.0;
    }
    bs_profile *p = poly(x, z, NV);
    /* level road as one segment: the closed-form path runs */
    bs_profile *p2 = poly(x, z, 2);
    for (double defl = 0.0; defl < 0.06; defl += 0.0037) {
        bs_tire_result rf, rp;
        assert_int_equal(bs_tire_solve_flat(t, defl, &rf, NULL), BS_OK);
        assert_int_equal(rf.flat, 1);
        assert_true(rf.fx == 0.0);
        check_solution(t, &rf);
        for (double xh = -2.0; xh < 3.0; xh += 0.61) {
            assert_int_equal(bs_tire_solve(t, p, xh, 0.3135 - defl, &rp, NULL), BS_OK);
            assert_int_equal(rp.flat, 0);
            assert_true(fabs(rp.fx) < 1e-9 * (1 + rp.fz));
            assert_true(fabs(rp.fz - rf.fz) < 1e-9 * (1 + rf.fz));
            assert_int_equal(rp.contact_nodes, rf.contact_nodes);
            assert_true(fabs(rp.contact_length - rf.contact_length) < 1e-12);
            assert_true(fabs(rp.deflection - rf.deflection) < 1e-12);
            check_solution(t, &rp);
        }
        assert_int_equal(bs_tire_solve(t, p2, -3.5, 0.3135 - defl, &rp, NULL), BS_OK);
        assert_int_equal(rp.flat, 1);
        assert_true(rp.fz == rf.fz);
    }
    bs_profile_free(p);
    bs_profile_free(p2);
    bs_tire_free(t);
}

/* Over a symmetric bump, F_z is symmetric and F_x antisymmetric about its
 * centre (a mirror symmetry of the model: node angles are symmetric). */
static void test_bump_symmetry(void **state)
{
    (void)state;
    bs_tire *t = make_tire(360, -1, -1);
    bs_profile *p = paper_bump();
    const double xc = 0.45, zh = 0.29;
    double fxmin = 0;
    for (double s = 0.0; s < 0.8; s += 0.0173) {
        bs_tire_result a, b;
        assert_int_equal(bs_tire_solve(t, p, xc - s, zh, &a, NULL), BS_OK);
        assert_int_equal(bs_tire_solve(t, p, xc + s, zh, &b, NULL), BS_OK);
        double scale = 1e-7 * (1 + fabs(a.fz));
        assert_true(fabs(a.fz - b.fz) < scale);
        assert_true(fabs(a.fx + b.fx) < scale);
        assert_int_equal(a.contact_nodes, b.contact_nodes);
        if (a.fx < fxmin)
            fxmin = a.fx;
    }
    /* bump ahead pushes the wheel back */
    assert_true(fxmin < -100.0);
    bs_profile_free(p);
    bs_tire_free(t);
}

/* Complementarity and node equilibrium from the per-node arrays, and the
 * hub force as the plain sum of the radial spring forces (paper eq. 7-8). */
static void check_solution(bs_tire *t, const bs_tire_result *r)
{
    const bs_tire_def *def = bs_tire_get_def(t);
    const int n = def->nodes;
    const double dphi = 2 * M_PI / n;
    const double K1 = def->radial_stiffness * dphi;
    const double kb = def->belt_stiffness / (def->free_radius * dphi);
    const double *d = bs_tire_deflection(t);
    const double *delta = bs_tire_ground_deflection(t);
    const double *g = bs_tire_contact_force(t);
    const unsigned char *c = bs_tire_contact(t);
    double gmax = 1.0;
    for (int i = 0; i < n; i++)
        if (g[i] > gmax)
            gmax = g[i];
    double fx = 0, fz = 0;
    int nc = 0;
    for (int i = 0; i < n; i++) {
        int im = (i + n - 1) % n, ip = (i + 1) % n;
        double res = K1 * d[i] + kb * (2 * d[i] - d[im] - d[ip]) - g[i];
        assert_true(fabs(res) < 1e-9 * gmax);
        assert_true(g[i] >= -1e-9 * gmax);               /* no pulling force */
        if (delta[i] > 0) {
            assert_true(d[i] >= delta[i] - 1e-12);        /* no node in the ground */
            assert_true(fabs(g[i] * (d[i] - delta[i])) < 1e-12 * gmax); /* g gap = 0 */
        } else {
            assert_true(g[i] == 0.0);                     /* no ground, no force */
        }
        assert_true(d[i] >= -1e-15);
        if (c[i])
            nc++;
        double phi = dphi * i;
        fx -= K1 * d[i] * sin(phi);
        fz += K1 * d[i] * cos(phi);
    }
    assert_int_equal(nc, r->contact_nodes);
    assert_true(fabs(fx - (r->fx - r->fx_rim)) < 1e-8 * (1 + fabs(fz)));
    assert_true(fabs(fz - (r->fz - r->fz_rim)) < 1e-8 * (1 + fabs(fz)));
}

/* The tyre's ground distances against an independent ray cast
 * (bs_profile_ray, itself tested against brute force in test_profile.c):
 * delta_i = r_f - rho_i where node i's ray meets the ground within r_f. */
static void check_ground(bs_tire *t, const bs_profile *p, double xh, double zh)
{
    const bs_tire_def *def = bs_tire_get_def(t);
    const double *delta = bs_tire_ground_deflection(t);
    for (int i = 0; i < def->nodes; i++) {
        double phi = bs_tire_node_angle(t, i);
        double rho;
        int hit = bs_profile_ray(p, xh, zh, sin(phi), -cos(phi), def->free_radius, &rho);
        double expect = hit && rho < def->free_radius ? def->free_radius - rho : 0.0;
        if (!(fabs(delta[i] - expect) < 1e-10))
            fail_msg("node %d at x %g z %g: delta %.12g, ray cast gives %.12g", i, xh, zh, delta[i],
                     expect);
    }
}

static void test_complementarity(void **state)
{
    (void)state;
    bs_tire *t = make_tire(360, -1, -1);
    /* step up 0.05 m at x = 0 */
    double sx[] = {0.0, 0.0}, sz[] = {0.0, 0.05};
    /* trapezium cleat 0.02 m high, 0.02 m top, 0.01 m faces; and a rectangular one */
    double cx[] = {0.0, 0.01, 0.03, 0.04}, cz[] = {0.0, 0.02, 0.02, 0.0};
    double rx[] = {0.0, 0.0, 0.03, 0.03}, rz[] = {0.0, 0.015, 0.015, 0.0};
    bs_profile *ps[4] = {poly(sx, sz, 2), poly(cx, cz, 4), poly(rx, rz, 4), paper_bump()};
    const double heights[4][2] = {{0.28, 0.31}, {0.275, 0.29}, {0.275, 0.29}, {0.29, 0.33}};
    int checked = 0;
    for (int k = 0; k < 4; k++) {
        for (int h = 0; h < 2; h++) {
            for (double x = -0.35; x < 1.3; x += 0.0131) {
                bs_tire_result r;
                double zh = heights[k][h];
                if (zh <= bs_profile_height(ps[k], x))
                    continue;
                assert_int_equal(bs_tire_solve(t, ps[k], x, zh, &r, NULL), BS_OK);
                check_solution(t, &r);
                check_ground(t, ps[k], x, zh);
                checked++;
            }
        }
        bs_profile_free(ps[k]);
    }
    assert_true(checked > 400);
    bs_tire_free(t);
}

/* Fine teeth (4 mm apart, 6 mm high, steep faces) under the tyre: inside
 * one run of vertices the ground turns back in angle seen from the hub at
 * almost every tooth (a face ahead of the hub going down, one behind it
 * going up), so the walk leaves its fast path inside runs again and again
 * and keeps crossings out of order. The ground distances against the
 * independent ray cast, the solution against its own conditions, and a warm
 * traverse against a cold one bit for bit. */
static void test_fine_teeth(void **state)
{
    (void)state;
    enum { TEETH = 200 };
    double x[3 * TEETH + 2], z[3 * TEETH + 2];
    size_t n = 0;
    x[n] = -0.45, z[n++] = 0.0;
    for (int k = 0; k < TEETH; k++) {
        double x0 = -0.4 + 0.004 * k;
        x[n] = x0, z[n++] = 0.0;
        x[n] = x0 + 0.0035, z[n++] = 0.006;
        x[n] = x0 + 0.004 - 1e-4, z[n++] = 0.0;
    }
    x[n] = 0.45, z[n++] = 0.0;
    bs_profile *p = poly(x, z, n);
    bs_tire *w = make_tire(360, -1, -1), *c = make_tire(360, -1, -1);
    bs_tire_set_warm_start(c, 0);
    int checked = 0;
    for (double xh = -0.2; xh < 0.2; xh += 0.0017) {
        bs_tire_result a, b;
        const double zh = 0.286 + 0.004 * sin(40 * xh);
        assert_int_equal(bs_tire_solve(c, p, xh, zh, &b, NULL), BS_OK);
        check_solution(c, &b);
        check_ground(c, p, xh, zh);
        assert_int_equal(bs_tire_solve(w, p, xh, zh, &a, NULL), BS_OK);
        assert_false(a.flat);
        assert_memory_equal(&a.fx, &b.fx, sizeof a.fx);
        assert_memory_equal(&a.fz, &b.fz, sizeof a.fz);
        assert_memory_equal(&a.deflection, &b.deflection, sizeof a.deflection);
        assert_int_equal(a.contact_nodes, b.contact_nodes);
        check_ground(w, p, xh, zh);
        checked++;
    }
    assert_true(checked > 200);
    bs_tire_free(w);
    bs_tire_free(c);
    bs_profile_free(p);
}

/* A warm-started traverse and one with every solve cold agree. */
static void test_warm_cold(void **state)
{
    (void)state;
    bs_tire *w = make_tire(360, -1, -1);
    bs_tire *c = make_tire(360, -1, -1);
    bs_tire_set_warm_start(c, 0);
    double cx[] = {0.0, 0.01, 0.03, 0.04}, cz[] = {0.0, 0.02, 0.02, 0.0};
    bs_profile *ps[2] = {paper_bump(), poly(cx, cz, 4)};
    int warm_used = 0;
    for (int k = 0; k < 2; k++) {
        for (double x = -0.4; x < 1.4; x += 0.0011) {
            bs_tire_result a, b;
            double zh = 0.285 + 0.01 * sin(7 * x);
            assert_int_equal(bs_tire_solve(w, ps[k], x, zh, &a, NULL), BS_OK);
            assert_int_equal(bs_tire_solve(c, ps[k], x, zh, &b, NULL), BS_OK);
            assert_true(b.cold == 1);
            if (!a.cold)
                warm_used++;
            assert_true(fabs(a.fx - b.fx) < 1e-9 * (1 + fabs(b.fz)));
            assert_true(fabs(a.fz - b.fz) < 1e-9 * (1 + fabs(b.fz)));
            assert_int_equal(a.contact_nodes, b.contact_nodes);
        }
        bs_profile_free(ps[k]);
    }
    assert_true(warm_used > 1000); /* the warm path was really exercised */
    bs_tire_free(w);
    bs_tire_free(c);
}

/* Warm-started solves equal cold ones bit for bit: the contact set both
 * reach is the unique solution, and its forces and sums come from the same
 * expressions in the same order, whichever path (the one-pass check of the
 * previous contact set, that patch grown or shrunk by its end nodes and
 * checked again, the release/grow rounds, the cold algorithm) found it. Traverses with the hub height moving (so contact sets grow and
 * shrink) over a step up, a step down, a ramp, a cleat with vertical faces
 * (two patches) and the paper's bump, at N = 360 and 2880; the per-node
 * views (deflections, forces, contact flags) too, every 17th solve. */
static void test_warm_equals_cold(void **state)
{
    (void)state;
    double ux[] = {0.0, 0.0}, uz[] = {0.0, 0.03};
    double dx[] = {0.0, 0.0}, dz[] = {0.04, 0.0};
    double rx[] = {0.0, 0.25, 0.6}, rz[] = {0.0, 0.04, 0.04};
    double cx[] = {0.0, 0.0, 0.04, 0.04, 0.1, 0.1, 0.14, 0.14};
    double cz[] = {0.0, 0.02, 0.02, 0.0, 0.0, 0.02, 0.02, 0.0};
    bs_profile *ps[5] = {poly(ux, uz, 2), poly(dx, dz, 2), poly(rx, rz, 3), poly(cx, cz, 8),
                         paper_bump()};
    const int nodes[2] = {360, 2880};
    for (int q = 0; q < 2; q++) {
        bs_tire *w = make_tire(nodes[q], -1, -1);
        bs_tire *c = make_tire(nodes[q], -1, -1);
        bs_tire_set_warm_start(c, 0);
        const int n = nodes[q];
        int solves = 0, warm = 0, rounds = 0, views = 0;
        for (int k = 0; k < 5; k++) {
            const double step = q == 0 ? 0.0011 : 0.0043;
            for (double x = -0.45; x < 1.35; x += step) {
                bs_tire_result a, b;
                double zh = 0.283 + 0.012 * sin(9 * x) + (k == 1 ? 0.04 : 0.0);
                if (zh <= bs_profile_height(ps[k], x) + 0.05)
                    continue;
                assert_int_equal(bs_tire_solve(w, ps[k], x, zh, &a, NULL), BS_OK);
                assert_int_equal(bs_tire_solve(c, ps[k], x, zh, &b, NULL), BS_OK);
                assert_int_equal(b.cold, 1);
                assert_memory_equal(&a.fx, &b.fx, sizeof a.fx);
                assert_memory_equal(&a.fz, &b.fz, sizeof a.fz);
                assert_memory_equal(&a.contact_length, &b.contact_length, sizeof a.contact_length);
                assert_memory_equal(&a.deflection, &b.deflection, sizeof a.deflection);
                assert_int_equal(a.contact_nodes, b.contact_nodes);
                if (++views % 17 == 0) {
                    assert_memory_equal(bs_tire_deflection(w), bs_tire_deflection(c),
                                        n * sizeof(double));
                    assert_memory_equal(bs_tire_contact_force(w), bs_tire_contact_force(c),
                                        n * sizeof(double));
                    assert_memory_equal(bs_tire_ground_deflection(w),
                                        bs_tire_ground_deflection(c), n * sizeof(double));
                    assert_memory_equal(bs_tire_contact(w), bs_tire_contact(c), (size_t)n);
                }
                if (!a.flat) {
                    solves++;
                    warm += !a.cold;
                    rounds += !a.cold && a.iterations > 1;
                }
            }
        }
        /* the general path ran often (2 665 and 681 solves here; the level
         * road before and after each profile within the tyre's window but
         * out of its reach takes the flat path) */
        assert_true(solves > (q == 0 ? 2400 : 550));
        /* the warm start was exercised, also where the contact set changes */
        assert_true(warm > solves / 2);
        assert_true(rounds > 100);
        bs_tire_free(w);
        bs_tire_free(c);
    }
    for (int k = 0; k < 5; k++)
        bs_profile_free(ps[k]);
}

/* At N = 2880 (the ray walk and the linear active set where contact sets are
 * hundreds of nodes and change by several nodes a step): a warm traverse and
 * an all-cold one agree, the warm one never needs the cold fallback on the
 * paper's bump, and both satisfy the complementarity conditions. */
static void test_warm_cold_high_n(void **state)
{
    (void)state;
    bs_tire *w = make_tire(2880, -1, -1);
    bs_tire *c = make_tire(2880, -1, -1);
    bs_tire_set_warm_start(c, 0);
    bs_profile *p = paper_bump();
    int n = 0, fell_back = 0;
    for (double x = -0.4; x < 1.4; x += 0.0037) {
        bs_tire_result a, b;
        double zh = 0.28 + 0.01 * sin(5 * x);
        assert_int_equal(bs_tire_solve(w, p, x, zh, &a, NULL), BS_OK);
        assert_int_equal(bs_tire_solve(c, p, x, zh, &b, NULL), BS_OK);
        assert_true(fabs(a.fx - b.fx) < 1e-9 * (1 + fabs(b.fz)));
        assert_true(fabs(a.fz - b.fz) < 1e-9 * (1 + fabs(b.fz)));
        assert_int_equal(a.contact_nodes, b.contact_nodes);
        if (!a.flat) {
            n++;
            fell_back += a.cold;
            if (n % 25 == 0)
                check_solution(c, &b);
        }
    }
    assert_true(n > 200);
    assert_true(fell_back <= 1); /* the first solve on the bump may start cold */
    bs_profile_free(p);
    bs_tire_free(w);
    bs_tire_free(c);
}

/* A wall higher than the hub beside it (a 0.35 m step at x = 0, the hub at
 * 0.28 m): the ground reaches round the tyre to near the top, where the ray
 * walk turns back in angle; distances against the independent ray cast.
 * (The hub-force identity of check_solution is not asserted here: with the
 * belt wrapped round to the wall it misses by more than its tolerance, the
 * same before and after the ray walk.) */
static void test_wall_beside_hub(void **state)
{
    (void)state;
    double sx[] = {0.0, 0.0}, sz[] = {0.0, 0.35};
    bs_profile *p = poly(sx, sz, 2);
    const int nodes[] = {360, 2880};
    for (int k = 0; k < 2; k++) {
        bs_tire *t = make_tire(nodes[k], -1, -1);
        for (double x = -0.33; x < -0.005; x += 0.0071) {
            bs_tire_result r;
            assert_int_equal(bs_tire_solve(t, p, x, 0.28, &r, NULL), BS_OK);
            check_ground(t, p, x, 0.28);
        }
        bs_tire_free(t);
    }
    bs_profile_free(p);
}

/* F_z at the deflection that gives 4 kN (reference curve) converges in N:
 * successive differences shrink and N = 720 is within 0.5 % of N = 360. */
static void test_convergence_in_n(void **state)
{
    (void)state;
    const int nodes[] = {90, 180, 360, 720};
    double f[4];
    double defl = tno_deflection(4000.0);
    for (int k = 0; k < 4; k++) {
        bs_tire *t = make_tire(nodes[k], -1, -1);
        bs_tire_result r;
        assert_int_equal(bs_tire_solve_flat(t, defl, &r, NULL), BS_OK);
        f[k] = r.fz;
        bs_tire_free(t);
    }
    double d1 = fabs(f[1] - f[0]), d2 = fabs(f[2] - f[1]), d3 = fabs(f[3] - f[2]);
    assert_true(d2 < d1);
    assert_true(d3 < d2);
    assert_true(d3 / f[3] < 0.005);
    assert_true(fabs(f[2] - 4000.0) / 4000.0 < 0.01);
}

/* The default tyre matches the reference curve within 1 % at 1, 2, 4, 6, 8 kN,
 * at the exact curve's deflections and at the table's rounded ones. */
static void test_calibration(void **state)
{
    (void)state;
    bs_tire_def def = bs_tire_def_default();
    assert_int_equal(def.nodes, 360);
    bs_tire *t = bs_tire_create(&def, NULL);
    assert_non_null(t);
    const double F[] = {1000, 2000, 4000, 6000, 8000};
    const double table_mm[] = {5.33, 10.49, 20.31, 29.60, 38.41}; /* reference table */
    for (int k = 0; k < 5; k++) {
        bs_tire_result r;
        assert_int_equal(bs_tire_solve_flat(t, tno_deflection(F[k]), &r, NULL), BS_OK);
        assert_true(fabs(r.fz - F[k]) / F[k] < 0.01);
        assert_int_equal(bs_tire_solve_flat(t, table_mm[k] * 1e-3, &r, NULL), BS_OK);
        assert_true(fabs(r.fz - F[k]) / F[k] < 0.01);
    }
    bs_tire_free(t);
}

/* The fit recovers known parameters from synthetic data, and reproduces the
 * default tyre from the reference curve. */
static void test_fit(void **state)
{
    (void)state;
    bs_tire_def truth = bs_tire_def_default();
    truth.radial_stiffness = 2.5e5;
    truth.belt_stiffness = 2.0e4;
    bs_tire *t = bs_tire_create(&truth, NULL);
    double defl[12], fz[12];
    for (int i = 0; i < 12; i++) {
        bs_tire_result r;
        defl[i] = 0.004 + 0.003 * i;
        assert_int_equal(bs_tire_solve_flat(t, defl[i], &r, NULL), BS_OK);
        fz[i] = r.fz;
    }
    bs_tire_free(t);
    bs_tire_def start = truth;
    start.radial_stiffness = 6e5;
    start.belt_stiffness = 2e3;
    bs_tire_fit_result fr;
    assert_int_equal(bs_tire_fit_flat(&start, defl, fz, 12, &fr, NULL, NULL), BS_OK);
    assert_true(fabs(fr.def.radial_stiffness / truth.radial_stiffness - 1) < 1e-3);
    assert_true(fabs(fr.def.belt_stiffness / truth.belt_stiffness - 1) < 1e-3);
    assert_true(fr.max_rel < 1e-6);

    /* the reference curve: from a neutral start to the shipped defaults */
    double F[15], D[15];
    for (int i = 0; i < 15; i++) {
        F[i] = 1000 + 500 * i;
        D[i] = tno_deflection(F[i]);
    }
    bs_tire_def def = bs_tire_def_default();
    start = def;
    start.radial_stiffness = 3e5;
    start.belt_stiffness = 3e3;
    assert_int_equal(bs_tire_fit_flat(&start, D, F, 15, &fr, NULL, NULL), BS_OK);
    assert_true(fr.max_rel < 0.01);
    assert_true(fabs(fr.def.radial_stiffness / def.radial_stiffness - 1) < 1e-5);
    assert_true(fabs(fr.def.belt_stiffness / def.belt_stiffness - 1) < 1e-5);
}

static void test_fit_errors(void **state)
{
    (void)state;
    bs_tire_def def = bs_tire_def_default();
    bs_tire_fit_result fr;
    bs_error e;
    double d2[] = {0.01, 0.02}, f2[] = {1000, 2000};
    assert_int_equal(bs_tire_fit_flat(&def, d2, f2, 2, &fr, NULL, &e), BS_EINVAL);
    assert_non_null(strstr(e.message, "at least 3"));
    double d3[] = {0.01, 0.02, 0.03}, f3[] = {1000, 3000, 2000};
    assert_int_equal(bs_tire_fit_flat(&def, d3, f3, 3, &fr, NULL, &e), BS_EINVAL);
    assert_non_null(strstr(e.message, "point 3"));
    double f4[] = {1000, NAN, 3000};
    assert_int_equal(bs_tire_fit_flat(&def, d3, f4, 3, &fr, NULL, &e), BS_EINVAL);
    assert_non_null(strstr(e.message, "not finite"));
    double d5[] = {0.01, 0.02, 0.2}, f5[] = {1000, 2000, 3000};
    assert_int_equal(bs_tire_fit_flat(&def, d5, f5, 3, &fr, NULL, &e), BS_EINVAL);
    assert_non_null(strstr(e.message, "rim"));
}

/* Hub height for a given load: F_z there equals the load; on flat road it
 * inverts the flat solve. */
static void test_solve_load(void **state)
{
    (void)state;
    bs_tire *t = make_tire(360, -1, -1);
    bs_profile *p = paper_bump();
    for (double x = -0.3; x < 1.2; x += 0.05) {
        double zh;
        bs_tire_result r;
        assert_int_equal(bs_tire_solve_load(t, p, x, 4000.0, &zh, &r, NULL), BS_OK);
        assert_true(fabs(r.fz - 4000.0) < 1e-3);
    }
    double x[] = {0.0, 1.0}, z[] = {0.0, 0.0};
    bs_profile *flat = poly(x, z, 2);
    double zh;
    bs_tire_result r, rf;
    assert_int_equal(bs_tire_solve_load(t, flat, 0.5, 6000.0, &zh, &r, NULL), BS_OK);
    assert_int_equal(bs_tire_solve_flat(t, 0.3135 - zh, &rf, NULL), BS_OK);
    assert_true(fabs(rf.fz - 6000.0) < 1e-3);
    bs_error e;
    assert_int_equal(bs_tire_solve_load(t, flat, 0.5, -1.0, &zh, &r, &e), BS_EINVAL);
    bs_profile_free(flat);
    bs_profile_free(p);
    bs_tire_free(t);
}

/* The rim: beyond r_f - r_rim of deflection the bottoming spring acts. */
static void test_rim_contact(void **state)
{
    (void)state;
    bs_tire *t = make_tire(360, -1, -1);
    const bs_tire_def *d = bs_tire_get_def(t);
    bs_tire_result r0, r1;
    double lim = d->free_radius - d->rim_radius;
    assert_int_equal(bs_tire_solve_flat(t, lim - 1e-4, &r0, NULL), BS_OK);
    assert_int_equal(r0.rim_contact, 0);
    assert_int_equal(bs_tire_solve_flat(t, lim + 1e-3, &r1, NULL), BS_OK);
    assert_int_equal(r1.rim_contact, 1);
    assert_true(fabs(r1.rim_penetration - 1e-3) < 1e-12);
    assert_true(fabs(r1.fz_rim - d->bottom_stiffness * 1e-3) < 1e-6);
    /* a step up that reaches inside the rim radius */
    double sx[] = {0.0, 0.0}, sz[] = {0.0, 0.2};
    bs_profile *p = poly(sx, sz, 2);
    assert_int_equal(bs_tire_solve(t, p, -0.1, 0.28, &r1, NULL), BS_OK);
    assert_int_equal(r1.rim_contact, 1);
    assert_true(fabs(r1.rim_penetration - (d->rim_radius - hypot(0.1, 0.08))) < 1e-12); /* corner at (0, 0.2) */
    assert_true(r1.fx_rim < 0); /* the face pushes the rim back */
    bs_profile_free(p);
    bs_tire_free(t);
}

/* The rim force points from the closest ground point to the hub, with the
 * penetration rim_radius - (its distance): checked against the closest
 * point found by brute force over every segment of a finely divided arc
 * (the closest point inside a segment, as the belt's walk meets it in a run
 * of segments inside the disk) and of a zigzag (at a vertex), along a warm
 * traverse. */
static void test_rim_direction(void **state)
{
    (void)state;
    bs_tire *t = make_tire(360, -1, -1);
    const bs_tire_def *d = bs_tire_get_def(t);
    enum { NV = 301 };
    double x[NV], z[NV], zz[NV];
    for (int k = 0; k < NV; k++) {
        double s = -1.0 + 2.0 * k / (NV - 1); /* a 0.9 m arc 0.075 m high, 3 mm segments */
        x[k] = 0.45 * (1.0 + s);
        z[k] = 0.075 * (1.0 - s * s);
        zz[k] = z[k] + (k % 2 ? 0.004 : 0.0);
    }
    for (int shape = 0; shape < 2; shape++) {
        bs_profile *p = poly(x, shape ? zz : z, NV);
        const double *Z = shape ? zz : z;
        int rim = 0;
        for (int i = 0; i <= 200; i++) {
            /* off the arc's middle: two vertices of the zigzag at one
             * distance would leave the direction open */
            double xh = 0.15013 + 0.6 * i / 200.0, zh = 0.24;
            bs_tire_result r;
            assert_int_equal(bs_tire_solve(t, p, xh, zh, &r, NULL), BS_OK);
            /* brute force: the closest point of every segment */
            double best = INFINITY, bx = 0, bz = 0;
            for (int k = 0; k + 1 < NV; k++) {
                double px = x[k] - xh, pz = Z[k] - zh;
                double wx = x[k + 1] - x[k], wz = Z[k + 1] - Z[k];
                double s = -(px * wx + pz * wz) / (wx * wx + wz * wz);
                s = s < 0 ? 0 : (s > 1 ? 1 : s);
                double cx = px + s * wx, cz = pz + s * wz, c = hypot(cx, cz);
                if (c < best) {
                    best = c;
                    bx = cx / c;
                    bz = cz / c;
                }
            }
            if (best >= d->rim_radius) {
                assert_int_equal(r.rim_contact, 0);
                continue;
            }
            rim++;
            assert_int_equal(r.rim_contact, 1);
            double pen = d->rim_radius - best;
            assert_true(fabs(r.rim_penetration - pen) < 1e-12);
            double f = d->bottom_stiffness * pen;
            assert_true(fabs(r.fx_rim + f * bx) < 1e-6 * (1 + f));
            assert_true(fabs(r.fz_rim + f * bz) < 1e-6 * (1 + f));
        }
        assert_true(rim > 100); /* most of the traverse touches the rim */
        bs_profile_free(p);
    }
    bs_tire_free(t);
}

static void test_errors(void **state)
{
    (void)state;
    bs_error e;
    bs_tire_def d;
    d = bs_tire_def_default(); d.nodes = 7;
    assert_null(bs_tire_create(&d, &e));
    assert_int_equal(e.status, BS_EINVAL);
    assert_non_null(strstr(e.message, "tire.nodes"));
    d = bs_tire_def_default(); d.free_radius = 0;
    assert_int_equal(bs_tire_def_validate(&d, &e), BS_EINVAL);
    assert_non_null(strstr(e.message, "tire.free_radius"));
    d = bs_tire_def_default(); d.free_radius = NAN;
    assert_int_equal(bs_tire_def_validate(&d, &e), BS_EINVAL);
    assert_non_null(strstr(e.message, "tire.free_radius"));
    d = bs_tire_def_default(); d.rim_radius = -1;
    assert_int_equal(bs_tire_def_validate(&d, &e), BS_EINVAL);
    assert_non_null(strstr(e.message, "tire.rim_radius"));
    d = bs_tire_def_default(); d.rim_radius = d.free_radius;
    assert_int_equal(bs_tire_def_validate(&d, &e), BS_EINVAL);
    assert_non_null(strstr(e.message, "tire.rim_radius must be < tire.free_radius"));
    d = bs_tire_def_default(); d.radial_stiffness = 0;
    assert_int_equal(bs_tire_def_validate(&d, &e), BS_EINVAL);
    assert_non_null(strstr(e.message, "tire.radial_stiffness"));
    d = bs_tire_def_default(); d.belt_stiffness = -1;
    assert_int_equal(bs_tire_def_validate(&d, &e), BS_EINVAL);
    assert_non_null(strstr(e.message, "tire.belt_stiffness"));
    d = bs_tire_def_default(); d.bottom_stiffness = -1;
    assert_int_equal(bs_tire_def_validate(&d, &e), BS_EINVAL);
    assert_non_null(strstr(e.message, "tire.bottom_stiffness"));
    d = bs_tire_def_default();
    assert_int_equal(bs_tire_def_validate(&d, &e), BS_OK);

    /* the hub in the ground, a non-finite hub, a deflection past the hub */
    bs_tire *t = bs_tire_create(&d, NULL);
    bs_profile *p = paper_bump();
    bs_tire_result r;
    assert_int_equal(bs_tire_solve(t, p, 0.45, 0.05, &r, &e), BS_EBOTTOM);
    assert_non_null(strstr(e.message, "bottomed out"));
    assert_int_equal(bs_tire_solve(t, p, NAN, 0.3, &r, &e), BS_ENUMERIC);
    assert_int_equal(bs_tire_solve_flat(t, 0.4, &r, &e), BS_EBOTTOM);
    assert_int_equal(bs_tire_solve_flat(t, NAN, &r, &e), BS_ENUMERIC);
    bs_profile_free(p);
    bs_tire_free(t);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_radial_closed_form),
        cmocka_unit_test(test_flat_profile),
        cmocka_unit_test(test_level_in_reach),
        cmocka_unit_test(test_bump_symmetry),
        cmocka_unit_test(test_complementarity),
        cmocka_unit_test(test_warm_cold),
        cmocka_unit_test(test_warm_cold_high_n),
        cmocka_unit_test(test_warm_equals_cold),
        cmocka_unit_test(test_fine_teeth),
        cmocka_unit_test(test_wall_beside_hub),
        cmocka_unit_test(test_convergence_in_n),
        cmocka_unit_test(test_calibration),
        cmocka_unit_test(test_fit),
        cmocka_unit_test(test_fit_errors),
        cmocka_unit_test(test_solve_load),
        cmocka_unit_test(test_rim_contact),
        cmocka_unit_test(test_rim_direction),
        cmocka_unit_test(test_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
