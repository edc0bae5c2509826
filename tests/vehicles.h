/* vehicles.h: test vehicles shared by several tests/test_*.c (besides the thesis case). */
#ifndef STV_TEST_VEHICLES_H
#define STV_TEST_VEHICLES_H

#include "stv/model.h"

/* A present-day sport-touring motorcycle, roughly (stiffer and much better
 * damped than the thesis case): resonances near 1.5-2.5 Hz. */
static inline stv_vehicle test_bike(void)
{
    return (stv_vehicle){
        .name = "test bike",
        .mass = 300.0,
        .pitch_inertia = 90.0,
        .cg_to_front = 0.70,
        .cg_to_rear = 0.75,
        .front_stiffness = 22000.0,
        .rear_stiffness = 28000.0,
        .front_damping = 1400.0,
        .rear_damping = 1800.0,
    };
}

/* a = b = 1.2 m, kF = kR = k, cF = cR = c, I = m a²: bounce and pitch decouple
 * with equal ωn = sqrt(2k/m) and equal ζ, so the poles are repeated. */
static inline stv_vehicle test_symmetric_vehicle(double k, double c)
{
    const double m = 500, a = 1.2;
    return (stv_vehicle){.mass = m,
                         .pitch_inertia = m * a * a,
                         .cg_to_front = a,
                         .cg_to_rear = a,
                         .front_stiffness = k,
                         .rear_stiffness = k,
                         .front_damping = c,
                         .rear_damping = c};
}

#endif
