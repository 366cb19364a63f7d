/* The suspension's common case inline, for the half car's evaluations and
 * samples (halfcar.c). Internal to the library. */
#ifndef BUMPSIM_SUSPENSION_INTERNAL_H
#define BUMPSIM_SUSPENSION_INTERNAL_H

#include "bumpsim/suspension.h"

/* What bs_suspension_quick_parts needs to evaluate the common case without
 * a call: a bilinear damper and a compression that touches neither stop
 * (issue 13: the half car asks at every evaluation of its right-hand side,
 * and the call and its two tests of the stops cost more than the force). */
typedef struct bs_suspension_quick {
    const bs_suspension *s;   /* the suspension, for the other cases */
    double spring_stiffness;  /* N/m */
    double damping;           /* N s/m, in compression (cdot >= 0) */
    double rebound_damping;   /* N s/m, in rebound (cdot < 0) */
    /* m, the compressions evaluated inline: no stop is engaged for c_min <=
     * c <= c_max (-inf, +inf without stops); an empty range (+inf, -inf)
     * with a damper table, which is always evaluated by q->s */
    double c_min, c_max;
} bs_suspension_quick;

/* Fills q from s (q->s = s; s must outlive q). */
void bs_suspension_quick_init(bs_suspension_quick *q, const bs_suspension *s);
/* bs_suspension_force_parts(q->s, c, cdot, damper), bit for bit. */
static inline double bs_suspension_quick_parts(const bs_suspension_quick *q, double c, double cdot,
                                               double *damper)
{
    if (c >= q->c_min && c <= q->c_max) {
        double fd = cdot >= 0 ? q->damping * cdot : q->rebound_damping * cdot;
        *damper = fd;
        /* + 0.0 is the stops' force, as bs_suspension_force_parts adds it:
         * not a no-op, it turns a -0 into +0 */
        return q->spring_stiffness * c + fd + 0.0;
    }
    return bs_suspension_force_parts(q->s, c, cdot, damper);
}

#endif
