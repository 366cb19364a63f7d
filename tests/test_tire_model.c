/* Tests of the tyre models behind one interface (src/tire_model.c). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "bumpsim/scenario.h"
#include "bumpsim/study.h"
#include "bumpsim/tire_model.h"

static const bs_tire_model_kind KINDS[] = {BS_TIRE_MODEL_BELT, BS_TIRE_MODEL_POINT,
                                           BS_TIRE_MODEL_DISK, BS_TIRE_MODEL_CAM};

static bs_profile *make(const bs_profile_def *pd)
{
    bs_error e;
    bs_profile *p = bs_profile_create(pd, &e);
    if (!p)
        fail_msg("%s", e.message);
    return p;
}

static bs_tire_model *model(bs_tire_model_kind k)
{
    bs_tire_def td = bs_tire_def_default();
    bs_error e;
    bs_tire_model *m = bs_tire_model_create(k, &td, 0.0, 7651.8, &e);
    if (!m)
        fail_msg("%s", e.message);
    return m;
}

/* Every model's flat-road force is the calibrated curve: at the static
 * height each carries the static load, and at any deflection each equals
 * the belt's flat solve. */
static void test_flat_curve_shared(void **state)
{
    (void)state;
    bs_profile_def pd = bs_profile_def_default();
    pd.shape = BS_SHAPE_FLAT;
    bs_profile *p = make(&pd);
    const double load = 780 * 9.81;
    bs_tire_def td = bs_tire_def_default();
    bs_tire *belt = bs_tire_create(&td, NULL);
    for (int k = 0; k < BS_TIRE_MODEL_COUNT; k++) {
        bs_tire_model *m = model(KINDS[k]);
        double z;
        assert_int_equal(bs_tire_model_static_height(m, p, -2.0, load, &z, NULL), BS_OK);
        bs_tire_result r;
        assert_int_equal(bs_tire_model_force(m, p, -2.0, z, &r, NULL), BS_OK);
        if (!(fabs(r.fz - load) < 1e-6 * load))
            fail_msg("%s: F_z %.9g at the static height, load %.9g", bs_tire_model_name(KINDS[k]),
                     r.fz, load);
        assert_true(r.fx == 0.0);
        for (double d = 0.005; d < 0.05; d += 0.0071) {
            bs_tire_result rb;
            bs_tire_solve_flat(belt, d, &rb, NULL);
            assert_int_equal(bs_tire_model_force(m, p, 0.7, td.free_radius - d, &r, NULL), BS_OK);
            assert_true(fabs(r.fz - rb.fz) < 1e-9 * rb.fz);
        }
        bs_tire_model_free(m);
    }
    bs_tire_free(belt);
    bs_profile_free(p);
}

/* The cam model's effective road on a long incline of slope s: slope s
 * exactly (both cams rest on the same plane), away from the incline's ends. */
static void test_cam_effective_road(void **state)
{
    (void)state;
    double x[] = {0.0, 20.0}, z[] = {0.0, 1.0}; /* s = 0.05 */
    bs_profile *p = bs_profile_create_polyline(x, z, 2, NULL);
    bs_tire_model *m = model(BS_TIRE_MODEL_CAM);
    for (double xh = 3.0; xh < 17.0; xh += 1.3) {
        double w, s;
        bs_tire_model_effective_road(m, p, xh, &w, &s);
        assert_true(fabs(s - 0.05) < 1e-9);
        /* the cams touch a little off their lowest point: w sits at most a
         * few mm above the road under the hub */
        assert_true(w - 0.05 * xh >= -1e-12 && w - 0.05 * xh < 0.005);
    }
    /* on level road, the road itself */
    double w, s;
    bs_tire_model_effective_road(m, p, -5.0, &w, &s);
    assert_true(fabs(w) < 1e-12 && fabs(s) < 1e-12);
    bs_tire_model_free(m);
    bs_profile_free(p);
}

/* The disk on a step's corner: the force points from the corner to the hub. */
static void test_disk_corner(void **state)
{
    (void)state;
    double x[] = {0.0, 0.0}, z[] = {0.0, 0.1};
    bs_profile *p = bs_profile_create_polyline(x, z, 2, NULL);
    bs_tire_model *m = model(BS_TIRE_MODEL_DISK);
    bs_tire_result r;
    const double xh = -0.2, zh = 0.3;
    assert_int_equal(bs_tire_model_force(m, p, xh, zh, &r, NULL), BS_OK);
    double d = hypot(xh, zh - 0.1);
    assert_true(fabs(r.deflection - (0.3135 - d)) < 1e-12);
    double ang = atan2(r.fz, r.fx), expect = atan2(zh - 0.1, xh);
    assert_true(fabs(ang - expect) < 1e-9);
    assert_true(fabs(hypot(r.fx, r.fz) - bs_tire_model_flat_force(m, 0.3135 - d)) < 1e-9);
    bs_tire_model_free(m);
    bs_profile_free(p);
}

typedef struct peaks {
    double fz, az;
} peaks;

static peaks crossing(bs_scenario sc, bs_tire_model_kind k, double kmh)
{
    sc.tire_model = (int)k;
    sc.speeds_kmh.n = 1;
    sc.speeds_kmh.v[0] = kmh;
    bs_study st;
    bs_error e;
    if (bs_study_run(&sc, 0, &st, &e) != BS_OK)
        fail_msg("%s", e.message);
    peaks p = {st.runs[0].tire_fz_max_n, st.runs[0].body_az_max_ms2};
    bs_study_free(&st);
    return p;
}

/* On a long smooth hump (20 m, 50 mm: wavelength far above the contact
 * length) every model gives the same peaks within 3 %. */
static void test_long_hump_agree(void **state)
{
    (void)state;
    bs_scenario sc = bs_scenario_default();
    sc.profile.shape = BS_SHAPE_SINUSOIDAL;
    sc.profile.length = 20.0;
    sc.profile.height = 0.05;
    sc.run.speed_mode = BS_SPEED_CONSTANT;
    sc.run.settle_time = 0.5;
    peaks ref = crossing(sc, BS_TIRE_MODEL_BELT, 40);
    for (int k = 1; k < BS_TIRE_MODEL_COUNT; k++) {
        peaks p = crossing(sc, KINDS[k], 40);
        double dfz = p.fz / ref.fz - 1, daz = p.az / ref.az - 1;
        if (!(fabs(dfz) < 0.03 && fabs(daz) < 0.03))
            fail_msg("%s: peak F_z %+.2f %%, body a_z %+.2f %% against the belt",
                     bs_tire_model_name(KINDS[k]), 100 * dfz, 100 * daz);
    }
}

/* On a short cleat (20 mm high, 20 mm top, 10 mm faces) at 20 km/h the
 * point model, which cannot envelope, hits far harder than the enveloping
 * belt and cam models: its peak force above the static load is more than
 * 1.5 times theirs (measured: 1.9 and 2.6). The rigid disk envelopes only
 * geometrically and lies in between (measured 1.4). */
static void test_short_cleat_point_harsher(void **state)
{
    (void)state;
    bs_scenario sc = bs_scenario_default();
    sc.profile.shape = BS_SHAPE_CLEAT;
    sc.profile.height = 0.02;
    sc.profile.top_width = 0.02;
    sc.profile.face_width = 0.01;
    sc.run.speed_mode = BS_SPEED_CONSTANT;
    sc.run.settle_time = 0.5;
    const double load = 780 * 9.81;
    double excess[BS_TIRE_MODEL_COUNT];
    for (int k = 0; k < BS_TIRE_MODEL_COUNT; k++)
        excess[k] = crossing(sc, KINDS[k], 20).fz - load;
    double point = excess[BS_TIRE_MODEL_POINT];
    if (!(point > 1.5 * excess[BS_TIRE_MODEL_BELT] && point > 1.5 * excess[BS_TIRE_MODEL_CAM]))
        fail_msg("point %.0f N over the static load, belt %.0f N, cam %.0f N", point,
                 excess[BS_TIRE_MODEL_BELT], excess[BS_TIRE_MODEL_CAM]);
    assert_true(point > excess[BS_TIRE_MODEL_DISK]);
    assert_true(excess[BS_TIRE_MODEL_DISK] > excess[BS_TIRE_MODEL_BELT]);
}

static void test_errors(void **state)
{
    (void)state;
    bs_tire_def td = bs_tire_def_default();
    bs_error e;
    assert_null(bs_tire_model_create((bs_tire_model_kind)9, &td, 0, 0, &e));
    assert_non_null(strstr(e.message, "tire.model"));
    assert_null(bs_tire_model_create(BS_TIRE_MODEL_POINT, &td, -1, 0, &e));
    assert_non_null(strstr(e.message, "tire.point_stiffness"));
    td.cam_order = 1.0;
    assert_null(bs_tire_model_create(BS_TIRE_MODEL_CAM, &td, 0, 0, &e));
    assert_non_null(strstr(e.message, "tire.cam_order"));
    td = bs_tire_def_default();
    assert_null(bs_tire_model_create(BS_TIRE_MODEL_CAM, &td, 0, 0, &e)); /* no load to size the cams */
    assert_non_null(strstr(e.message, "tire.cam_contact_length"));
    bs_tire_model *belt = bs_tire_model_create(BS_TIRE_MODEL_BELT, &td, 0, 0, &e); /* needs none */
    assert_non_null(belt);
    bs_tire_model_free(belt);
    td.cam_shift = 0;
    assert_int_equal(bs_tire_def_validate(&td, &e), BS_EINVAL);
    assert_non_null(strstr(e.message, "tire.cam_shift"));
    bs_tire_model_kind k;
    assert_int_equal(bs_tire_model_parse("CAM", &k), BS_OK);
    assert_int_equal(k, BS_TIRE_MODEL_CAM);
    assert_int_equal(bs_tire_model_parse("rigid", &k), BS_EINVAL);
    /* a hub in the ground */
    bs_profile_def pd = bs_profile_def_default();
    bs_profile *p = make(&pd);
    for (int j = 1; j < BS_TIRE_MODEL_COUNT; j++) {
        bs_tire_model *m = model(KINDS[j]);
        bs_tire_result r;
        assert_int_equal(bs_tire_model_force(m, p, 0.45, 0.05, &r, &e), BS_EBOTTOM);
        assert_int_equal(bs_tire_model_force(m, p, NAN, 0.3, &r, &e), BS_ENUMERIC);
        bs_tire_model_free(m);
    }
    bs_profile_free(p);
}

/* The cams' shift is cam_shift times the half contact length, MF-Tyre's
 * 2a = 2 R0 (Q_RA2 z + Q_RA1 sqrt z), z = Fz / (Cz R0): about 0.132 m at
 * 4 kN for the reference tyre (reference/tno_205_60R15.md). A given
 * tire.cam_contact_length overrides it. */
static void test_cam_shift(void **state)
{
    (void)state;
    double c4 = bs_tire_model_mf_contact_length(0.3135, 4000.0);
    assert_true(fabs(c4 - 0.132) < 0.0015);
    double z = 7651.8 / (209651.5 * 0.3135);
    assert_true(fabs(bs_tire_model_mf_contact_length(0.3135, 7651.8) -
                     2 * 0.3135 * (0.7308 * z + 0.6715 * sqrt(z))) < 1e-15);
    /* the effective slope of a unit step seen with cams 2 l_s apart: it
     * changes sign where the hub passes the face, and its width follows l_s */
    double x[] = {0.0, 0.0}, zz[] = {0.0, 0.02};
    bs_profile *p = bs_profile_create_polyline(x, zz, 2, NULL);
    bs_tire_def td = bs_tire_def_default();
    td.cam_contact_length = 0.2;
    bs_tire_model *m = bs_tire_model_create(BS_TIRE_MODEL_CAM, &td, 0, 7651.8, NULL);
    td.cam_contact_length = 0.4;
    bs_tire_model *m2 = bs_tire_model_create(BS_TIRE_MODEL_CAM, &td, 0, 7651.8, NULL);
    double w, s, w2, s2;
    /* far enough ahead that only the front cam reaches the step with the
     * short shift: the wider pair already has its front cam higher */
    bs_tire_model_effective_road(m, p, -0.17, &w, &s);
    bs_tire_model_effective_road(m2, p, -0.17, &w2, &s2);
    assert_true(w2 > w);
    bs_tire_model_free(m);
    bs_tire_model_free(m2);
    bs_profile_free(p);
}

/* The solve counters (bs_tire_model_counts) count each model's solves by
 * the result's flag: flat_solves the closed-form level-road answers
 * (res.flat = 1), belt_solves the others. For the belt they are kept by the
 * tyre itself; checked against the flags over hub positions beyond both
 * ends of a polyline, over its plateau, on its slopes and, with 8 nodes at
 * a deflection whose contact reaches the horizontal, a level-road solve
 * the general path answers (res.flat = 0). bs_tire_model_static_height's
 * flat-curve solves are not counted. */
static void test_counts(void **state)
{
    (void)state;
    const double x[] = {0.0, 0.2, 0.4, 1.6, 1.8, 2.0}, z[] = {0.0, 0.05, 0.06, 0.06, 0.05, 0.0};
    bs_profile *p = bs_profile_create_polyline(x, z, 6, NULL);
    assert_non_null(p);
    const int nodes[] = {360, 8};
    for (int ni = 0; ni < 2; ni++) {
        for (int k = 0; k < BS_TIRE_MODEL_COUNT; k++) {
            bs_tire_def td = bs_tire_def_default();
            td.nodes = nodes[ni];
            bs_tire_model *m = bs_tire_model_create(KINDS[k], &td, 0.0, 7651.8, NULL);
            assert_non_null(m);
            double zs;
            assert_int_equal(bs_tire_model_static_height(m, p, -1.0, 7651.8, &zs, NULL), BS_OK);
            long b0, f0, nflat = 0, nother = 0;
            bs_tire_model_counts(m, &b0, &f0);
            assert_true(b0 == 0 && f0 == 0);
            /* hub x: before, on the first slope, over the plateau (reach
             * inside it), on the second slope, after; then pressed 0.2 m
             * deeper (onto the rim) */
            const double xs[] = {-1.0, 0.1, 1.0, 1.9, 3.0, 3.0};
            const double dz[] = {0.0, 0.05, 0.06, 0.05, 0.0, -0.2};
            for (int i = 0; i < 6; i++) {
                bs_tire_result r;
                assert_int_equal(bs_tire_model_force(m, p, xs[i], zs + dz[i], &r, NULL), BS_OK);
                if (r.flat)
                    nflat++;
                else
                    nother++;
            }
            long b1, f1;
            bs_tire_model_counts(m, &b1, &f1);
            if (f1 - f0 != nflat || b1 - b0 != nother)
                fail_msg("%s, %d nodes: counted %ld flat and %ld other solves, the results say "
                         "%ld and %ld", bs_tire_model_name(KINDS[k]), nodes[ni], f1 - f0,
                         b1 - b0, nflat, nother);
            /* the belt: level road under the tyre at -1, 1 and 3 m; at 8
             * nodes the deep press reaches the horizontal (J_c > N/4 - 2) */
            if (KINDS[k] == BS_TIRE_MODEL_BELT)
                assert_int_equal(nflat, nodes[ni] == 8 ? 3 : 4);
            bs_tire_model_free(m);
        }
    }
    bs_profile_free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_flat_curve_shared),
        cmocka_unit_test(test_cam_effective_road),
        cmocka_unit_test(test_disk_corner),
        cmocka_unit_test(test_long_hump_agree),
        cmocka_unit_test(test_short_cleat_point_harsher),
        cmocka_unit_test(test_errors),
        cmocka_unit_test(test_cam_shift),
        cmocka_unit_test(test_counts),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
