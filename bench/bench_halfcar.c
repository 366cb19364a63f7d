/* Benchmark of the half car (issue 9: one 40 km/h crossing with belt tyres
 * on both axles costs at most 2x the quarter car's crossing).
 *
 * Times, over repeated trials on workspaces made once, one 40 km/h crossing
 * of the paper's bump by (a) the paper's quarter car and (b) the paper's car
 * as a half car (body 1500 kg on the paper's axles, belt tyres front and
 * rear, a driver on a 4-DOF occupant), both without series, coasting as in
 * the paper; medians and their ratio. With one argument `quarter` or `half`
 * it runs that crossing once, for instruction counts:
 *     valgrind --tool=callgrind ./build/bench_halfcar half
 * Run: make bench   (or ./build/bench_halfcar [trials])
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bumpsim/halfcar.h"
#include "bumpsim/scenario.h"
#include "bumpsim/sim.h"

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static bs_half_def paper_half(void)
{
    bs_half_def h = bs_half_def_default();
    h.body_mass = 1500;
    h.nseats = getenv("BENCH_NOSEAT") ? 0 : 1;
    h.seat[0] = bs_seat_def_default();
    snprintf(h.seat[0].name, sizeof h.seat[0].name, "driver");
    h.seat[0].x = 0.3;
    h.seat[0].z = 0.3;
    h.seat[0].occupant = BS_OCCUPANT_BOILEAU_RAKHEJA;
    return h;
}

int main(int argc, char **argv)
{
    const char *once = argc > 1 && (!strcmp(argv[1], "quarter") || !strcmp(argv[1], "half"))
                           ? argv[1] : NULL;
    int trials = !once && argc > 1 ? atoi(argv[1]) : 21;
    if (trials < 1)
        trials = 1;
    bs_error e;
    bs_scenario s = bs_scenario_default();
    bs_profile *p = bs_profile_create(&s.profile, &e);
    bs_half_def h = paper_half();
    bs_sim *q = bs_sim_create(&s.vehicle, BS_TIRE_MODEL_BELT, &s.tire, 0, p, &s.run, &e);
    bs_half_sim *hs = q ? bs_half_sim_create(&h, p, &s.run, &e) : NULL;
    if (!p || !q || !hs) {
        fprintf(stderr, "bench_halfcar: %s\n", e.message);
        return 1;
    }
    const double v = 40 / 3.6;
    bs_run_summary qs;
    bs_half_summary hsum;
    if (once) {
        bs_status st = !strcmp(once, "quarter") ? bs_sim_run(q, v, NULL, &qs, &e)
                                                : bs_half_sim_run(hs, v, NULL, &hsum, &e);
        if (st != BS_OK) {
            fprintf(stderr, "bench_halfcar: %s\n", e.message);
            return 1;
        }
        printf("%s crossing at 40 km/h done\n", once);
        bs_half_sim_free(hs);
        bs_sim_free(q);
        bs_profile_free(p);
        return 0;
    }
    double *tq = malloc(trials * sizeof *tq), *th = malloc(trials * sizeof *th);
    for (int k = 0; k < trials; k++) {
        double t0 = now();
        if (bs_sim_run(q, v, NULL, &qs, &e) != BS_OK)
            return 1;
        double t1 = now();
        if (bs_half_sim_run(hs, v, NULL, &hsum, &e) != BS_OK)
            return 1;
        tq[k] = t1 - t0;
        th[k] = now() - t1;
    }
    qsort(tq, trials, sizeof *tq, cmp);
    qsort(th, trials, sizeof *th, cmp);
    printf("one 40 km/h crossing, median of %d:\n", trials);
    printf("  quarter car (belt)                      %8.3f ms  %6ld evaluations, %5.2f s simulated\n",
           tq[trials / 2] * 1e3, qs.rhs_evals, qs.duration_s);
    printf("  %-39s %8.3f ms  %6ld evaluations, %5.2f s simulated\n",
           getenv("BENCH_NOSEAT") ? "half car (belt x 2, no seat)" : "half car (belt x 2, driver 4-DOF)",
           th[trials / 2] * 1e3, hsum.rhs_evals, hsum.duration_s);
    printf("  ratio half / quarter                    %8.2f    (%s)\n",
           th[trials / 2] / tq[trials / 2],
           getenv("BENCH_NOSEAT") ? "issue 9's goal <= 2 is in instructions: make bench-instr"
                                  : "with the driver; issue 9's goal is without a seat");
    free(tq);
    free(th);
    bs_half_sim_free(hs);
    bs_sim_free(q);
    bs_profile_free(p);
    return 0;
}
