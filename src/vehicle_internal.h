/* The quarter vehicle's suspension force, inline for the simulation's
 * evaluations and samples (sim.c); bs_vehicle_suspension_force is the
 * same function for the library's users. Internal to the library. */
#ifndef BUMPSIM_VEHICLE_INTERNAL_H
#define BUMPSIM_VEHICLE_INTERNAL_H

#include "bumpsim/vehicle.h"

/* F_s (N) on the body (up) for compression s (m) and rate sdot (m/s),
 * travel stops included. */
static inline double bs_vehicle_suspension_force_inline(const bs_vehicle_def *d, double s,
                                                        double sdot)
{
    double f = d->body_mass * d->gravity + d->spring_stiffness * s + d->damping * sdot;
    if (d->travel_compression > 0 && s > d->travel_compression)
        f += d->stop_stiffness * (s - d->travel_compression);
    if (d->travel_extension > 0 && s < -d->travel_extension)
        f += d->stop_stiffness * (s + d->travel_extension);
    return f;
}

#endif
