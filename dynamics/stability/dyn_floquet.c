#include "dyn_floquet.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dyn_lapack.h"
#include "dyn_sim_modes.h"

/* Solves A z = b (n x n, row-major A) in place of b. Returns 0, or -1 when singular. */
static int solve(int n, const double *A, double *b)
{
    double a[(DYN_SIM_NX + 1) * (DYN_SIM_NX + 1)];
    int ipiv[DYN_SIM_NX + 1], one = 1, info = 0;
    for (int r = 0; r < n; r++)
        for (int k = 0; k < n; k++)
            a[k * n + r] = A[r * n + k]; /* column-major for LAPACK */
    dgesv_(&n, &one, a, &n, ipiv, b, &n, &info);
    return info == 0 ? 0 : -1;
}

static void field_at(const dyn_sim_setup *s, double t, const double *x, double *f)
{
    dyn_sim_modes c;
    double xs[DYN_SIM_NX];
    memcpy(xs, x, (size_t)(4 + s->n_ctrl) * sizeof *x);
    dyn_sim_modes_init(&c, s);
    dyn_sim_modes_start(&c, t, xs);
    dyn_sim_modes_field(&c, t, xs, f, NULL);
}

/* Orders n multipliers by decreasing modulus (a conjugate pair's positive imaginary part
 * first): LAPACK's order follows the matrix, and rows that move with it cannot be compared
 * from one run to the next. */
static void sort_multipliers(int n, double *re, double *im)
{
    for (int i = 1; i < n; i++) {
        double r = re[i], m = im[i], a = hypot(r, m);
        int j = i;
        for (; j > 0; j--) {
            double b = hypot(re[j - 1], im[j - 1]);
            if (b > a || (b == a && (re[j - 1] > r || (re[j - 1] == r && im[j - 1] >= m))))
                break;
            re[j] = re[j - 1];
            im[j] = im[j - 1];
        }
        re[j] = r;
        im[j] = m;
    }
}

/* An autonomous orbit's monodromy maps the flow direction u = f(x0) / |f(x0)| to itself:
 * in an orthonormal basis (u, Q) it is block triangular, [[u'Mu, u'MQ], [0, Q'MQ]]. The
 * trivial multiplier is u'Mu (1 when the sensitivities and the orbit are right), the
 * others the eigenvalues of Q'MQ (a nearly neutral direction does not mix with it). Q
 * from a Householder reflection taking e_1 to -+u. Returns 0 or -1. */
static int trivial_split(int n, const dyn_sim_setup *s, dyn_floquet *out)
{
    double f[DYN_SIM_NX] = {0}, v[DYN_SIM_NX] = {0}, H[DYN_SIM_NX * DYN_SIM_NX];
    field_at(s, 0.0, out->x0, f);
    double nf = 0.0;
    for (int k = 0; k < n; k++)
        nf += f[k] * f[k];
    nf = sqrt(nf);
    if (!(nf > 0.0))
        return -1;
    for (int k = 0; k < n; k++)
        v[k] = f[k] / nf;
    double lt = 0.0;
    for (int a = 0; a < n; a++)
        for (int b = 0; b < n; b++)
            lt += v[a] * out->M[a * n + b] * v[b];
    v[0] += v[0] >= 0.0 ? 1.0 : -1.0;
    double vv = 0.0;
    for (int k = 0; k < n; k++)
        vv += v[k] * v[k];
    for (int a = 0; a < n; a++)
        for (int b = 0; b < n; b++)
            H[a * n + b] = (a == b ? 1.0 : 0.0) - 2.0 * v[a] * v[b] / vv;
    /* B = Q' M Q with Q the columns 1..n-1 of H. */
    int m = n - 1;
    double B[DYN_SIM_NX * DYN_SIM_NX];
    for (int i = 0; i < m; i++)
        for (int j = 0; j < m; j++) {
            double w = 0.0;
            for (int a = 0; a < n; a++)
                for (int b = 0; b < n; b++)
                    w += H[a * n + 1 + i] * out->M[a * n + b] * H[b * n + 1 + j];
            B[i * m + j] = w;
        }
    if (dyn_eigenvalues(m, B, out->re, out->im))
        return -1;
    sort_multipliers(m, out->re, out->im);
    out->re[m] = lt;
    out->im[m] = 0.0;
    out->trivial = m;
    return 0;
}

/* The period map's residual r = x(T; x0) - x0 - shift (max norm in *res) and monodromy M
 * at x0; xe the state at the end. A forced loop runs for T; an autonomous one (section 1)
 * until it returns to the section q1 = q2, near T, and *T receives that return time.
 * Returns 0, or -1 when the solver cannot be set up. */
static int period_map(const dyn_sim_setup *s, const double *x0, double *T, int section,
                      const double *shift, const dyn_monodromy_options *o, dyn_floquet *out,
                      double *M, double *xe, double *r, double *res, char *err, size_t errlen)
{
    int n = 4 + s->n_ctrl;
    dyn_monodromy_options os = *o;
    os.section = section;
    if (dyn_monodromy(s, x0, *T, &os, M, xe, &out->stats, err, errlen))
        return -1;
    out->monodromies++;
    out->steps += out->stats.steps;
    out->status = out->stats.status;
    *res = INFINITY;
    if (out->status != DYN_SIM_OK)
        return 0;
    if (section)
        *T = out->stats.t_end;
    *res = 0.0;
    for (int k = 0; k < n; k++) {
        r[k] = xe[k] - x0[k] - (shift ? shift[k] : 0.0);
        *res = fmax(*res, fabs(r[k]));
    }
    return 0;
}

/* Puts x exactly on the section q1 = q2: CVODES then leaves the crossing's root function
 * inactive at the start, where one within rounding of t = 0 would be found twice (an
 * error). */
static void onto_section_exactly(double *x)
{
    x[1] = x[0];
}

/* Moves x (plant and controller states) along its trajectory to the first rising crossing
 * of the section q1 = q2 within 1.5 T. Returns 0 (out->status says whether it got there),
 * or -1 when the simulation cannot be set up. */
static int onto_section(const dyn_sim_setup *s, double *x, double T, dyn_floquet *out, char *err,
                        size_t errlen)
{
    dyn_sim_setup c = *s;
    memcpy(c.ctrl_x0, x + 4, (size_t)s->n_ctrl * sizeof *x);
    dyn_sim_log log = {0};
    dyn_sim_stats st;
    int rc = dyn_simulate(&c, x, 1.5 * T, &log, &st, err, errlen);
    out->status = st.status;
    if (!rc && st.status == DYN_SIM_OK && log.n_crossings == 0)
        out->status = DYN_SIM_LIMIT;
    else if (!rc && st.status == DYN_SIM_OK) {
        memcpy(x, log.crossing_x, (size_t)(4 + s->n_ctrl) * sizeof *x);
        onto_section_exactly(x);
    }
    dyn_sim_log_free(&log);
    return rc;
}

/* Largest |v_k| of n components. */
static double max_norm(int n, const double *v)
{
    double w = 0.0;
    for (int k = 0; k < n; k++)
        w = fmax(w, fabs(v[k]));
    return w;
}

/* Newton stops when its correction of the orbit point is below ORBIT_XTOL (1 + |x0|), max
 * norm: there the multipliers are as accurate as the monodromy itself. */
#define ORBIT_XTOL 1e-8

/* Residual (state units) below which the period map is accurate only to its integration
 * tolerance. */
#define NOISE_FLOOR_RES 1e-6

/* Newton's search for an orbit: the loop, the orbit so far (in out) and its residual. */
typedef struct {
    const dyn_sim_setup *s;
    int autonomous;
    const double *shift;
    const dyn_monodromy_options *o;
    dyn_floquet *out;
    int n, m;              /* states; unknowns (with the return time when autonomous) */
    double xe[DYN_SIM_NX]; /* x(T; x0) */
    double r[DYN_SIM_NX + 1], res;
} newton;

/* Newton's system for x(T; x0) - x0 - shift = 0, x0 held on the section for an autonomous
 * orbit (the bordered column f(x(T)) takes up the change of the return time): A d = -r. */
static void newton_system(const newton *nw, double *A, double *d)
{
    int n = nw->n, m = nw->m;
    double fe[DYN_SIM_NX] = {0};
    if (nw->autonomous)
        field_at(nw->s, nw->out->T, nw->xe, fe);
    for (int a = 0; a < n; a++) {
        for (int b = 0; b < n; b++)
            A[a * m + b] = nw->out->M[a * n + b] - (a == b ? 1.0 : 0.0);
        if (nw->autonomous)
            A[a * m + n] = fe[a];
        d[a] = -nw->r[a];
    }
    if (nw->autonomous) {
        A[n * m + 0] = 1.0;
        A[n * m + 1] = -1.0;
    }
}

enum { STEP_ACCEPTED = 1, STEP_AT_FLOOR = 2, STEP_CONVERGED = 4 };

/* The damped step along d (of length step) by Deuflhard's natural monotonicity test, the
 * orbit moved there when a trial passes. Returns STEP_* flags, or -1 with a message. */
static int newton_step(newton *nw, const double *A, const double *d, double step, double xtol,
                       char *err, size_t errlen)
{
    dyn_floquet *out = nw->out;
    int n = nw->n, flags = 0;
    for (double lam = 1.0; lam > 1e-3 && !(flags & (STEP_ACCEPTED | STEP_AT_FLOOR)); lam *= 0.5) {
        /* An autonomous trial returns to the section when it does: the last return time
         * only bounds the search (a far step may predict any, even a negative, one). */
        double x1[DYN_SIM_NX] = {0}, T1 = out->T;
        double M1[DYN_SIM_NX * DYN_SIM_NX], xe1[DYN_SIM_NX], r1[DYN_SIM_NX];
        double res1, d1[DYN_SIM_NX + 1] = {0};
        for (int k = 0; k < n; k++)
            x1[k] = out->x0[k] + lam * d[k];
        if (nw->autonomous)
            onto_section_exactly(x1);
        dyn_sim_status keep = out->status;
        if (period_map(nw->s, x1, &T1, nw->autonomous, nw->shift, nw->o, out, M1, xe1, r1, &res1,
                       err, errlen))
            return -1;
        dyn_sim_status got = out->status;
        out->status = keep;
        if (got != DYN_SIM_OK)
            continue;
        /* Deuflhard's natural monotonicity test: the simplified Newton correction at the
         * trial point (the old Jacobian's) must be shorter than the step. Not the residual:
         * near a nearly neutral direction a good step leaves a residual in the well-restored
         * directions, from the orbits' curvature, that is larger than the small one along
         * the neutral direction it removed. */
        for (int k = 0; k < n; k++)
            d1[k] = -r1[k];
        double theta = solve(nw->m, A, d1) ? INFINITY : max_norm(n, d1) / step;
        /* Near the orbit a full step that gains neither a factor 4 in the residual nor in the
         * correction is at the integration's noise floor: halving it would only chase that
         * noise. */
        int at_floor =
            lam == 1.0 && nw->res < NOISE_FLOOR_RES && !(res1 < 0.25 * nw->res) && !(theta < 0.25);
        if (at_floor)
            flags |= STEP_AT_FLOOR;
        if (at_floor ? res1 < nw->res : theta <= 1.0 - 0.25 * lam) {
            memcpy(out->x0, x1, sizeof x1);
            out->T = T1;
            memcpy(out->M, M1, sizeof M1);
            memcpy(nw->xe, xe1, sizeof xe1);
            memcpy(nw->r, r1, sizeof r1);
            nw->res = res1;
            flags |= STEP_ACCEPTED;
            /* The simplified correction from there, below xtol: converged. */
            if (theta * step <= xtol)
                flags |= STEP_CONVERGED;
        }
    }
    return flags;
}

/* The orbit's multipliers and the largest nontrivial modulus (left NaN on failure). */
static void orbit_multipliers(const dyn_sim_setup *s, int autonomous, dyn_floquet *out)
{
    int n = out->n;
    if (!autonomous) {
        if (dyn_eigenvalues(n, out->M, out->re, out->im))
            return;
        sort_multipliers(n, out->re, out->im);
    } else if (trivial_split(n, s, out)) {
        return;
    }
    out->max_modulus = 0.0;
    for (int k = 0; k < n; k++)
        if (k != out->trivial)
            out->max_modulus = fmax(out->max_modulus, hypot(out->re[k], out->im[k]));
}

int dyn_floquet_orbit(const dyn_sim_setup *s, const double *x_guess, double T, int autonomous,
                      const double *shift, const dyn_monodromy_options *o, dyn_floquet *out,
                      char *err, size_t errlen)
{
    int n = 4 + s->n_ctrl;
    memset(out, 0, sizeof *out);
    out->n = n;
    out->autonomous = autonomous;
    out->trivial = -1;
    out->max_modulus = NAN;
    memcpy(out->x0, x_guess, (size_t)n * sizeof *x_guess);
    out->T = T;
    /* An autonomous orbit is sought on the section q1 = q2 (a Poincare map): its return
     * time comes from the event, exactly. A linearised period with a phase condition would
     * mix the phase error into the amplitude residual, which a nearly neutral amplitude
     * magnifies (README). */
    if (autonomous && onto_section(s, out->x0, T, out, err, errlen))
        return -1;
    newton nw = {.s = s,
                 .autonomous = autonomous,
                 .shift = shift,
                 .o = o,
                 .out = out,
                 .n = n,
                 .m = autonomous ? n + 1 : n,
                 .res = INFINITY};
    if (out->status == DYN_SIM_OK && period_map(s, out->x0, &out->T, autonomous, shift, o, out,
                                                out->M, nw.xe, nw.r, &nw.res, err, errlen))
        return -1;
    int it = 0;
    for (; it < 12 && out->status == DYN_SIM_OK && nw.res > 1e-11; it++) {
        double A[(DYN_SIM_NX + 1) * (DYN_SIM_NX + 1)] = {0}, d[DYN_SIM_NX + 1] = {0};
        newton_system(&nw, A, d);
        if (solve(nw.m, A, d))
            break;
        double step = max_norm(n, d), xtol = ORBIT_XTOL * (1.0 + max_norm(n, out->x0));
        if (step <= xtol)
            break; /* the orbit point is known to xtol: a step would cost a monodromy */
        int flags = newton_step(&nw, A, d, step, xtol, err, errlen);
        if (flags < 0)
            return -1;
        if (!(flags & STEP_ACCEPTED) || (flags & (STEP_AT_FLOOR | STEP_CONVERGED)))
            break;
    }
    out->residual = nw.res;
    out->newton_iterations = it;
    if (out->status == DYN_SIM_OK)
        orbit_multipliers(s, autonomous, out);
    return 0;
}

/* The natural loop's transient, 40 s + 12 T0 from the start of the omega_nl measurement,
 * at this tolerance: the gain's equilibrium attracts, so the transient's integration
 * error decays in the NL_DECAY s at 1e-10 that follow (not tested: the gain moves there by
 * that error, not by the transient). */
#define NL_TRANSIENT_RTOL 1e-7
#define NL_DECAY 10.0

/* Then 20 s chunks at 1e-10, up to NL_CHUNKS of them, until one moves the held gain by less
 * than NL_GAIN_SETTLED (how close to its limit that leaves it: docs/whole_run_speed.md). */
#define NL_CHUNK 20.0
#define NL_CHUNKS 9
#define NL_GAIN_SETTLED 1e-7

dyn_sim_status dyn_natural_steady(const dyn_model *m, const dyn_contact *c, const double mode[2],
                                  double omega0, const dyn_actuation *act, dyn_natural_fb *fb,
                                  double x_end[4])
{
    dyn_sim_setup s;
    dyn_natural_loop(m, c, mode, act, fb, &s);
    fb->kappa = 1.0;
    /* From the start of the omega_nl measurement (dyn_natural.c), on in chunks until the
     * gain has settled: the in-phase mode, damped only by mu, takes minutes to go. */
    double x0[4] = {0.5 * c->alpha * fb->z[0], 0.5 * c->alpha * fb->z[1], 0.0, 0.0};
    double T0 = 2.0 * M_PI / omega0;
    dyn_sim_stats st = {0};
    char err[200];
    int rc = 0;
    /* Held at its integral part over the last cycle: on an orbit whose two half-swings
     * differ the turning points' errors alternate in sign, +-e, and with them the integral
     * part by gain_i e (and the proportional part by gain_p e). Its mean over the two is the
     * mean applied gain; the value after the last turn would hold one of two loops,
     * chosen by the parity of the turns simulated. */
    s.rtol = 1e-10;
    s.atol = 1e-12;
    double held = fb->kappa_i;
    for (int k = 0; k <= NL_CHUNKS && !rc; k++) {
        double before = held;
        rc = k ? dyn_simulate(&s, x0, NL_CHUNK, NULL, &st, err, sizeof err)
               : dyn_simulate_settle(&s, x0, 40.0 + 12.0 * T0, NL_TRANSIENT_RTOL, NL_DECAY, &st,
                                     err, sizeof err);
        memcpy(x0, st.x_end, sizeof x0);
        held = fb->kappa_i;
        if (fb->n_turn_eta > 0)
            held -= 0.5 * fb->gain_i * (fb->alpha - fb->turn_eta[fb->n_turn_eta - 1]) / fb->alpha;
        fb->n_turn_eta = 0;
        if (rc || st.status != DYN_SIM_OK || (k && fabs(held - before) < NL_GAIN_SETTLED))
            break;
    }
    free(fb->turn_eta);
    fb->turn_eta = NULL;
    fb->n_turn_eta = fb->cap_turn_eta = 0;
    fb->kappa_i = fb->kappa = held;
    if (rc)
        return DYN_SIM_SOLVER_ERROR;
    memcpy(x_end, st.x_end, 4 * sizeof *x_end);
    return st.status;
}
