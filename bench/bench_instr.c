/* Instruction counts (issue 13), for callgrind: `make bench-instr`.
 *
 * Each case does its set-up and a warm-up outside, and its measured work
 * inside, a function whose name starts with "measured_"; bench/bench_instr.sh
 * runs the case under
 *   valgrind --tool=callgrind --toggle-collect='measured_*'
 * so callgrind counts only the measured work, and divides by the count the
 * case prints ("units N").
 *
 *   bench_instr solve [N]   warm belt solves over the paper's bump (the
 *                           traverse of bench_tire: 2000 hub positions from
 *                           -0.4 to 1.3 m at the static hub height); only the
 *                           solves of the general path (the bump within the
 *                           tyre's reach) are measured
 *   bench_instr window [N]  the same traverse, every solve with the bump in
 *                           the tyre's window [x - r_f, x + r_f] measured,
 *                           whichever path it takes (the set `solve`
 *                           measured before the flat path took the level
 *                           road within the window but out of reach)
 *   bench_instr cross [N]   one 40 km/h crossing of the paper's bump, quarter
 *                           car, belt tyre with N nodes (default 360), no series
 *   bench_instr csv DIR     the 40 km/h series written as CSV into DIR (per row)
 *   bench_instr format      bs_format_number over the 40 km/h series' values
 *                           (per number)
 * With no argument every case runs once (as `make bench` does) and prints its
 * counts; the instruction counts need callgrind.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bumpsim/output.h"
#include "bumpsim/profile.h"
#include "bumpsim/scenario.h"
#include "bumpsim/sim.h"
#include "bumpsim/tire.h"
#include "profile_internal.h" /* bs_profile_flat_under: the window test */

#define POSITIONS 2000

static void die(const char *what, const bs_error *e)
{
    fprintf(stderr, "bench_instr: %s: %s\n", what, e ? e->message : "failed");
    exit(1);
}

/* ------------------------------------------------------------ solve */

__attribute__((noinline)) static void measured_solve(bs_tire *t, const bs_profile *p, double x,
                                                     double zh, bs_tire_result *res)
{
    bs_error e;
    if (bs_tire_solve(t, p, x, zh, res, &e) != BS_OK)
        die("solve", &e);
}

/* window = 0: the general path's solves; 1: every solve with the bump in
 * the window. */
static int case_solve(int nodes, int window)
{
    bs_error e;
    bs_profile_def pd = bs_profile_def_default();
    bs_profile *bump = bs_profile_create(&pd, &e);
    if (!bump)
        die("profile", &e);
    bs_tire_def td = bs_tire_def_default();
    td.nodes = nodes;
    bs_tire *t = bs_tire_create(&td, &e);
    if (!t)
        die("tyre", &e);
    const double zh = 0.3135 - 0.037; /* as bench_tire: ~7.65 kN on flat road */
    unsigned char *belt = malloc(POSITIONS);
    double zw;
    double x0 = -0.4, x1 = 1.3, check = 0;
    bs_tire_result res;
    /* warm-up pass: which positions have the bump under the tyre */
    for (int k = 0; k < POSITIONS; k++) {
        double x = x0 + (x1 - x0) * k / (POSITIONS - 1);
        if (bs_tire_solve(t, bump, x, zh, &res, &e) != BS_OK)
            die("solve", &e);
        belt[k] = window ? !bs_profile_flat_under(bump, x - td.free_radius, x + td.free_radius, &zw)
                         : !res.flat;
    }
    bs_tire_reset(t);
    long units = 0, cold = 0, iters = 0, contact = 0, cand = 0;
    for (int k = 0; k < POSITIONS; k++) {
        double x = x0 + (x1 - x0) * k / (POSITIONS - 1);
        if (belt[k]) {
            measured_solve(t, bump, x, zh, &res);
            units++;
            cold += res.cold;
            iters += res.iterations;
            contact += res.contact_nodes;
        } else if (bs_tire_solve(t, bump, x, zh, &res, &e) != BS_OK) {
            die("solve", &e);
        }
        check += res.fz;
    }
    (void)cand;
    printf("%s N=%d: units %ld (%s, %ld of them fell back to cold; %.2f rounds and "
           "%.1f contact nodes a solve), checksum %.9g\n",
           window ? "window" : "solve", nodes, units,
           window ? "solves with the bump in the window" : "belt solves", cold,
           (double)iters / units, (double)contact / units, check);
    free(belt);
    bs_tire_free(t);
    bs_profile_free(bump);
    return 0;
}

/* ------------------------------------------------------------ crossing */

typedef struct crossing {
    bs_scenario s;
    bs_profile *p;
    bs_sim *sim;
} crossing;

static void crossing_make(crossing *c, int nodes)
{
    bs_error e;
    c->s = bs_scenario_default();
    c->s.tire.nodes = nodes;
    c->p = bs_profile_create(&c->s.profile, &e);
    if (!c->p)
        die("profile", &e);
    c->sim = bs_sim_create(&c->s.vehicle, BS_TIRE_MODEL_BELT, &c->s.tire, 0.0, c->p, &c->s.run,
                           &e);
    if (!c->sim)
        die("simulation", &e);
}

static void crossing_free(crossing *c)
{
    bs_sim_free(c->sim);
    bs_profile_free(c->p);
}

__attribute__((noinline)) static void measured_cross(bs_sim *sim, bs_run_summary *m)
{
    bs_error e;
    if (bs_sim_run(sim, 40 / 3.6, NULL, m, &e) != BS_OK)
        die("crossing", &e);
}

static int case_cross(int nodes)
{
    crossing c;
    crossing_make(&c, nodes);
    bs_run_summary m;
    bs_error e;
    if (bs_sim_run(c.sim, 40 / 3.6, NULL, &m, &e) != BS_OK) /* warm-up */
        die("crossing", &e);
    measured_cross(c.sim, &m);
    printf("cross N=%d: units 1 (%ld steps, %ld rhs evaluations, %ld belt solves; "
           "body az max %.9g m/s2, fz max %.9g N)\n",
           nodes, m.steps, m.rhs_evals, m.belt_solves, m.body_az_max_ms2, m.tire_fz_max_n);
    crossing_free(&c);
    return 0;
}

/* ------------------------------------------------------------ output */

static void crossing_series(crossing *c, bs_series *ser)
{
    bs_error e;
    bs_run_summary m;
    crossing_make(c, 360);
    bs_series_init(ser);
    if (bs_sim_run(c->sim, 40 / 3.6, ser, &m, &e) != BS_OK)
        die("crossing", &e);
}

__attribute__((noinline)) static void measured_csv(const char *path, const bs_series *ser)
{
    bs_error e;
    if (bs_write_series_csv(path, ser, &e) != BS_OK)
        die("csv", &e);
}

static int case_csv(const char *dir)
{
    crossing c;
    bs_series ser;
    crossing_series(&c, &ser);
    char path[4096];
    snprintf(path, sizeof path, "%s/bench_instr_series.csv", dir);
    measured_csv(path, &ser); /* warm-up: the file exists, the stdio buffers are made */
    measured_csv(path, &ser);
    printf("csv: units %zu (rows, written twice: per row = count / 2 / units)\n", ser.n);
    remove(path);
    bs_series_free(&ser);
    crossing_free(&c);
    return 0;
}

__attribute__((noinline)) static size_t measured_format(const bs_series *ser, char *out)
{
    size_t len = 0;
    const double *cols[] = {ser->t,   ser->x,  ser->v,  ser->zb, ser->zw,   ser->azb,
                            ser->axb, ser->azw, ser->fx, ser->fz, ser->susp, ser->tdefl};
    for (size_t i = 0; i < ser->n; i++)
        for (size_t k = 0; k < sizeof cols / sizeof cols[0]; k++)
            len += (size_t)bs_format_number(out, cols[k][i]);
    return len;
}

static int case_format(void)
{
    crossing c;
    bs_series ser;
    crossing_series(&c, &ser);
    char buf[64];
    size_t len = measured_format(&ser, buf);
    printf("format: units %zu (numbers, %zu characters)\n", ser.n * 12, len);
    bs_series_free(&ser);
    crossing_free(&c);
    return 0;
}

int main(int argc, char **argv)
{
    const char *c = argc > 1 ? argv[1] : "";
    int nodes = argc > 2 ? atoi(argv[2]) : 360;
    if (!strcmp(c, "solve"))
        return case_solve(nodes, 0);
    if (!strcmp(c, "window"))
        return case_solve(nodes, 1);
    if (!strcmp(c, "cross"))
        return case_cross(nodes);
    if (!strcmp(c, "csv"))
        return case_csv(argc > 2 ? argv[2] : ".");
    if (!strcmp(c, "format"))
        return case_format();
    if (*c) {
        fprintf(stderr, "usage: bench_instr [solve [N] | window [N] | cross [N] | csv DIR | format]\n");
        return 2;
    }
    case_solve(360, 0);
    case_solve(360, 1);
    case_cross(360);
    case_csv(".");
    case_format();
    printf("(instruction counts: make bench-instr, which runs these under callgrind)\n");
    return 0;
}
