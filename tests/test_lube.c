/*
 * test_lube.c - traction curve, slide-to-roll ratio, Dowson-Higginson film,
 * Hertz line contact and mixture (src/physics/lube.h) against hand calculations.
 */
#include "helpers.h"
#include <criterion/criterion.h>
#include <math.h>
#include <string.h>

#include "physics/lube.h"

static lube_params oil(void)
{
  lube_params l;
  memset(&l, 0, sizeof l);
  l.viscosity = 0.005;
  l.pressure_viscosity = 1.2e-8;
  l.density = 950.0;
  l.air_density = 1.177;
  l.oil_fraction = 0.0137;
  l.traction_A = -0.04;
  l.traction_B = 2.5;
  l.traction_C = 25.0;
  l.traction_D = 0.04;
  l.min_entrainment = 0.1;
  l.drag_coefficient = 1.0;
  return l;
}


Test(lube_traction, zero_odd_and_peak)
{
  lube_params l = oil();
  cr_assert(lube_traction(&l, 0.0) == 0.0);
  /* continuous at 0: mu(0+) = A + D = 0 */
  cr_assert(fabs(lube_traction(&l, 1e-12)) < 1e-11);
  const double s[4] = {0.0037, 0.0561, 0.213, 0.87};
  for (int i = 0; i < 4; ++i)
    cr_assert(lube_traction(&l, -s[i]) == -lube_traction(&l, s[i]));
  /* by hand, s = 0.213: (-0.04 + 0.5325) e^-5.325 + 0.04
   * = 0.4925 * 0.00486835 + 0.04 = 0.0423977 */
  cr_assert(helpers_relerr(lube_traction(&l, 0.213), 0.0423977) < 1e-5);
  /* peak: d/ds = 0 at s* = (B - C A)/(B C) = 3.5/62.5 = 0.056,
   * mu* = 0.1 e^-1.4 + 0.04 = 0.0646597 */
  double best = 0.0, sbest = 0.0;
  for (int i = 1; i <= 20000; ++i) {
    const double si = 1e-5 * (double)i;
    const double m = lube_traction(&l, si);
    if (m > best) {
      best = m;
      sbest = si;
    }
  }
  cr_assert(fabs(sbest - 0.056) < 2e-5, "peak at %g", sbest);
  cr_assert(helpers_relerr(best, 0.0646597) < 1e-6, "peak %g", best);
  cr_assert(fabs(lube_traction_slope(&l, 0.056)) < 1e-14);
  /* large s: tends to D */
  cr_assert(fabs(lube_traction(&l, 3.7) - 0.04) < 1e-30 + 1e-12);
}

Test(lube_traction, slope_vs_finite_difference)
{
  lube_params l = oil();
  /* slope at 0: B - C A = 3.5 */
  cr_assert(helpers_relerr(lube_traction_slope(&l, 0.0), 3.5) < 1e-14);
  const double s[5] = {-0.317, -0.0213, 0.0041, 0.0779, 0.463};
  for (int i = 0; i < 5; ++i) {
    const double h = 1e-7;
    const double fd =
        (lube_traction(&l, s[i] + h) - lube_traction(&l, s[i] - h)) / (2 * h);
    cr_assert(fabs(lube_traction_slope(&l, s[i]) - fd) <
                  1e-6 * fabs(fd) + 1e-9,
              "s %g slope %g fd %g", s[i], lube_traction_slope(&l, s[i]), fd);
  }
}

Test(lube_slide_roll, smooth_max)
{
  /* |ubar| >> umin: s = du/ubar to within umin^2/(2 ubar^2) */
  const double s = lube_slide_roll(0.173, 15.3, 0.1);
  cr_assert(helpers_relerr(s, 0.173 / 15.3) < 2.2e-5);
  cr_assert(helpers_relerr(s, 0.173 / 15.3) > 2.0e-5);   /* it is the smooth form */
  /* ubar = 0: du / umin */
  cr_assert(helpers_relerr(lube_slide_roll(-0.037, 0.0, 0.1), -0.37) < 1e-14);
  /* sign follows du only */
  cr_assert(lube_slide_roll(0.2, -7.1, 0.1) > 0.0);
}

Test(lube_film, dowson_higginson_by_hand)
{
  lube_params l = oil();
  /* eta0 0.005 Pa s, alpha 1.2e-8 1/Pa, ubar 15.3 m/s, Rx 3.5 mm,
   * E' 226.4 GPa, wl = 200 N / 7.6 mm = 26315.79 N/m:
   *   U = 0.005*15.3/(226.4e9*3.5e-3) = 0.0765/7.924e8 = 9.654215e-11
   *   G = 1.2e-8 * 226.4e9 = 2716.8
   *   W = 26315.79/7.924e8 = 3.321023e-5
   *   U^0.7 = exp(0.7 * ln 9.654215e-11) = exp(0.7 * -23.06104) = 9.75668e-8
   *   G^0.54 = exp(0.54 * 7.907210) = 71.5140
   *   W^-0.13 = exp(-0.13 * -10.312652) = 3.821507
   *   H = 2.65 U^0.7 G^0.54 W^-0.13 = 7.06600e-5,  h = H Rx = 0.24731 um */
  const double h = lube_film_dh(&l, 15.3, 3.5e-3, 226.4e9, 200.0 / 7.6e-3);
  cr_assert(helpers_relerr(h, 2.473099e-7) < 1e-6, "h %g", h);
  /* same from the dimensional form 2.65 a^.54 (eta u)^.7 Rx^.43 E'^-.03
   * wl^-.13 (checks the exponents add up) */
  const double hd = 2.65 * pow(1.2e-8, 0.54) * pow(0.005 * 15.3, 0.7) *
                    pow(3.5e-3, 0.43) * pow(226.4e9, -0.03) *
                    pow(200.0 / 7.6e-3, -0.13);
  cr_assert(helpers_relerr(h, hd) < 1e-12);
  /* sign of ubar does not matter; no film without entrainment or load */
  cr_assert(helpers_relerr(lube_film_dh(&l, -15.3, 3.5e-3, 226.4e9, 26315.79), h) <
            1e-6);
  cr_assert(lube_film_dh(&l, 0.0, 3.5e-3, 226.4e9, 26315.79) == 0.0);
  cr_assert(lube_film_dh(&l, 15.3, 3.5e-3, 226.4e9, 0.0) == 0.0);
  /* scaling: h ~ ubar^0.7 */
  const double h2 = lube_film_dh(&l, 2.0 * 15.3, 3.5e-3, 226.4e9, 26315.79);
  cr_assert(helpers_relerr(h2 / h, pow(2.0, 0.7)) < 1e-6);
}

Test(lube_hertz, by_hand_and_force_balance)
{
  /* wl = 26315.79 N/m, Rx 3.5 mm, E' 226.4 GPa:
   *   b = sqrt(8*26315.79*3.5e-3/(pi*226.4e9)) = sqrt(736.842/7.11257e11)
   *     = sqrt(1.035972e-9) = 3.21865e-5 m
   *   p_max = 2*26315.79/(pi*3.21865e-5) = 5.20502e8 Pa */
  double b, p;
  lube_hertz_line(200.0 / 7.6e-3, 3.5e-3, 226.4e9, &b, &p);
  cr_assert(helpers_relerr(b, 3.21865e-5) < 1e-5, "b %g", b);
  cr_assert(helpers_relerr(p, 5.20502e8) < 1e-5, "p %g", p);
  /* force balance: integral of p_max sqrt(1 - (x/b)^2) over [-b, b]
   * (midpoint rule on x = b sin t, dx = b cos t dt) equals wl */
  double sum = 0.0;
  const int n = 4000;
  for (int i = 0; i < n; ++i) {
    const double t = -0.5 * M_PI + M_PI * ((double)i + 0.5) / n;
    sum += p * cos(t) * b * cos(t) * (M_PI / n);
  }
  cr_assert(helpers_relerr(sum, 200.0 / 7.6e-3) < 1e-9, "integral %g", sum);
  lube_hertz_line(-3.0, 3.5e-3, 226.4e9, &b, &p);
  cr_assert(b == 0.0 && p == 0.0);
}

Test(lube_mixture, density_and_viscosity)
{
  lube_params l = oil();
  /* 0.0137*950 + 0.9863*1.177 = 13.015 + 1.1608751 = 14.1758751 */
  cr_assert(helpers_relerr(lube_mixture_density(&l), 14.1758751) < 1e-9);
  /* 0.0137*0.005 + 0.9863*1.8e-5 = 6.85e-5 + 1.77534e-5 = 8.62534e-5 */
  cr_assert(helpers_relerr(lube_mixture_viscosity(&l), 8.62534e-5) < 1e-9);
}
