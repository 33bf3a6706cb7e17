/*
 * gp.h - a small Gaussian-process (Kriging) surrogate with a noise term and
 * the expected improvement, for the search stage of the staged outer loop
 * (optim/stage.h).  No maintained C Gaussian-process library is packaged for
 * Debian (docs/optimiser.md: apt-cache search finds octave-stk and
 * r-cran-tgp only), so this is written on LAPACK (dpotrf / dpotrs).
 *
 * Model (Rasmussen & Williams, "Gaussian Processes for Machine Learning",
 * 2006, chapters 2 and 5).  Inputs x in the unit cube [0, 1]^d, outputs y
 * (dB) standardised to zero mean and unit variance (m_y, s_y).  Kernel:
 * Matern 5/2 with one length scale per input (ARD),
 *   k(x, x') = sf2 (1 + sqrt5 r + 5 r^2 / 3) exp(-sqrt5 r),
 *   r^2 = sum_j ((x_j - x'_j) / l_j)^2,
 * chosen over the squared exponential because the level is jagged in the
 * design (resonances): Matern 5/2 is only twice differentiable.  Noise
 * (nugget): K_y = K + sn2 I, sn2 >= (noise_floor / s_y)^2 so the scatter of
 * the simulated level (docs/validation.md section 1.2) is never fitted as
 * signal.  Hyper-parameters theta = (log l_1..l_d, log sf2, log sn2) maximise
 * the log marginal likelihood
 *   log p(y | theta) = -1/2 y^T K_y^-1 y - sum log L_ii - n/2 log 2 pi
 * (L the Cholesky factor of K_y) with NLopt LN_BOBYQA from a fixed start
 * and a second start (deterministic: the same data give the same model).
 * Bounds: l_j in [0.03, 4] (unit coordinates), sf2 in [0.05, 20],
 * sn2 in [floor, 1].
 *
 * Prediction at x: mean mu = m_y + s_y k*^T K_y^-1 y, latent variance
 * s2 = s_y^2 (sf2 - v^T v), v = L^-1 k*.  Expected improvement of the latent
 * function below the incumbent f_min (in dB),
 *   EI = (f_min - mu) Phi(z) + s phi(z),  z = (f_min - mu) / s,
 * (Jones, Schonlau & Welch 1998, eq. 15); with noise the incumbent is the
 * smallest posterior mean at the data (the "plug-in" choice, Picheny et al.
 * 2013), not the smallest noisy observation.
 */
#ifndef GS_GP_H
#define GS_GP_H

#include "base/err.h"

#define GP_MAX_DIM 8

typedef struct gp_model gp_model;

/* Fit to n points x[i * dim + j] (unit cube), y[i] (dB).  noise_floor (dB,
 * >= 0) is the smallest noise standard deviation allowed.  Needs n >= 2 and
 * 1 <= dim <= GP_MAX_DIM.  GS_EINPUT for bad input, GS_ENOMEM, GS_ESOLVER
 * when K_y is not positive definite even with the largest nugget. */
gs_status gp_fit(int n, int dim, const double *x, const double *y, double noise_floor,
                 gp_model **out, gs_error *err);
void gp_destroy(gp_model *g);

/* Posterior mean (dB) and latent standard deviation (dB) at x[0..dim-1]. */
void gp_predict(const gp_model *g, const double *x, double *mean, double *sd);

/* Expected improvement (dB) below f_min at x. */
double gp_ei(const gp_model *g, const double *x, double f_min);

/* Fitted hyper-parameters: length scales l[0..dim-1] (unit coordinates),
 * signal and noise standard deviations (dB). */
void gp_hyper(const gp_model *g, double *l, double *signal_sd, double *noise_sd);

/* Standard normal pdf and cdf. */
double gp_norm_pdf(double z);
double gp_norm_cdf(double z);

#endif
