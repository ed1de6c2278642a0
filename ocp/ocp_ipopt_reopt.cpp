// Ipopt's C++ application for a problem re-solved with the same structure (ocp_reopt_impl.h):
// the one C++ file of the tool. The C interface builds a new application at every
// IpoptSolve (its set-up and MUMPS' symbolic analysis again at every point of a curve);
// this one keeps it, ReOptimizeTNLP with warm_start_same_structure from the second solve.
#include "ocp_mumps_lock.h"
#include "ocp_reopt_impl.h"

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>

#include <cstring>
#include <new>

namespace
{

class ReoptTNLP : public Ipopt::TNLP
{
  public:
    explicit ReoptTNLP(const ocp_reopt_nlp &nlp) : nlp_(nlp) {}

    // The start and where the solution goes (set before each solve).
    double *x = nullptr, *g = nullptr, *lambda = nullptr, *z_L = nullptr, *z_U = nullptr;
    double obj = 0.0;
    int last_iter = 0; // of the last solve (0: it never factored the KKT matrix)

    bool get_nlp_info(Ipopt::Index &n, Ipopt::Index &m, Ipopt::Index &nnz_jac, Ipopt::Index &nnz_h,
                      IndexStyleEnum &style) override
    {
        n = nlp_.n;
        m = nlp_.m;
        nnz_jac = nlp_.nnz_jac;
        nnz_h = nlp_.nnz_hess;
        style = C_STYLE;
        return true;
    }

    bool get_bounds_info(Ipopt::Index n, Ipopt::Number *xl, Ipopt::Number *xu, Ipopt::Index m,
                         Ipopt::Number *gl, Ipopt::Number *gu) override
    {
        std::memcpy(xl, nlp_.xl, static_cast<size_t>(n) * sizeof *xl);
        std::memcpy(xu, nlp_.xu, static_cast<size_t>(n) * sizeof *xu);
        std::memset(gl, 0, static_cast<size_t>(m) * sizeof *gl);
        std::memset(gu, 0, static_cast<size_t>(m) * sizeof *gu);
        return true;
    }

    bool get_scaling_parameters(Ipopt::Number &obj_scaling, bool &use_x_scaling, Ipopt::Index n,
                                Ipopt::Number *x_scaling, bool &use_g_scaling, Ipopt::Index m,
                                Ipopt::Number *g_scaling) override
    {
        obj_scaling = nlp_.obj_scale;
        use_x_scaling = use_g_scaling = true;
        std::memcpy(x_scaling, nlp_.x_scale, static_cast<size_t>(n) * sizeof *x_scaling);
        std::memcpy(g_scaling, nlp_.g_scale, static_cast<size_t>(m) * sizeof *g_scaling);
        return true;
    }

    bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number *x0, bool init_z,
                            Ipopt::Number *zl, Ipopt::Number *zu, Ipopt::Index m, bool init_lambda,
                            Ipopt::Number *l0) override
    {
        size_t bn = static_cast<size_t>(n) * sizeof(double);
        if (init_x)
            std::memcpy(x0, x, bn);
        if (init_z) {
            std::memcpy(zl, z_L, bn);
            std::memcpy(zu, z_U, bn);
        }
        if (init_lambda)
            std::memcpy(l0, lambda, static_cast<size_t>(m) * sizeof(double));
        return true;
    }

    bool eval_f(Ipopt::Index, const Ipopt::Number *xv, bool new_x, Ipopt::Number &f) override
    {
        return nlp_.f(nlp_.ud, xv, new_x, &f) != 0;
    }

    bool eval_grad_f(Ipopt::Index, const Ipopt::Number *xv, bool new_x,
                     Ipopt::Number *grad) override
    {
        return nlp_.grad_f(nlp_.ud, xv, new_x, grad) != 0;
    }

    bool eval_g(Ipopt::Index, const Ipopt::Number *xv, bool new_x, Ipopt::Index,
                Ipopt::Number *gv) override
    {
        return nlp_.g(nlp_.ud, xv, new_x, gv) != 0;
    }

    bool eval_jac_g(Ipopt::Index, const Ipopt::Number *xv, bool new_x, Ipopt::Index, Ipopt::Index,
                    Ipopt::Index *iRow, Ipopt::Index *jCol, Ipopt::Number *values) override
    {
        return nlp_.jac_g(nlp_.ud, xv, new_x, iRow, jCol, values) != 0;
    }

    bool eval_h(Ipopt::Index, const Ipopt::Number *xv, bool new_x, Ipopt::Number obj_factor,
                Ipopt::Index, const Ipopt::Number *lv, bool new_lambda, Ipopt::Index,
                Ipopt::Index *iRow, Ipopt::Index *jCol, Ipopt::Number *values) override
    {
        return nlp_.h(nlp_.ud, xv, new_x, obj_factor, lv, new_lambda, iRow, jCol, values) != 0;
    }

    bool intermediate_callback(Ipopt::AlgorithmMode, Ipopt::Index iter, Ipopt::Number,
                               Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number,
                               Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Index,
                               const Ipopt::IpoptData *,
                               Ipopt::IpoptCalculatedQuantities *) override
    {
        last_iter = iter;
        return nlp_.iteration(nlp_.ud, iter) != 0;
    }

    void finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number *xs,
                           const Ipopt::Number *zl, const Ipopt::Number *zu, Ipopt::Index m,
                           const Ipopt::Number *gs, const Ipopt::Number *ls,
                           Ipopt::Number obj_value, const Ipopt::IpoptData *,
                           Ipopt::IpoptCalculatedQuantities *) override
    {
        size_t bn = static_cast<size_t>(n) * sizeof(double),
               bm = static_cast<size_t>(m) * sizeof(double);
        std::memcpy(x, xs, bn);
        std::memcpy(z_L, zl, bn);
        std::memcpy(z_U, zu, bn);
        std::memcpy(g, gs, bm);
        std::memcpy(lambda, ls, bm);
        obj = obj_value;
    }

  private:
    ocp_reopt_nlp nlp_;
};

} // namespace

struct ocp_reopt {
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
    Ipopt::SmartPtr<ReoptTNLP> tnlp;
    bool have_structure = false;
};

extern "C" ocp_reopt *ocp_reopt_new(const ocp_reopt_nlp *nlp)
{
    ocp_reopt *r = new (std::nothrow) ocp_reopt;
    if (!r)
        return nullptr;
    try {
        r->app = IpoptApplicationFactory();
        r->tnlp = new ReoptTNLP(*nlp);
        // Quiet until the options say otherwise (print_level), as the C interface.
        r->app->Options()->SetIntegerValue("print_level", 0);
        // No options file: a stray ./ipopt.opt must not change a result.
        if (r->app->Initialize("") != Ipopt::Solve_Succeeded) {
            delete r;
            return nullptr;
        }
    } catch (...) {
        delete r;
        return nullptr;
    }
    return r;
}

extern "C" void ocp_reopt_free(ocp_reopt *r)
{
    ocp_mumps_enter();
    delete r;
    ocp_mumps_leave();
}

extern "C" void ocp_reopt_num_option(ocp_reopt *r, const char *key, double v)
{
    r->app->Options()->SetNumericValue(key, v);
}

extern "C" void ocp_reopt_int_option(ocp_reopt *r, const char *key, int v)
{
    r->app->Options()->SetIntegerValue(key, v);
}

extern "C" void ocp_reopt_str_option(ocp_reopt *r, const char *key, const char *v)
{
    r->app->Options()->SetStringValue(key, v);
}

extern "C" int ocp_reopt_solve(ocp_reopt *r, double *x, double *g, double *obj, double *lambda,
                               double *z_L, double *z_U)
{
    ReoptTNLP &t = *r->tnlp;
    t.x = x;
    t.g = g;
    t.lambda = lambda;
    t.z_L = z_L;
    t.z_U = z_U;
    t.obj = *obj;
    Ipopt::ApplicationReturnStatus st;
    t.last_iter = 0;
    ocp_mumps_enter();
    try {
        if (r->have_structure) {
            r->app->Options()->SetStringValue("warm_start_same_structure", "yes");
            st = r->app->ReOptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(r->tnlp)));
        } else {
            r->app->Options()->SetStringValue("warm_start_same_structure", "no");
            st = r->app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(r->tnlp)));
        }
    } catch (...) {
        st = Ipopt::Unrecoverable_Exception;
    }
    ocp_mumps_leave();
    // The structure exists once a solve has factored the KKT matrix (a start that already
    // is the solution stops before); one that ran into an error is set up again.
    r->have_structure = st > Ipopt::Not_Enough_Degrees_Of_Freedom && t.last_iter > 0;
    *obj = t.obj;
    return static_cast<int>(st);
}
