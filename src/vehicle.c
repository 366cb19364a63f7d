/* The quarter vehicle: parameters and the suspension force. */
#include "bumpsim/vehicle.h"
#include "vehicle_internal.h"

#include <math.h>
#include <stdio.h>

bs_vehicle_def bs_vehicle_def_default(void)
{
    bs_vehicle_def d;
    d.body_mass = 750.0;        /* Table 1 */
    d.wheel_mass = 30.0;        /* Table 1 */
    d.spring_stiffness = 18250.0;
    d.damping = 912.5;
    d.gravity = 9.81;
    d.travel_compression = 0.0;
    d.travel_extension = 0.0;
    d.stop_stiffness = 2.0e5;
    return d;
}

static bs_status need(bs_error *err, const char *key, double v, int allow_zero, const char *unit)
{
    if (isfinite(v) && (v > 0 || (allow_zero && v == 0)))
        return BS_OK;
    return bs_error_set(err, BS_EINVAL, "vehicle.%s must be %s %s (got %g)", key,
                        allow_zero ? ">= 0" : "> 0", unit, v);
}

bs_status bs_vehicle_def_validate(const bs_vehicle_def *d, bs_error *err)
{
    bs_status st;
    if ((st = need(err, "body_mass", d->body_mass, 0, "kg")) ||
        (st = need(err, "wheel_mass", d->wheel_mass, 0, "kg")) ||
        (st = need(err, "spring_stiffness", d->spring_stiffness, 0, "N/m")) ||
        (st = need(err, "damping", d->damping, 1, "N s/m")) ||
        (st = need(err, "gravity", d->gravity, 0, "m/s^2")) ||
        (st = need(err, "travel_compression", d->travel_compression, 1, "m")) ||
        (st = need(err, "travel_extension", d->travel_extension, 1, "m")) ||
        (st = need(err, "stop_stiffness", d->stop_stiffness, 1, "N/m")))
        return st;
    return BS_OK;
}

double bs_vehicle_suspension_force(const bs_vehicle_def *d, double s, double sdot)
{
    return bs_vehicle_suspension_force_inline(d, s, sdot);
}

double bs_vehicle_omega_max(const bs_vehicle_def *d, double kt, char *what, size_t size)
{
    double inv = 1.0 / d->body_mass + 1.0 / d->wheel_mass;
    double best = sqrt(d->spring_stiffness * inv);
    char buf[200];
    snprintf(buf, sizeof buf, "the %g kg body on the %g N/m spring (with the %g kg wheel)",
             d->body_mass, d->spring_stiffness, d->wheel_mass);
    if ((d->travel_compression > 0 || d->travel_extension > 0) && d->stop_stiffness > 0) {
        double w = sqrt((d->spring_stiffness + d->stop_stiffness) * inv);
        if (w > best) {
            best = w;
            snprintf(buf, sizeof buf,
                     "the %g kg body and the %g kg wheel on the %g N/m travel stops", d->body_mass,
                     d->wheel_mass, d->stop_stiffness);
        }
    }
    double c = d->damping * inv;
    if (c > best) {
        best = c;
        snprintf(buf, sizeof buf, "the %g N s/m damper between the %g kg body and the %g kg wheel",
                 d->damping, d->body_mass, d->wheel_mass);
    }
    if (kt > 0) {
        double w = sqrt((d->spring_stiffness + kt) / d->wheel_mass);
        if (w > best) {
            best = w;
            snprintf(buf, sizeof buf, "the %g kg wheel on the tyre (vertical stiffness %.3g N/m)",
                     d->wheel_mass, kt);
        }
    }
    if (what && size)
        snprintf(what, size, "%s", buf);
    return best;
}
