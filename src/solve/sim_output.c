/*
 * sim_output.c - a run's result as JSON (sim_result_json, sim.h) and its
 * output files (sim_output_write, sim_impl.h): the measurement window's
 * time series, spectrum, azimuthal roller loads and cage orbit as CSV, and
 * summary.json.  Units in the column names; every file is written
 * atomically through io/fileio.h (a reader sees the old file or the whole
 * new one; the folder is fsynced after the rename).
 */
#include "solve/sim_impl.h"

#include "base/units.h"
#include "io/fileio.h"

#include <errno.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

/* One output file being written: the atomic writer, its stream, its path. */
typedef struct out_file {
  fileio_atomic *a;
  FILE *f;
  char path[4096];
} out_file;

static gs_status out_open(out_file *o, const char *dir, const char *name, gs_error *err)
{
  int n = snprintf(o->path, sizeof o->path, "%s/%s", dir, name);
  if (n < 0 || (size_t)n >= sizeof o->path)
    return GS_FAIL(err, GS_EIO, "simulate: output path too long: %s", dir);
  o->a = fileio_open(o->path, err);
  if (!o->a) return err ? err->code : GS_EIO;
  o->f = fileio_file(o->a);
  return GS_OK;
}

/* flush, fsync, close, rename, fsync the folder (fileio_commit). */
static gs_status out_commit(out_file *o, gs_error *err)
{
  gs_status st = fileio_commit(o->a, err);
  o->a = NULL;
  o->f = NULL;
  return st;
}

gs_status sim_output_write(const run *R, const sim_result *r, const char *dir, gs_error *err)
{
  if (mkdir(dir, 0777) != 0 && errno != EEXIST)
    return GS_FAIL(err, GS_EIO, "simulate: cannot create %s: %s", dir, strerror(errno));
  out_file a;
  gs_status st;
  const double um = 1e6;
  if (R->mn > 0) {
    if ((st = out_open(&a, dir, "timeseries.csv", err))) return st;
    fprintf(a.f, "t_s,inner_acc_y_m_s2,inner_acc_z_m_s2,inner_disp_y_um,inner_disp_z_um,"
                 "outer_acc_y_m_s2,outer_acc_z_m_s2,outer_disp_y_um,outer_disp_z_um,"
                 "housing_acc_y_m_s2,housing_acc_z_m_s2,cage_speed_rpm,cage_y_um,cage_z_um\n");
    for (size_t i = 0; i < R->mn; i++)
      fprintf(a.f, "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n",
              R->mt[i], R->ay[i], R->az[i], R->iy[i] * um, R->iz[i] * um, R->oay[i], R->oaz[i],
              R->oy[i] * um, R->oz[i] * um, R->hy[i], R->hz[i], R->cs[i] * GS_RPM_PER_RAD_S,
              R->cy[i] * um, R->cz[i] * um);
    if ((st = out_commit(&a, err))) return st;

    if ((st = out_open(&a, dir, "spectrum.csv", err))) return st;
    fprintf(a.f, "f_Hz,amplitude_m_s2\n");
    size_t nb = sig_fft_bins(R->fft);
    for (size_t k = 0; k < nb; k++) fprintf(a.f, "%.9g,%.9g\n", (double)k * r->df, R->amp[k]);
    if ((st = out_commit(&a, err))) return st;

    if ((st = out_open(&a, dir, "rollers.csv", err))) return st;
    fprintf(a.f, "azimuth_deg,inner_load_N,outer_load_N,samples\n");
    for (int b = 0; b < SIM_AZIMUTH_BINS; b++) {
      double c = (b + 0.5) * 360.0 / SIM_AZIMUTH_BINS;
      double n = (double)R->bin_n[b];
      fprintf(a.f, "%.6g,%.9g,%.9g,%ld\n", c, n > 0 ? R->bin_qi[b] / n : 0.0,
              n > 0 ? R->bin_qo[b] / n : 0.0, R->bin_n[b]);
    }
    if ((st = out_commit(&a, err))) return st;

    if ((st = out_open(&a, dir, "cage_orbit.csv", err))) return st;
    fprintf(a.f, "t_s,y_um,z_um\n");
    for (size_t i = 0; i < R->mn; i++)
      fprintf(a.f, "%.9g,%.9g,%.9g\n", R->mt[i], R->cy[i] * um, R->cz[i] * um);
    if ((st = out_commit(&a, err))) return st;
  }
  json_t *j = sim_result_json(r);
  if (!j) return GS_FAIL(err, GS_ENOMEM, "simulate: out of memory (summary)");
  if ((st = out_open(&a, dir, "summary.json", err))) {
    json_decref(j);
    return st;
  }
  int jr = json_dumpf(j, a.f, JSON_INDENT(2) | JSON_REAL_PRECISION(10));
  json_decref(j);
  if (jr != 0) {
    fileio_abort(a.a);
    return GS_FAIL(err, GS_EIO, "simulate: cannot write %s", a.path);
  }
  fputc('\n', a.f);
  return out_commit(&a, err);
}

static json_t *num(double v, int valid)
{
  return valid && isfinite(v) ? json_real(v) : json_null();
}

/* summary.json's "model_form": the support and, for the GES, the ring's
 * flexure, the coupling, the ring modes and the reduced model's size. */
static json_t *model_form_json(const sim_result *r)
{
  json_t *f = json_object();
  json_object_set_new(f, "support", json_string(r->support == SUPPORT_GES ? "ges" : "rigid"));
  if (r->support == SUPPORT_GES) {
    json_object_set_new(f, "ring_flexure", json_string(ring_flexure_name(r->ring_flexure)));
    json_object_set_new(f, "ges_coupling", json_string(ges_coupling_name(r->ges_coupling)));
    json_object_set_new(f, "ring_modes", json_integer(r->ring_modes));
    if (r->reduced_boundary > 0) {
      json_t *rm = json_object();
      json_object_set_new(rm, "boundary_coordinates", json_integer(r->reduced_boundary));
      json_object_set_new(rm, "interior_modes", json_integer(r->reduced_interior));
      json_object_set_new(rm, "size", json_integer(r->reduced_boundary + r->reduced_interior));
      json_object_set_new(rm, "lowest_fixed_interface_Hz", num(r->reduced_interface_Hz, 1));
      json_object_set_new(rm, "build_s", json_real(r->reduced_build_s));
      json_object_set_new(f, "reduced_model", rm);
    }
  }
  return f;
}

/* summary.json's "cvode": the integrator's counters. */
static json_t *cvode_counts_json(const sim_result *r)
{
  json_t *c = json_object();
  json_object_set_new(c, "steps", json_integer(r->steps));
  json_object_set_new(c, "rhs_evals", json_integer(r->rhs_evals));
  json_object_set_new(c, "lin_rhs_evals", json_integer(r->lin_rhs_evals));
  json_object_set_new(c, "jac_evals", json_integer(r->jac_evals));
  json_object_set_new(c, "lin_setups", json_integer(r->lin_setups));
  json_object_set_new(c, "lin_solves", json_integer(r->lin_solves));
  json_object_set_new(c, "nonlin_iters", json_integer(r->nonlin_iters));
  json_object_set_new(c, "nonlin_fails", json_integer(r->nonlin_fails));
  json_object_set_new(c, "err_test_fails", json_integer(r->err_test_fails));
  json_object_set_new(c, "jac_rhs_equiv", json_integer(r->jac_rhs_equiv));
  if (r->flexure_solves > 0) {
    json_object_set_new(c, "flexure_solves", json_integer(r->flexure_solves));
    json_object_set_new(c, "flexure_newton_iters", json_integer(r->flexure_iterations));
  }
  return c;
}

/* summary.json's "time_shares": wall time in the right-hand side, the
 * Jacobian, the linear solver and the sampling, s. */
static json_t *time_shares_json(const sim_result *r)
{
  json_t *tm = json_object();
  json_object_set_new(tm, "rhs_s", json_real(r->time_rhs_s));
  json_object_set_new(tm, "jacobian_s", json_real(r->time_jac_s));
  json_object_set_new(tm, "linear_solver_s", json_real(r->time_linsol_s));
  json_object_set_new(tm, "sampling_s", json_real(r->time_sample_s));
  return tm;
}

json_t *sim_result_json(const sim_result *r)
{
  json_t *j = json_object();
  if (!j) return NULL;
  int ok = r->steady;
  json_object_set_new(j, "steady", json_boolean(r->steady));
  json_object_set_new(j, "status", json_string(gs_status_name(r->status)));
  json_object_set_new(j, "model_form", model_form_json(r));
  if (!r->steady) json_object_set_new(j, "reason", json_string(r->reason));
  json_object_set_new(j, "acceleration_level_dB", num(r->level_dB, ok));
  json_object_set_new(j, "a_rms_m_s2", num(r->a_rms, ok));
  json_object_set_new(j, "housing_acceleration_level_dB", num(r->housing_level_dB, ok));
  json_object_set_new(j, "housing_a_rms_m_s2", num(r->housing_a_rms, ok));
  /* the accelerometer on the housing: only with a sensor section, so that
   * a config without one gives the JSON it gave before the sensor */
  if (r->has_sensor) {
    json_object_set_new(j, "sensor", json_string(r->has_sensor == SENSOR_SDOF ? "sdof" : "frf"));
    json_object_set_new(j, "sensor_level_dB", num(r->sensor_level_dB, ok));
    json_object_set_new(j, "sensor_a_rms_m_s2", num(r->sensor_a_rms, ok));
  }
  json_object_set_new(j, "outer_ring_level_dB", num(r->outer_level_dB, ok));
  json_object_set_new(j, "cage_speed_rpm", num(r->cage_speed_rpm, ok));
  json_object_set_new(j, "cage_speed_nominal_rpm", num(r->cage_speed_nominal * GS_RPM_PER_RAD_S, 1));
  json_object_set_new(j, "cage_slip", num(r->cage_slip, ok));
  json_object_set_new(j, "f_vc_Hz", num(r->f_vc, ok));
  json_t *pk = json_array();
  for (int k = 0; k < SIM_PEAKS; k++) json_array_append_new(pk, num(r->peaks[k], ok));
  json_object_set_new(j, "spectrum_peaks", pk);
  json_object_set_new(j, "spectrum_df_Hz", num(r->df, ok));
  json_object_set_new(j, "mean_q_max_N", num(r->mean_q_max, ok));
  json_object_set_new(j, "q_max_N", num(r->q_max, ok));
  json_object_set_new(j, "qs_q_max_N", num(r->qs_q_max, r->qs_q_max > 0.0));
  json_object_set_new(j, "loaded_rollers_mean", num(r->loaded_mean, ok));
  json_object_set_new(j, "p_max_MPa", num(r->p_max * 1e-6, ok));
  json_object_set_new(j, "film_min_um", num(r->film_min * 1e6, ok));
  json_object_set_new(j, "ges_deflection_um", num(r->ges_deflection * 1e6, ok));
  json_object_set_new(j, "beam_stress_max_MPa", num(r->beam_stress_max * 1e-6, ok));
  json_object_set_new(j, "flexure_max_um", num(r->flexure_max * 1e6, ok));
  /* the travel stop: the largest groove closing against H' (a window was
   * measured: ok or not steady) */
  {
    int measured = r->samples > 0;
    json_object_set_new(j, "travel_stop_contact",
                        measured ? json_boolean(r->travel_stop_contact) : json_null());
    if (r->support == SUPPORT_GES) {
      json_object_set_new(j, "groove_closing_max_um", num(r->groove_closing_max * 1e6, measured));
      json_object_set_new(j, "groove_gap_um", num(r->groove_gap * 1e6, 1));
    }
  }
  json_object_set_new(j, "max_roller_tilt_deg", num(r->max_roller_tilt * 180.0 / GS_PI, ok));
  json_object_set_new(j, "max_roller_skew_deg", num(r->max_roller_skew * 180.0 / GS_PI, ok));
  json_object_set_new(j, "max_roller_axial_um", num(r->max_roller_axial * 1e6, ok));
  json_object_set_new(j, "flange_force_max_N", num(r->flange_force_max, ok));
  if (ok && r->slices > 0) {
    json_t *qs = json_array();
    for (int k = 0; k < r->slices; k++) json_array_append_new(qs, json_real(r->q_slices[k]));
    json_object_set_new(j, "slice_loads_N", qs);
  }
  json_object_set_new(j, "windows", json_integer(r->windows));
  json_object_set_new(j, "measure_s", num(r->measure_s, ok));
  json_object_set_new(j, "simulated_s", json_real(r->simulated_s));
  json_object_set_new(j, "wall_s", json_real(r->wall_s));
  json_object_set_new(j, "cvode", cvode_counts_json(r));
  json_object_set_new(j, "time_shares", time_shares_json(r));
  json_object_set_new(j, "linear_solver", json_string(r->linear_solver));
  return j;
}
