/* Software in the loop, without the tool's simulator: the runtime controller of an exported
 * gait (runtime/gaitctl.c and DIR/<gait>_ctl.h) sampled at a fixed rate, its torque held
 * between samples, on eq. (1) with the exact contact (2) integrated by this file's own
 * fixed-step RK4. The plant's parameters come from the command line (the config's).
 *
 *   sil_rk4 J MU K_S K_C G_L L GAMMA F_MAX EPS ALPHA OMEGA0 RATE CYCLES
 *
 * prints one line: the mean period over the last 10 cycles (s), the worst relative
 * deviation of a period from the 10th cycle on from T_opt, the RMS tracking error over the
 * last 10 cycles (rad), and the allocations made while the controller ran. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "gaitctl.h"
#include GAITCTL_HEADER

/* Every allocation while `counting` is counted (glibc's own allocator does the work). */
extern void *__libc_malloc(size_t n);
extern void *__libc_calloc(size_t n, size_t size);
extern void *__libc_realloc(void *p, size_t n);
extern void __libc_free(void *p);
static long n_alloc;
static int counting;
void *malloc(size_t n)
{
    n_alloc += counting;
    return __libc_malloc(n);
}
void *calloc(size_t n, size_t size)
{
    n_alloc += counting;
    return __libc_calloc(n, size);
}
void *realloc(void *p, size_t n)
{
    n_alloc += counting;
    return __libc_realloc(p, n);
}
void free(void *p)
{
    __libc_free(p);
}

typedef struct {
    double j, mu, ks, kc, gl; /* kg m^2, 1/s, N m/rad, N m/rad, m g l / 2 (N m/rad) */
    double l, gamma, F, eps;  /* m, N/m, N (0: no bound), 1 - cos(delta alpha) */
} plant;

/* Eq. (2): the exact contact torque on a leg. */
static double contact(const plant *p, double q, double v)
{
    if (!(v < 0.0))
        return 0.0;
    double h = p->l * (1.0 - cos(q)), f = p->gamma * (p->eps * p->l - h);
    f = f > 0.0 ? f : 0.0;
    if (p->F > 0.0 && f > p->F)
        f = p->F;
    return p->l * sin(q) * f;
}

/* Eq. (1) with J = j I: q'' = (tau + u - (K + G) q) / j - mu q'. */
static void field(const plant *p, const double x[4], const double u[2], double dx[4])
{
    double kq[2] = {(p->ks + p->kc + p->gl) * x[0] - p->kc * x[1],
                    (p->ks + p->kc + p->gl) * x[1] - p->kc * x[0]};
    for (int i = 0; i < 2; i++) {
        dx[i] = x[2 + i];
        dx[2 + i] = (contact(p, x[i], x[2 + i]) + u[i] - kq[i]) / p->j - p->mu * x[2 + i];
    }
}

static void rk4(const plant *p, double x[4], const double u[2], double h)
{
    double k1[4], k2[4], k3[4], k4[4], y[4];
    field(p, x, u, k1);
    for (int i = 0; i < 4; i++)
        y[i] = x[i] + 0.5 * h * k1[i];
    field(p, y, u, k2);
    for (int i = 0; i < 4; i++)
        y[i] = x[i] + 0.5 * h * k2[i];
    field(p, y, u, k3);
    for (int i = 0; i < 4; i++)
        y[i] = x[i] + h * k3[i];
    field(p, y, u, k4);
    for (int i = 0; i < 4; i++)
        x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
}

int main(int argc, char **argv)
{
    if (argc != 14) {
        fprintf(stderr,
                "usage: sil_rk4 J MU K_S K_C G_L L GAMMA F_MAX EPS ALPHA OMEGA0 RATE CYCLES\n");
        return 2;
    }
    double a[13];
    for (int i = 0; i < 13; i++)
        a[i] = atof(argv[1 + i]);
    plant p = {a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7], a[8]};
    double alpha = a[9], omega0 = a[10], rate = a[11], cycles = a[12];
    const struct gaitctl_gait *g = &GAITCTL_GAIT;
    double T = 2.0 * 3.14159265358979323846 / g->omega_ref, dt = 1.0 / rate;
    int substeps = (int)ceil(dt / 2e-5); /* RK4 steps of at most 20 us between samples */
    struct gaitctl c;
    if (gaitctl_init(&c, g) != GAITCTL_OK || gaitctl_reset(&c, 0.0, omega0) != GAITCTL_OK)
        return 1;
    /* The tool's start scenario: q = (0.1, -0.1) at rest. */
    double x[4] = {0.1, -0.1, 0.0, 0.0}, u[2] = {0.0, 0.0}, uj[2];
    enum { MAX_CYCLES = 400 };
    double crossing[MAX_CYCLES + 1], sq_err[MAX_CYCLES + 1] = {0.0}, n_err[MAX_CYCLES + 1] = {0.0};
    int n_cross = 0;
    long n = (long)(cycles * T * rate);
    double prev = x[0] - x[1];
    for (long k = 0; k < n && n_cross <= MAX_CYCLES; k++) {
        double t = k * dt;
        counting = 1;
        int rc = gaitctl_step(&c, dt, x, x + 2, u);
        counting = 0;
        if (rc != GAITCTL_OK)
            return 1;
        if (g->actuation == GAITCTL_HIP) {
            uj[0] = u[0];
            uj[1] = -u[0];
        } else {
            uj[0] = u[0];
            uj[1] = u[1];
        }
        double xr[4], uff[2], psi = gaitctl_phase(&c);
        gaitctl_reference(g, psi, (long)floor(psi / 3.14159265358979323846), xr, uff, NULL);
        double e0 = x[0] - xr[0], e1 = x[1] - xr[1];
        if (n_cross > 0) {
            sq_err[n_cross - 1] += e0 * e0 + e1 * e1;
            n_err[n_cross - 1] += 1.0;
        }
        double h = dt / substeps;
        for (int s = 0; s < substeps; s++) {
            double before[4] = {x[0], x[1], x[2], x[3]};
            rk4(&p, x, uj, h);
            double now = x[0] - x[1];
            /* An increasing zero crossing of q1 - q2, located by linear interpolation. */
            if (prev < 0.0 && now >= 0.0) {
                double d0 = before[0] - before[1];
                crossing[n_cross++] = t + s * h + h * (-d0) / (now - d0);
                if (n_cross > MAX_CYCLES)
                    break;
            }
            prev = now;
        }
    }
    int n_cycles = n_cross - 1;
    if (n_cycles < 20) {
        fprintf(stderr, "sil_rk4: %d cycles only\n", n_cycles);
        return 1;
    }
    double sum = 0.0, worst = 0.0, se = 0.0, ne = 0.0;
    for (int k = 10; k < n_cycles; k++)
        worst = fmax(worst, fabs((crossing[k + 1] - crossing[k]) - T) / T);
    for (int k = n_cycles - 10; k < n_cycles; k++) {
        sum += crossing[k + 1] - crossing[k];
        se += sq_err[k];
        ne += n_err[k];
    }
    printf("%.12g %.6g %.6g %ld\n", sum / 10.0, worst, sqrt(se / ne), n_alloc);
    (void)alpha;
    return 0;
}
