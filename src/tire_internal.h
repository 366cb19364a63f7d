/* Library-internal view of the belt tyre: what tire_model.c reads. */
#ifndef BUMPSIM_TIRE_INTERNAL_H
#define BUMPSIM_TIRE_INTERNAL_H

#include "bumpsim/tire.h"

/* Successful solves of bs_tire_solve since the tyre was created, by the
 * result's flag: the closed form on level ground (*flat_solves, res->flat
 * = 1) and the others (*profile_solves). bs_tire_solve_flat's are not
 * counted. The tyre counts them so that bs_tire_model_force can pass the
 * belt's solve on as a tail call. */
void bs_tire_solve_counts(const bs_tire *t, long *profile_solves, long *flat_solves);

#endif
