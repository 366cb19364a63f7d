/* Library-internal view of the belt tyre: what tire_model.c reads. */
#ifndef BUMPSIM_TIRE_INTERNAL_H
#define BUMPSIM_TIRE_INTERNAL_H

#include "bumpsim/tire.h"

/* Solves of bs_tire_solve since the tyre was created: over ground that was
 * not level under the whole tyre (*profile_solves) and over level ground,
 * the closed form (*flat_solves; res->flat = 1). The tyre counts them so
 * that bs_tire_model_force can pass the belt's solve on as a tail call. */
void bs_tire_solve_counts(const bs_tire *t, long *profile_solves, long *flat_solves);

#endif
