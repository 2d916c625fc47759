/*
 * harness_plant.c: the plant of the test harness (see harness_plant.h).
 */
#include "harness_plant.h"

#include <stddef.h>

#include "ansmc_plant.h"
#include "ansmc_robot.h"
#include "ansmc_scenario.h"

#define ANSMC_R(x) x

void plant_init(double xp[6])
{
    static const double home[3] = ANSMC_SCN_HOME;
    int i;
    for (i = 0; i < 3; ++i) {
        xp[i] = home[i];
        xp[3 + i] = 0.0;
    }
}

void plant_output(const double xp[6], double theta_a[3], double dtheta_a[3])
{
    const double* arg[ANSMC_FN(plant_output_SZ_ARG)];
    double* res[ANSMC_FN(plant_output_SZ_RES)];
    arg[0] = xp;
    res[0] = theta_a;
    res[1] = dtheta_a;
    ANSMC_FN(plant_output)(arg, res, NULL, NULL, 0);
}

void plant_step(double xp[6], const double tau[3], double t)
{
    const double* arg[ANSMC_FN(plant_step_SZ_ARG)];
    double* res[ANSMC_FN(plant_step_SZ_RES)];
    double next[6];
    int i;
    arg[0] = xp;
    arg[1] = tau;
    arg[2] = &t;
    res[0] = next;
    ANSMC_FN(plant_step)(arg, res, NULL, NULL, 0);
    for (i = 0; i < 6; ++i) {
        xp[i] = next[i];
    }
}
