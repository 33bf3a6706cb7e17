/*
 * sim_nvec.c - optimised serial vector operations for CVODE (sim_impl.h).
 *
 * The Debian SUNDIALS 6.4 libraries are built without optimisation (-O0:
 * every element of N_VWSqrSumLocal_Serial goes through the stack), and
 * CVODE's vector operations on n = 110..160 states took a third of a run.
 * The serial vectors of a run get these -O2 versions of the hot operations
 * instead (same definitions as nvector_serial.c; every clone inherits the
 * table, N_VCopyOps).  The data layout stays NVECTOR_SERIAL's.
 */
#include "solve/sim_impl.h"

#include <math.h>
#include <nvector/nvector_serial.h>

/* the serial content directly (NV_DATA_S, NV_LENGTH_S): the accessor
 * functions are calls into the -O0 library */
#define VD(v) NV_DATA_S(v)
#define VN(v) ((size_t)NV_LENGTH_S(v))

/* z = a z + b y and z = a x + b y with the pointers declared unaliased, so
 * that the loops vectorise: CVODE mostly calls the in-place form (z = x,
 * cvPredict), where gcc's run-time alias check would fall back to the
 * scalar loop. */
static void axpby_inplace(size_t n, double a, double *restrict z, double b,
                          const double *restrict y)
{
  for (size_t i = 0; i < n; i++) z[i] = a * z[i] + b * y[i];
}

static void axpby(size_t n, double a, const double *restrict x, double b, const double *restrict y,
                  double *restrict z)
{
  for (size_t i = 0; i < n; i++) z[i] = a * x[i] + b * y[i];
}

static void fv_linearsum(sunrealtype a, N_Vector x, sunrealtype b, N_Vector y, N_Vector z)
{
  const double *xd = VD(x), *yd = VD(y);
  double *zd = VD(z);
  const size_t n = VN(x);
  if (zd == xd && zd == yd)
    for (size_t i = 0; i < n; i++) zd[i] = (a + b) * zd[i];
  else if (zd == xd) axpby_inplace(n, a, zd, b, yd);
  else if (zd == yd) axpby_inplace(n, b, zd, a, xd);
  else axpby(n, a, xd, b, yd, zd);
}

static void fv_const(sunrealtype c, N_Vector z)
{
  double *zd = VD(z);
  const size_t n = VN(z);
  for (size_t i = 0; i < n; i++) zd[i] = c;
}

static void fv_prod(N_Vector x, N_Vector y, N_Vector z)
{
  const double *xd = VD(x), *yd = VD(y);
  double *zd = VD(z);
  const size_t n = VN(x);
  for (size_t i = 0; i < n; i++) zd[i] = xd[i] * yd[i];
}

static void fv_div(N_Vector x, N_Vector y, N_Vector z)
{
  const double *xd = VD(x), *yd = VD(y);
  double *zd = VD(z);
  const size_t n = VN(x);
  for (size_t i = 0; i < n; i++) zd[i] = xd[i] / yd[i];
}

static void scale_to(size_t n, double c, const double *restrict x, double *restrict z)
{
  for (size_t i = 0; i < n; i++) z[i] = c * x[i];
}

static void fv_scale(sunrealtype c, N_Vector x, N_Vector z)
{
  const double *xd = VD(x);
  double *zd = VD(z);
  const size_t n = VN(x);
  if (zd == xd)
    for (size_t i = 0; i < n; i++) zd[i] *= c;
  else scale_to(n, c, xd, zd);
}

static void fv_abs(N_Vector x, N_Vector z)
{
  const double *xd = VD(x);
  double *zd = VD(z);
  const size_t n = VN(x);
  for (size_t i = 0; i < n; i++) zd[i] = fabs(xd[i]);
}

static void fv_inv(N_Vector x, N_Vector z)
{
  const double *xd = VD(x);
  double *zd = VD(z);
  const size_t n = VN(x);
  for (size_t i = 0; i < n; i++) zd[i] = 1.0 / xd[i];
}

static void fv_addconst(N_Vector x, sunrealtype b, N_Vector z)
{
  const double *xd = VD(x);
  double *zd = VD(z);
  const size_t n = VN(x);
  for (size_t i = 0; i < n; i++) zd[i] = xd[i] + b;
}

static sunrealtype fv_dotprod(N_Vector x, N_Vector y)
{
  const double *xd = VD(x), *yd = VD(y);
  const size_t n = VN(x);
  double s = 0.0;
  for (size_t i = 0; i < n; i++) s += xd[i] * yd[i];
  return s;
}

static sunrealtype fv_maxnorm(N_Vector x)
{
  const double *xd = VD(x);
  const size_t n = VN(x);
  double m = 0.0;
  for (size_t i = 0; i < n; i++) m = fmax(m, fabs(xd[i]));
  return m;
}

static sunrealtype fv_wsqrsum(N_Vector x, N_Vector w)
{
  const double *xd = VD(x), *wd = VD(w);
  const size_t n = VN(x);
  double s = 0.0;
  for (size_t i = 0; i < n; i++) {
    const double p = xd[i] * wd[i];
    s += p * p;
  }
  return s;
}

static sunrealtype fv_wrmsnorm(N_Vector x, N_Vector w)
{
  return sqrt(fv_wsqrsum(x, w) / (double)VN(x));
}

static sunrealtype fv_wsqrsummask(N_Vector x, N_Vector w, N_Vector id)
{
  const double *xd = VD(x), *wd = VD(w), *idd = VD(id);
  const size_t n = VN(x);
  double s = 0.0;
  for (size_t i = 0; i < n; i++)
    if (idd[i] > 0.0) {
      const double p = xd[i] * wd[i];
      s += p * p;
    }
  return s;
}

static sunrealtype fv_wrmsnormmask(N_Vector x, N_Vector w, N_Vector id)
{
  return sqrt(fv_wsqrsummask(x, w, id) / (double)VN(x));
}

static sunrealtype fv_min(N_Vector x)
{
  const double *xd = VD(x);
  const size_t n = VN(x);
  double m = xd[0];
  for (size_t i = 1; i < n; i++) m = fmin(m, xd[i]);
  return m;
}

static sunrealtype fv_wl2norm(N_Vector x, N_Vector w) { return sqrt(fv_wsqrsum(x, w)); }

static sunrealtype fv_l1norm(N_Vector x)
{
  const double *xd = VD(x);
  const size_t n = VN(x);
  double s = 0.0;
  for (size_t i = 0; i < n; i++) s += fabs(xd[i]);
  return s;
}

static void fv_compare(sunrealtype c, N_Vector x, N_Vector z)
{
  const double *xd = VD(x);
  double *zd = VD(z);
  const size_t n = VN(x);
  for (size_t i = 0; i < n; i++) zd[i] = fabs(xd[i]) >= c ? 1.0 : 0.0;
}

static sunbooleantype fv_invtest(N_Vector x, N_Vector z)
{
  const double *xd = VD(x);
  double *zd = VD(z);
  const size_t n = VN(x);
  sunbooleantype ok = SUNTRUE;
  for (size_t i = 0; i < n; i++) {
    if (xd[i] == 0.0) ok = SUNFALSE;
    else zd[i] = 1.0 / xd[i];
  }
  return ok;
}

/* z = sum_k c_k X_k (z may be X_0) */
static int fv_linearcombination(int nv, sunrealtype *c, N_Vector *X, N_Vector z)
{
  double *zd = VD(z);
  const size_t n = VN(z);
  if (nv == 1) {
    fv_scale(c[0], X[0], z);
    return 0;
  }
  const double *x0 = VD(X[0]), *x1 = VD(X[1]);
  if (zd == x1) axpby_inplace(n, c[1], zd, c[0], x0);
  else if (zd == x0) axpby_inplace(n, c[0], zd, c[1], x1);
  else axpby(n, c[0], x0, c[1], x1, zd);
  for (int k = 2; k < nv; k++) axpby_inplace(n, 1.0, zd, c[k], VD(X[k]));
  return 0;
}

/* Z_k = a_k x + Y_k (Z_k may be Y_k) */
static int fv_scaleaddmulti(int nv, sunrealtype *a, N_Vector x, N_Vector *Y, N_Vector *Z)
{
  const double *xd = VD(x);
  const size_t n = VN(x);
  for (int k = 0; k < nv; k++) {
    double *zd = VD(Z[k]);
    const double *yd = VD(Y[k]);
    if (zd == yd) axpby_inplace(n, 1.0, zd, a[k], xd);
    else axpby(n, a[k], xd, 1.0, yd, zd);
  }
  return 0;
}

#undef VD
#undef VN

void sim_nvec_fast_ops(N_Vector v)
{
  N_Vector_Ops o = v->ops;
  o->nvlinearsum = fv_linearsum;
  o->nvconst = fv_const;
  o->nvprod = fv_prod;
  o->nvdiv = fv_div;
  o->nvscale = fv_scale;
  o->nvabs = fv_abs;
  o->nvinv = fv_inv;
  o->nvaddconst = fv_addconst;
  o->nvdotprod = fv_dotprod;
  o->nvmaxnorm = fv_maxnorm;
  o->nvwrmsnorm = fv_wrmsnorm;
  o->nvwrmsnormmask = fv_wrmsnormmask;
  o->nvmin = fv_min;
  o->nvwl2norm = fv_wl2norm;
  o->nvl1norm = fv_l1norm;
  o->nvcompare = fv_compare;
  o->nvinvtest = fv_invtest;
  o->nvlinearcombination = fv_linearcombination;
  o->nvscaleaddmulti = fv_scaleaddmulti;
  o->nvdotprodlocal = fv_dotprod;
  o->nvmaxnormlocal = fv_maxnorm;
  o->nvminlocal = fv_min;
  o->nvl1normlocal = fv_l1norm;
  o->nvinvtestlocal = fv_invtest;
  o->nvwsqrsumlocal = fv_wsqrsum;
  o->nvwsqrsummasklocal = fv_wsqrsummask;
}
