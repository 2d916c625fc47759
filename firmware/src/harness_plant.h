/*
 * harness_plant.h: the harness' world, in double whatever the controller's precision: the
 * paper's true plant (generated gen/plant/ansmc_plant.c). Kept out of the harness' own
 * translation unit, which sees the controller's precision.
 */
#ifndef HARNESS_PLANT_H
#define HARNESS_PLANT_H

/* Plant state [X (3); dtheta_a (3)] at rest at home. */
void plant_init(double xp[6]);
/* Sensors: active joint angles (rad) and rates (rad/s). */
void plant_output(const double xp[6], double theta_a[3], double dtheta_a[3]);
/* One step h with torque tau (N m) held from time t (s). */
void plant_step(double xp[6], const double tau[3], double t);

#endif /* HARNESS_PLANT_H */
