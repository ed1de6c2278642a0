#include "dsg_energy.h"

#include <math.h>

/* The actuator torques of joint torques tau (their least-squares preimage, unsaturated). */
static void actuator_torques(const dyn_actuation *a, const double tau[2], double u[2])
{
    dyn_actuation free = *a;
    double applied[2];
    free.u_max = INFINITY;
    dyn_actuation_apply(&free, tau, u, applied, NULL);
}

/* The quadrature over the solved cycle res of actuation a into e. */
static void optimal_cycle(const dyn_actuation *a, const ocp_result *res, dyn_energy *e)
{
    dyn_energy_begin(e, a);
    /* Both steps of the cycle, every collocation interval cut into equal pieces. */
    int n = 2 * res->intervals * DSG_ENERGY_SAMPLES;
    for (int k = 0; k <= n; k++) {
        double t = res->T_opt * k / n, x[4], tau[2], u[2];
        ocp_sample(res, k == n ? res->T_opt * (1.0 - 1e-15) : t, x, tau);
        actuator_torques(a, tau, u);
        dyn_energy_add(e, t, x + 2, u);
    }
}

double dsg_energy_work_pos(dyn_actuation_type type, const ocp_result *res)
{
    if (!(res->T_opt > 0.0) || !res->u)
        return NAN;
    dyn_actuation a = dyn_actuation_default();
    a.type = type;
    dyn_energy e;
    optimal_cycle(&a, res, &e);
    return e.work_pos;
}

void dsg_energy_optimal(const dsg_job *job, const ocp_result *res, dsg_row *row)
{
    const dsg_gait *g = job->gait;
    if (!(res->T_opt > 0.0) || !res->u)
        return;
    dyn_energy e;
    optimal_cycle(&g->actuation, res, &e);
    double alpha = g->contact.alpha, l = g->model.leg_length;
    row->u_peak = e.u_peak;
    row->u_at_bound = e.t_bound / e.duration;
    row->work_pos = e.work_pos;
    row->power_mean = e.work_pos / res->T_opt;
    row->cot = dyn_energy_cot(e.work_pos, g->leg_mass, g->gravity, l, alpha);
    if (g->actuation.motor.torque_constant > 0.0) {
        row->energy_elec = dyn_energy_copper(&e) + e.work_pos;
        row->cot_elec = dyn_energy_cot(row->energy_elec, g->leg_mass, g->gravity, l, alpha);
    }
}

double dsg_energy_tracked(const dsg_gait *g, const dyn_track_run *run, int n)
{
    if (n <= 0 || run->n_cycles < n)
        return NAN;
    double a = run->cycle_start[run->n_cycles - n], b = a, T = 0.0;
    for (int k = run->n_cycles - n; k < run->n_cycles; k++)
        b += run->period[k];
    dyn_energy e;
    dyn_energy_begin(&e, &g->actuation);
    for (int k = 0; k < run->n_samples; k++) {
        const double *s = run->samples + (size_t)k * DYN_TRACK_COLS;
        if (s[0] < a || s[0] > b)
            continue;
        double u[2];
        actuator_torques(&g->actuation, s + 5, u);
        dyn_energy_add(&e, s[0], s + 3, u);
    }
    T = (b - a) / n;
    /* The samples span the cycles to within one sample interval: work per unit time. */
    return e.duration > 0.0 ? e.work_pos / e.duration * T : NAN;
}
