/* A robot's control loop around one exported gait: every line of stdin is a sample
 * "t q1 q2 dq1 dq2" (s, rad, rad/s), every line of stdout the torques to hold until the
 * next one (N m: "u1 u2" for two leg actuators, "u" for a hip motor). On the robot, the read
 * is the encoders and the write the motor drivers, at the loop's fixed rate (1 kHz here). */
#include <stdio.h>

#include "gaitctl.h"
#include GAITCTL_HEADER /* DIR/<gait>_ctl.h, e.g. -DGAITCTL_HEADER='"walk_F100_ctl.h"' */

int main(void)
{
    struct gaitctl c;
    if (gaitctl_init(&c, &GAITCTL_GAIT) != GAITCTL_OK) {
        fprintf(stderr, "loop: the gait cannot be played\n");
        return 1;
    }
    double t, t_last = 0.0, q[2], dq[2], u[2];
    int first = 1;
    while (scanf("%lf %lf %lf %lf %lf", &t, &q[0], &q[1], &dq[0], &dq[1]) == 5) {
        double dt = first ? 1e-3 : t - t_last; /* 1 kHz: the first dt is checked, not used */
        int rc = gaitctl_step(&c, dt, q, dq, u);
        if (rc != GAITCTL_OK)
            fprintf(stderr, "loop: sample at t = %g refused (%d): torque 0\n", t, rc);
        if (GAITCTL_GAIT.actuation == GAITCTL_HIP)
            printf("%.9g\n", u[0]);
        else
            printf("%.9g %.9g\n", u[0], u[1]);
        t_last = t;
        first = 0;
    }
    return 0;
}
