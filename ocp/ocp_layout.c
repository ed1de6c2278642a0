/* The layout of the NLP: variable and constraint indices, the method's blocks and the
 * sparsity of the Jacobian and the Hessian, built once per problem size (the callbacks only
 * fill numbers, as in Ipopt's hs071_c.c). */
#include <stdlib.h>
#include <string.h>

#include "ocp_nlp_impl.h"

const ocp_method_type *ocp_method_get(ocp_method m)
{
    return m == OCP_TRAPEZOIDAL ? &ocp_trapezoidal : &ocp_hermite_simpson;
}

void ocp_nlp_free(ocp_nlp *nlp)
{
    for (int s = 0; nlp->seg && s < nlp->n_seg; s++) {
        free(nlp->seg[s].blocks);
        free(nlp->seg[s].w_obj);
    }
    ocp_eval_free(nlp);
    free(nlp->seg);
    free(nlp->par);
    free(nlp->jac);
    free(nlp->hess);
    memset(nlp, 0, sizeof *nlp);
}

static int is_stiffness(int key)
{
    return key == OCP_KEY_LEG_STIFFNESS || key == OCP_KEY_HIP_STIFFNESS;
}

/* The second derivatives in two parameters are nonzero only between contact parameters (the
 * field is linear in the stiffnesses and in T's factor h). */
static int couples(int ka, int kb)
{
    return ka != OCP_PERIOD && kb != OCP_PERIOD && !is_stiffness(ka) && !is_stiffness(kb);
}

static int layout_segments(ocp_nlp *nlp, const ocp_nlp_spec *spec)
{
    int xo = 0, go = 0;
    for (int g = 0; g < nlp->n_seg; g++) {
        ocp_seg *S = &nlp->seg[g];
        S->prob = &spec->probs[g];
        S->weight = spec->weights ? spec->weights[g] : 1.0;
        S->P = nlp->method->points(nlp->N);
        S->n_blocks = nlp->method->blocks(nlp->N);
        S->blocks = calloc((size_t)S->n_blocks, sizeof *S->blocks);
        S->w_obj = calloc((size_t)S->P, sizeof *S->w_obj);
        if (!S->blocks || !S->w_obj)
            return -1;
        nlp->method->build(nlp->N, S->blocks, S->w_obj);
        S->x0 = xo;
        S->g0 = go;
        xo += OCP_NZ * S->P;
        go += 4 * S->n_blocks;
        S->np = 0;
        for (int j = 0; j < nlp->n_par; j++) {
            const ocp_param *p = &nlp->par[j];
            if (p->key == OCP_PERIOD ? p->seg != g : (p->seg != g && p->seg != -1))
                continue;
            if (S->np == OCP_MAX_LOCAL || (p->key == OCP_PERIOD) != (S->np == 0))
                return -1; /* the gait's period first, each key once */
            S->par[S->np++] = j;
            if (p->key != OCP_PERIOD) {
                if (is_stiffness(p->key))
                    S->has_stiffness = 1;
                else
                    S->has_contact = 1;
            }
        }
        if (S->np == 0)
            return -1;
    }
    nlp->ip0 = xo;
    nlp->n = xo + nlp->n_par;
    nlp->m = go;
    return 0;
}

static int layout_jacobian(ocp_nlp *nlp)
{
    int cap = 0;
    for (int g = 0; g < nlp->n_seg; g++)
        cap += nlp->seg[g].n_blocks * 4 * (3 * OCP_NZ + nlp->seg[g].np);
    nlp->jac = malloc((size_t)cap * sizeof *nlp->jac);
    if (!nlp->jac)
        return -1;
    int e = 0;
    /* Rows 0, 1 (q' = v): the state q_r and, through f, v_r. Rows 2, 3 (v' = f): through f
     * every variable of the point (J^-1 mixes the legs) and every free parameter; all rows
     * through h the period. */
    for (int g = 0; g < nlp->n_seg; g++) {
        const ocp_seg *S = &nlp->seg[g];
        for (int bi = 0; bi < S->n_blocks; bi++) {
            const ocp_block *b = &S->blocks[bi];
            for (int r = 0; r < 4; r++) {
                for (int si = 0; si < b->n; si++) {
                    const ocp_slot *s = &b->s[si];
                    int has_f = s->b != 0.0;
                    if (r < 2) {
                        if (s->a != 0.0)
                            nlp->jac[e++] = (ocp_jac_entry){g, bi, r, si, r};
                        if (has_f)
                            nlp->jac[e++] = (ocp_jac_entry){g, bi, r, si, OCP_VV1 + r};
                    } else if (has_f) {
                        for (int c = 0; c < OCP_NZ; c++)
                            nlp->jac[e++] = (ocp_jac_entry){g, bi, r, si, c};
                    } else if (s->a != 0.0) {
                        nlp->jac[e++] = (ocp_jac_entry){g, bi, r, si, r};
                    }
                }
                for (int lp = 0; lp < S->np; lp++)
                    if (lp == 0 || r >= 2)
                        nlp->jac[e++] = (ocp_jac_entry){g, bi, r, -1, OCP_NZ + lp};
            }
        }
        nlp->seg[g].jac_end = e;
    }
    nlp->nnz_jac = e;
    return 0;
}

static int layout_hessian(ocp_nlp *nlp)
{
    int cap = nlp->n_par * nlp->n_par;
    for (int g = 0; g < nlp->n_seg; g++)
        cap += nlp->seg[g].P * (17 + 4 * nlp->seg[g].np) + nlp->seg[g].np;
    nlp->hess = malloc((size_t)cap * sizeof *nlp->hess);
    if (!nlp->hess)
        return -1;
    int e = 0;
    /* Per point, per leg (q,q), (v,q), (v,v) from the contact; (u,u) from the objective;
     * the period couples to every variable through h = T / (2N), a free parameter to the
     * point's q and v through f. */
    for (int g = 0; g < nlp->n_seg; g++) {
        ocp_seg *S = &nlp->seg[g];
        for (int p = 0; p < S->P; p++) {
            for (int i = 0; i < 2; i++) {
                nlp->hess[e++] = (ocp_hess_entry){.kind = OCP_H_ZZ, g, p, OCP_VQ1 + i, OCP_VQ1 + i};
                nlp->hess[e++] = (ocp_hess_entry){.kind = OCP_H_ZZ, g, p, OCP_VV1 + i, OCP_VQ1 + i};
                nlp->hess[e++] = (ocp_hess_entry){.kind = OCP_H_ZZ, g, p, OCP_VV1 + i, OCP_VV1 + i};
            }
            nlp->hess[e++] = (ocp_hess_entry){.kind = OCP_H_ZZ, g, p, OCP_VU1, OCP_VU1};
            nlp->hess[e++] = (ocp_hess_entry){.kind = OCP_H_ZZ, g, p, OCP_VU2, OCP_VU2};
            /* The electrical objective couples each torque to its actuator's rate. */
            if (nlp->objective == OCP_OBJECTIVE_ELECTRICAL && S->prob->actuation == DYN_ACT_HIP) {
                nlp->hess[e++] = (ocp_hess_entry){.kind = OCP_H_OBJ, g, p, OCP_VV2, OCP_VV1};
                nlp->hess[e++] = (ocp_hess_entry){.kind = OCP_H_OBJ, g, p, OCP_VU1, OCP_VV1};
                nlp->hess[e++] = (ocp_hess_entry){.kind = OCP_H_OBJ, g, p, OCP_VU1, OCP_VV2};
            } else if (nlp->objective == OCP_OBJECTIVE_ELECTRICAL) {
                nlp->hess[e++] = (ocp_hess_entry){.kind = OCP_H_OBJ, g, p, OCP_VU1, OCP_VV1};
                nlp->hess[e++] = (ocp_hess_entry){.kind = OCP_H_OBJ, g, p, OCP_VU2, OCP_VV2};
            }
            for (int c = 0; c < OCP_NZ; c++)
                nlp->hess[e++] = (ocp_hess_entry){.kind = OCP_H_PZ, .seg = g, .point = p, .lc = c};
            for (int lp = 1; lp < S->np; lp++)
                for (int c = 0; c < 4; c++)
                    nlp->hess[e++] =
                        (ocp_hess_entry){.kind = OCP_H_PZ, .seg = g, .point = p, .lc = c, .lp = lp};
        }
        for (int lp = 1; lp < S->np; lp++)
            nlp->hess[e++] = (ocp_hess_entry){.kind = OCP_H_PT, .seg = g, .lp = lp};
        S->hess_end = e;
    }
    for (int a = 0; a < nlp->n_par; a++)
        for (int b = 0; b <= a; b++)
            if (couples(nlp->par[a].key, nlp->par[b].key))
                nlp->hess[e++] = (ocp_hess_entry){.kind = OCP_H_PP, .gp = a, .gq = b};
    nlp->nnz_hess = e;
    return 0;
}

int ocp_nlp_build(ocp_nlp *nlp, const ocp_nlp_spec *spec, int N, const ocp_method_type *method)
{
    memset(nlp, 0, sizeof *nlp);
    if (spec->n_seg < 1 || spec->n_par < 1 || N < 1)
        return -1;
    nlp->method = method;
    nlp->objective = spec->objective;
    nlp->N = N;
    nlp->n_seg = spec->n_seg;
    nlp->n_par = spec->n_par;
    nlp->seg = calloc((size_t)spec->n_seg, sizeof *nlp->seg);
    nlp->par = malloc((size_t)spec->n_par * sizeof *nlp->par);
    if (!nlp->seg || !nlp->par)
        return -1;
    memcpy(nlp->par, spec->par, (size_t)spec->n_par * sizeof *nlp->par);
    if (layout_segments(nlp, spec) || layout_jacobian(nlp) || layout_hessian(nlp))
        return -1;
    return 0;
}
