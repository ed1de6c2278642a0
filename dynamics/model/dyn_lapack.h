/* The LAPACK routines the dynamics call (Fortran names, column-major, every argument by
 * pointer): one declaration each, for the model's and the stability's solvers alike. */
#ifndef DYN_LAPACK_H
#define DYN_LAPACK_H

/* Generalised symmetric-definite eigenproblem A z = w B z. */
void dsygv_(const int *itype, const char *jobz, const char *uplo, const int *n, double *a,
            const int *lda, double *b, const int *ldb, double *w, double *work, const int *lwork,
            int *info);

/* Eigenvalues and eigenvectors of a symmetric tridiagonal matrix. */
void dstev_(const char *jobz, const int *n, double *d, double *e, double *z, const int *ldz,
            double *work, int *info);

/* Eigenvalues (and eigenvectors) of a general matrix. */
void dgeev_(const char *jobvl, const char *jobvr, const int *n, double *a, const int *lda,
            double *wr, double *wi, double *vl, const int *ldvl, double *vr, const int *ldvr,
            double *work, const int *lwork, int *info);

/* Solution of A X = B by LU with partial pivoting. */
void dgesv_(const int *n, const int *nrhs, double *a, const int *lda, int *ipiv, double *b,
            const int *ldb, int *info);

#endif
