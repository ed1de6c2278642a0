/* The Floquet multipliers of the gait's three cycles: DIR/<gait>_floquet.csv. */
#include <math.h>
#include <stdio.h>

#include "dsg_floquet.h"
#include "dsg_io.h"
#include "dsg_outputs.h"

static int write_floquet(const dsg_gait_result *r, const char *dir, const char *file, char *err,
                         size_t errlen)
{
    const dsg_floquet *fl = r->floquet;
    if (!fl)
        return 1;
    dsg_afile af = {0};
    if (dsg_afile_open_to(&af, r->sink, dir, file, err, errlen))
        return -1;
    fputs("cycle,index,re,im,modulus\n", af.f);
    for (int k = 0; k < DSG_FLOQUET_CYCLES; k++) {
        const dyn_floquet *c = &fl->cycle[k];
        if (!fl->ran[k] || c->status != DYN_SIM_OK)
            continue;
        /* The nontrivial multipliers; an autonomous loop's trivial one (along the flow)
         * last, with index -1. */
        for (int j = 0; j < c->n; j++) {
            const double v[3] = {c->re[j], c->im[j], hypot(c->re[j], c->im[j])};
            fprintf(af.f, "%s,%d,", dsg_floquet_cycle_names[k], j == c->trivial ? -1 : j);
            dsg_put_nums(af.f, v, 3);
            fputc('\n', af.f);
        }
    }
    return dsg_afile_commit(&af, err, errlen);
}

const dsg_gait_output dsg_output_floquet_csv = {
    .suffix = "_floquet.csv",
    .caption = "Floquet multipliers of the open-loop, natural-oscillation and tracking cycles",
    .write = write_floquet};
