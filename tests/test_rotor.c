/* test_rotor.c - the rigid rotor on the GES bearing (src/physics/rotor.h,
 * src/solve/rotor_chain.h) against closed forms: springs in series, the
 * symmetric rotor's bounce and conical frequencies and critical speeds, an
 * asymmetric rotor against the 2 x 2 generalised eigenproblem solved here,
 * the bearing stiffness against the sum of the roller contact stiffnesses,
 * the critical-speed constraint refusing a design, the optional section
 * leaving configs and hashes alone, and the ROSS TOML read back by Python's
 * tomllib. */
#include "helpers.h"
#include "base/units.h"
#include "io/config.h"
#include "io/sim_hash.h"
#include "optim/constraints.h"
#include "physics/contact.h"
#include "physics/rotor.h"
#include "solve/qs.h"
#include "solve/rotor_chain.h"

#include <complex.h>
#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* A rotor on two undamped supports k1 at a1 and k2 at a2 (the GES side
 * as a plain spring: k_b infinite, c_g 0). */
static rotor_model plain(double m, double Id, double Ip, double k1, double a1, double k2,
                         double a2)
{
  rotor_model r = {0};
  r.mass = m;
  r.I_d = Id;
  r.I_p = Ip;
  r.a[0] = a1;
  r.a[1] = a2;
  r.k_b = INFINITY;
  r.k_g = k1;
  r.k_o = k2;
  return r;
}

Test(rotor, supports_in_series)
{
  rotor_model r = {0};
  r.k_b = 3.7235e8;
  r.k_g = 1.8137e7;
  double k, c;
  rotor_ges_support(&r, 1234.5, &k, &c);
  const double ks = 1.0 / (1.0 / r.k_b + 1.0 / r.k_g);
  cr_assert_lt(helpers_relerr(k, ks), 1e-14);
  cr_assert_eq(c, 0.0);
  cr_assert_lt(helpers_relerr(rotor_series(r.k_b, r.k_g), ks), 1e-14);
  /* with the GES damped: the complex compliances add */
  r.c_g = 4.58e2;
  const double w = 1234.5;
  rotor_ges_support(&r, w, &k, &c);
  const double complex Z = 1.0 / (1.0 / r.k_b + 1.0 / CMPLX(r.k_g, w * r.c_g));
  cr_assert_lt(helpers_relerr(k, creal(Z)), 1e-13);
  cr_assert_lt(helpers_relerr(c, cimag(Z) / w), 1e-12);
}

Test(rotor, symmetric_bounce_and_conical)
{
  const double m = 12.7, Id = 0.83, Ip = 0.21, k = 3.3e7, a = 0.27;
  rotor_model r = plain(m, Id, Ip, k, a, k, -a);
  gs_error e;
  rotor_whirl w;
  cr_assert_eq(rotor_whirl_at(&r, 0.0, &w, &e), GS_OK, "%s", e.msg);
  const double bounce = sqrt(2.0 * k / m), conical0 = sqrt(2.0 * k * a * a / Id);
  cr_assert_eq(w.nforward, 2);
  cr_assert_eq(w.nbackward, 2);
  const double lo = fmin(bounce, conical0), hi = fmax(bounce, conical0);
  cr_assert_lt(helpers_relerr(w.forward[0], lo), 1e-10);
  cr_assert_lt(helpers_relerr(w.forward[1], hi), 1e-10);
  cr_assert_lt(helpers_relerr(w.backward[0], lo), 1e-10);
  cr_assert_lt(helpers_relerr(w.backward[1], hi), 1e-10);

  rotor_criticals c;
  cr_assert_eq(rotor_critical_speeds(&r, 1000.0, &c, &e), GS_OK, "%s", e.msg);
  const double fwd_con = sqrt(2.0 * k * a * a / (Id - Ip));
  const double bwd_con = sqrt(2.0 * k * a * a / (Id + Ip));
  cr_assert_eq(c.nforward, 2);
  cr_assert_lt(helpers_relerr(c.forward[0], fmin(bounce, fwd_con)), 1e-8);
  cr_assert_lt(helpers_relerr(c.forward[1], fmax(bounce, fwd_con)), 1e-8);
  cr_assert_eq(c.nbackward, 2);
  cr_assert_lt(helpers_relerr(c.backward[0], fmin(bounce, bwd_con)), 1e-8);
  cr_assert_lt(helpers_relerr(c.backward[1], fmax(bounce, bwd_con)), 1e-8);
  /* the separation margin of API 684: |N_c - N| / N, the nearer one */
  const double N = 0.93 * c.forward[0];
  cr_assert_lt(helpers_relerr(rotor_margin(&c, N), (c.forward[0] - N) / N), 1e-12);
}

Test(rotor, no_forward_conical_when_Ip_reaches_Id)
{
  const double m = 12.7, Id = 0.83, k = 3.3e7, a = 0.27;
  const double Ips[2] = {0.83, 1.07}; /* I_p = I_d and a disc-like I_p > I_d */
  for (int i = 0; i < 2; i++) {
    rotor_model r = plain(m, Id, Ips[i], k, a, k, -a);
    gs_error e;
    rotor_criticals c;
    cr_assert_eq(rotor_critical_speeds(&r, 1000.0, &c, &e), GS_OK, "%s", e.msg);
    cr_assert_eq(c.nforward, 1, "I_p = %g: %d forward critical speeds", Ips[i], c.nforward);
    cr_assert_lt(helpers_relerr(c.forward[0], sqrt(2.0 * k / m)), 1e-8);
    cr_assert_eq(c.nbackward, 2); /* the backward conical still crosses 1x */
  }
}

/* Roots W^2 of det(K - W^2 diag(d1, d2)) = 0, ascending, positive only. */
static int gen2x2(const double K[2][2], double d1, double d2, double *out)
{
  const double qa = d1 * d2, qb = -(K[0][0] * d2 + K[1][1] * d1);
  const double qc = K[0][0] * K[1][1] - K[0][1] * K[1][0];
  const double sq = sqrt(qb * qb - 4.0 * qa * qc);
  double l[2] = {(-qb - sq) / (2.0 * qa), (-qb + sq) / (2.0 * qa)};
  if (l[0] > l[1]) {
    double t = l[0];
    l[0] = l[1];
    l[1] = t;
  }
  int n = 0;
  for (int i = 0; i < 2; i++)
    if (l[i] > 0.0) out[n++] = sqrt(l[i]);
  return n;
}

Test(rotor, asymmetric_against_generalised_eigenproblem)
{
  const double m = 21.3, Id = 0.97, Ip = 0.26, k1 = 4.1e7, a1 = 0.31, k2 = 2.3e7, a2 = -0.17;
  rotor_model r = plain(m, Id, Ip, k1, a1, k2, a2);
  /* synchronous whirl r = v e^{i W t} in (x + iy, tilt): the undamped
   * forward critical speeds solve K v = W^2 diag(m, I_d - I_p) v, the
   * backward ones K v = W^2 diag(m, I_d + I_p) v */
  const double K[2][2] = {{k1 + k2, k1 * a1 + k2 * a2}, {k1 * a1 + k2 * a2, k1 * a1 * a1 + k2 * a2 * a2}};
  double fw[2], bw[2];
  cr_assert_eq(gen2x2(K, m, Id - Ip, fw), 2);
  cr_assert_eq(gen2x2(K, m, Id + Ip, bw), 2);
  gs_error e;
  rotor_criticals c;
  cr_assert_eq(rotor_critical_speeds(&r, 500.0, &c, &e), GS_OK, "%s", e.msg);
  cr_assert_eq(c.nforward, 2);
  cr_assert_eq(c.nbackward, 2);
  for (int i = 0; i < 2; i++) {
    cr_assert_lt(helpers_relerr(c.forward[i], fw[i]), 1e-8, "forward %d: %.10g vs %.10g", i,
                 c.forward[i], fw[i]);
    cr_assert_lt(helpers_relerr(c.backward[i], bw[i]), 1e-8, "backward %d", i);
  }
  /* the coupled modes are neither bounce nor conical */
  cr_assert_gt(helpers_relerr(c.forward[0], sqrt((k1 + k2) / m)), 1e-2);
}

/* The approach delta of a roller contact carrying Q (bisection on the
 * monotone contact law) and its stiffness dQ/d delta there. */
static double contact_k(const contact_line *L, double Q)
{
  if (Q <= 0.0) return 0.0;
  double lo = -1e-6, hi = 1e-4;
  for (int i = 0; i < 200; i++) {
    double mid = 0.5 * (lo + hi);
    if (contact_line_load(L, mid, NULL, NULL) < Q) lo = mid;
    else hi = mid;
  }
  double k;
  contact_line_load(L, 0.5 * (lo + hi), &k, NULL);
  return k;
}

Test(rotor, bearing_stiffness_is_the_sum_of_the_roller_contacts)
{
  gs_params p;
  cfg_defaults(&p);
  const double load = 1137.0, speed = 11500.0 * GS_RPM;
  double kfd;
  gs_error e;
  cr_assert_eq(qs_bearing_stiffness(&p, load, speed, &kfd, &e), GS_OK, "%s", e.msg);
  /* the second algorithm: K = sum_j k_j cos^2 theta_j with each roller's
   * inner and outer contact in series (the roller floats radially between
   * them), from the contact loads of the same equilibrium */
  gs_params q = p;
  q.model.support = SUPPORT_RIGID;
  q.operating.radial_load = load;
  q.operating.speed = speed;
  qs_result r;
  cr_assert_eq(qs_solve(&q, &r, &e), GS_OK, "%s", e.msg);
  contact_line L;
  contact_line_init(&L, &p.bearing, p.model.slices,
                    contact_eprime(p.bearing.E, p.bearing.nu, p.bearing.E, p.bearing.nu));
  double ksum = 0.0;
  for (int j = 0; j < p.bearing.roller_count; j++) {
    const double ki = contact_k(&L, r.q_inner[j]), ko = contact_k(&L, r.q_outer[j]);
    if (ki <= 0.0 || ko <= 0.0) continue;
    const double c = cos(r.roller_theta[j] - p.operating.load_angle);
    ksum += ki * ko / (ki + ko) * c * c;
  }
  cr_assert_lt(helpers_relerr(kfd, ksum), 1e-3, "finite difference %.6e, contact sum %.6e", kfd,
               ksum);
}

/* The rotor of configs/rotor.yaml (a design that passes every other
 * constraint), one envelope point placed `sep` above the rotor's first
 * forward critical speed. */
static void near_critical(gs_params *p, double sep, double req)
{
  gs_error e;
  cr_assert_eq(cfg_load("configs/rotor.yaml", NULL, 0, p, &e), GS_OK, "%s", e.msg);
  /* the seed's beams, under which the design meets its stress limit (the
   * critical speed is the only constraint these tests move) */
  p->ges.coupling = GES_COUPLING_SEED;
  double k_ges, c_ges;
  cr_assert_eq(rotor_chain_ges(p, &k_ges, &c_ges, &e), GS_OK, "%s", e.msg);
  rotor_chain_point pt;
  cr_assert_eq(rotor_chain_point_eval(p, k_ges, c_ges, 1000.0, 10000.0 * GS_RPM, &pt, &e),
               GS_OK, "%s", e.msg);
  cr_assert_geq(pt.crit.nforward, 1);
  p->envelope.count = 1;
  p->envelope.point[0].radial_load = 1000.0;
  p->envelope.point[0].speed = pt.crit.forward[0] * (1.0 + sep);
  p->envelope.point[0].weight = 1.0;
  p->design.critical_speed_margin = req;
}

Test(rotor, constraint_refuses_a_critical_speed_inside_the_margin)
{
  gs_params p;
  gs_error e;
  con_values c;
  /* 6 % above the critical speed, 10 % required: refused */
  near_critical(&p, 0.06, 0.10);
  cr_assert_eq(con_evaluate(&p, 1000.0, opt_static_ges, NULL, &c, &e), GS_OK, "%s", e.msg);
  cr_assert(c.set[CON_CRITICAL]);
  cr_assert_not(c.feasible);
  /* its g from the critical speeds at that point: 1 - s / s_req */
  double k_ges, c_ges;
  cr_assert_eq(rotor_chain_ges(&p, &k_ges, &c_ges, &e), GS_OK);
  rotor_chain_point pt;
  cr_assert_eq(rotor_chain_point_eval(&p, k_ges, c_ges, 1000.0, p.envelope.point[0].speed, &pt, &e),
               GS_OK);
  double s = INFINITY;
  for (int i = 0; i < pt.crit.nforward; i++)
    s = fmin(s, fabs(pt.crit.forward[i] - pt.speed) / pt.speed);
  cr_assert_gt(c.g[CON_CRITICAL], 0.0);
  cr_assert_lt(helpers_relerr(c.g[CON_CRITICAL], 1.0 - s / 0.10), 1e-9);
  cr_assert_lt(helpers_relerr(c.critical_margin, s), 1e-12);
  /* the same design with 3 % required passes */
  p.design.critical_speed_margin = 0.03;
  cr_assert_eq(con_evaluate(&p, 1000.0, opt_static_ges, NULL, &c, &e), GS_OK, "%s", e.msg);
  cr_assert(c.set[CON_CRITICAL]);
  cr_assert_lt(c.g[CON_CRITICAL], 0.0);
  cr_assert(c.feasible);
  /* margin 0: the constraint is off */
  p.design.critical_speed_margin = 0.0;
  cr_assert_eq(con_evaluate(&p, 1000.0, opt_static_ges, NULL, &c, &e), GS_OK, "%s", e.msg);
  cr_assert_not(c.set[CON_CRITICAL]);
}

Test(rotor, absent_section_changes_nothing)
{
  gs_params a, b;
  gs_error e;
  cfg_defaults(&a);
  cr_assert_eq(cfg_load("configs/rotor.yaml", NULL, 0, &b, &e), GS_OK, "%s", e.msg);
  cr_assert_gt(b.rotor.mass, 0.0);
  /* the rotor and its margin are no part of any simulation hash */
  cr_assert_eq(cfg_model_hash(&a), cfg_model_hash(&b));
  cr_assert_eq(cfg_sim_hash(&a), cfg_sim_hash(&b));
  json_t *ja = cfg_to_json(&a), *jb = cfg_to_json(&b);
  cr_assert_null(json_object_get(ja, "rotor"));
  cr_assert_null(json_object_get(json_object_get(ja, "design"), "critical_speed_margin_pct"));
  cr_assert_not_null(json_object_get(jb, "rotor"));
  cr_assert_float_eq(json_real_value(json_object_get(json_object_get(jb, "rotor"), "mass_kg")), 30.0,
                     1e-12);
  json_decref(ja);
  json_decref(jb);
}

Test(rotor, config_errors_name_the_keys)
{
  gs_params p;
  gs_error e;
  const char *no_mass = "rotor:\n  transverse_inertia_kg_m2: 1.2\n";
  cr_assert_eq(cfg_load_buffer("t.yaml", no_mass, strlen(no_mass), NULL, 0, &p, &e), GS_EINPUT);
  cr_assert_not_null(strstr(e.msg, "rotor.mass_kg"), "%s", e.msg);
  const char *no_rotor = "design:\n  critical_speed_margin_pct: 15\n";
  cr_assert_eq(cfg_load_buffer("t.yaml", no_rotor, strlen(no_rotor), NULL, 0, &p, &e), GS_EINPUT);
  cr_assert_not_null(strstr(e.msg, "design.critical_speed_margin_pct"), "%s", e.msg);
  const char *same = "rotor:\n  mass_kg: 3\n  transverse_inertia_kg_m2: 0.1\n"
                     "  ges_position_m: 0.1\n  other_position_m: 0.1\n"
                     "  other_stiffness_N_per_m: 1e7\n";
  cr_assert_eq(cfg_load_buffer("t.yaml", same, strlen(same), NULL, 0, &p, &e), GS_EINPUT);
  cr_assert_not_null(strstr(e.msg, "distinct"), "%s", e.msg);
  const char *typo = "rotor:\n  mass_kgs: 3\n";
  cr_assert_eq(cfg_load_buffer("t.yaml", typo, strlen(typo), NULL, 0, &p, &e), GS_EINPUT);
  cr_assert_not_null(strstr(e.msg, "t.yaml:2:3"), "%s", e.msg);
  cr_assert_not_null(strstr(e.msg, "rotor.mass_kg"), "%s", e.msg);
}

/* Issue 37: ROSS's n is the shaft node, which only the user's rotor model
 * knows: --ross without rotor.ges_node is refused before any work (exit
 * 2, naming the key), and writes no file. */
Test(rotor, ross_needs_the_node)
{
  char dir[] = "/tmp/gesopt_rotor_XXXXXX";
  cr_assert_not_null(mkdtemp(dir));
  char toml[256];
  snprintf(toml, sizeof toml, "%s/ges.toml", dir);
  const char *args[] = {"stiffness", "configs/rotor.yaml", "--set", "rotor.ges_node=-1", "--ross",
                        toml, NULL};
  int to;
  cr_assert_eq(helpers_wait(helpers_spawn(dir, args), 60.0, &to), 2);
  char ep[300];
  snprintf(ep, sizeof ep, "%s/stderr", dir);
  char *err = helpers_slurp(ep, NULL);
  cr_expect(err && strstr(err, "rotor.ges_node"), "%s", err ? err : "(none)");
  free(err);
  cr_expect_neq(access(toml, F_OK), 0, "a file was written");
  char rm[300];
  snprintf(rm, sizeof rm, "rm -rf %s", dir);
  cr_expect_eq(system(rm), 0);
}

Test(rotor, ross_toml_reads_back)
{
  char dir[] = "/tmp/gesopt_rotor_XXXXXX";
  cr_assert_not_null(mkdtemp(dir));
  char toml[256], json[256];
  snprintf(toml, sizeof toml, "%s/ges.toml", dir);
  const char *args[] = {"stiffness", "configs/rotor.yaml", "--json", "--ross", toml, NULL};
  int to;
  cr_assert_eq(helpers_wait(helpers_spawn(dir, args), 60.0, &to), 0);
  snprintf(json, sizeof json, "%s/stdout", dir);
  /* Python's tomllib reads the file; the frequencies run from 0 to above
   * 1.2 x the highest forward critical speed of the JSON (issue 37: the
   * range a Campbell or unbalance analysis in ROSS crosses), with the
   * envelope speeds among them; n is rotor.ges_node (2 in
   * configs/rotor.yaml); kxx, cxx are the series support at each
   * frequency, recomputed here from the JSON's chain at the operating
   * load (1000 N: the envelope points of that load) */
  char cmd[3072];
  snprintf(cmd, sizeof cmd,
           "python3 -c \"\n"
           "import tomllib, json, math\n"
           "d = tomllib.load(open('%s', 'rb'))\n"
           "b = d['BearingElement_GES']\n"
           "assert set(b) == {'n','kxx','kyy','kxy','kyx','cxx','cyy','cxy','cyx','frequency','tag'}, b.keys()\n"
           "assert b['tag'] == 'GES' and b['n'] == 2, b['n']\n"
           "r = json.load(open('%s'))['rotor']\n"
           "f = b['frequency']\n"
           "assert f[0] == 0 and all(f[i] < f[i + 1] for i in range(len(f) - 1))\n"
           "wc = max(max(p['critical_speeds_rpm']) for p in r['envelope'] + [r]) * math.pi / 30\n"
           "assert f[-1] > 1.2 * wc, (f[-1], wc)\n"
           "pts = [p for p in r['envelope'] if p['radial_load_N'] == 1000]\n"
           "w = [p['speed_rpm'] * math.pi / 30 for p in pts]\n"
           "assert len(w) == 3\n"
           "kg, cg = r['ges_stiffness_N_per_m'], r['ges_damping_N_s_per_m']\n"
           "for i, p in enumerate(pts):\n"
           "    j = min(range(len(f)), key=lambda j: abs(f[j] - w[i]))\n"
           "    assert abs(f[j] - w[i]) <= 1e-9 * w[i]\n"
           "    z = 1 / (1 / p['bearing_stiffness_N_per_m'] + 1 / complex(kg, w[i] * cg))\n"
           "    assert abs(b['kxx'][j] - z.real) <= 1e-8 * z.real, (b['kxx'][j], z.real)\n"
           "    assert abs(b['cxx'][j] - z.imag / w[i]) <= 1e-6 * z.imag / w[i]\n"
           "for j in range(len(f)):\n"
           "    assert b['kyy'][j] == b['kxx'][j] and b['cyy'][j] == b['cxx'][j]\n"
           "    assert b['kxy'][j] == 0 and b['kyx'][j] == 0 and b['cxy'][j] == 0 and b['cyx'][j] == 0\n"
           "\"",
           toml, json);
  cr_assert_eq(system(cmd), 0);
  char rm[300];
  snprintf(rm, sizeof rm, "rm -rf %s", dir);
  cr_expect_eq(system(rm), 0);
}
