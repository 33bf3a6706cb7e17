/*
 * config_scenario.c - design.scenarios (params.h design_scenario): each
 * scenario applied over the config and checked as a whole config (its
 * JSON is config_schema.c's cfg_scenarios_json, beside cfg_to_json).  The parse (type and range of every override at its own
 * file:line:col) is the loader's, config_yaml.c cfg_apply_scenarios.
 *
 * A scenario is the config with its overrides applied in the order given,
 * each through cfg_set exactly as `--set key=value` would apply it: one
 * path from text to doubles, so a scenario and the same --set give the
 * same model (and the same model hash: a scenario equal to the config
 * shares the config's store).
 */
#include "io/config_impl.h"
#include "io/config_ranges.h"
#include "base/alloc.h"

#include <stdio.h>
#include <string.h>

gs_status cfg_scenario_apply(const gs_params *p, int s, gs_params *out, gs_error *err)
{
  if (s < 0 || s >= p->design.nscenarios)
    return GS_FAIL(err, GS_EINTERNAL, "design.scenarios: no scenario %d", s);
  const design_scenario *sc = &p->design.scenario[s];
  if (out != p) *out = *p;
  char origin[96];
  snprintf(origin, sizeof origin, "design.scenarios '%s':", sc->name);
  for (int i = 0; i < sc->nkeys; i++) {
    char assign[2 * GS_SCENARIO_TEXT + 2];
    snprintf(assign, sizeof assign, "%s=%s", sc->key[i].key, sc->key[i].value);
    gs_status st = cfg_set(out, assign, origin, err);
    if (st != GS_OK) return st;
  }
  return GS_OK;
}

/* One problem of scenario s (msg: one or more lines) into c at its mark. */
static void report_lines(cfg_ctx *c, const design_scenario *sc, int s, const char *msg)
{
  yaml_mark_t m = {0, sc->line > 0 ? sc->line - 1 : 0, sc->col > 0 ? sc->col - 1 : 0};
  const char *saved = c->file;
  if (sc->line == 0) c->file = NULL; /* from --set: no mark in the file */
  for (const char *q = msg; *q;) {
    size_t n = strcspn(q, "\n");
    cfg_report(c, c->file ? &m : NULL, "design.scenarios[%d] '%s': %.*s", s, sc->name, (int)n, q);
    q += n;
    if (*q) q++;
  }
  c->file = saved;
}

void cfg_check_scenarios(cfg_ctx *c, const gs_params *p)
{
  const int K = p->design.nscenarios;
  if (K <= 0) return;
  gs_params *q = gs_malloc(sizeof *q);
  if (!q) {
    gs_error_add(c->err, GS_ENOMEM, "design.scenarios: out of memory");
    c->nerr++;
    return;
  }
  unsigned long long h[GS_MAX_SCENARIOS];
  for (int s = 0; s < K; s++) {
    const design_scenario *sc = &p->design.scenario[s];
    gs_error e;
    gs_error_clear(&e);
    h[s] = 0;
    if (cfg_scenario_apply(p, s, q, &e) != GS_OK || cfg_check(q, &e) != GS_OK ||
        cfg_check_plausible(q, &e) != GS_OK) {
      report_lines(c, sc, s, e.msg);
      continue;
    }
    h[s] = cfg_model_hash(q);
    for (int t = 0; t < s; t++)
      if (h[t] == h[s]) {
        char msg[200];
        snprintf(msg, sizeof msg, "the same model as scenario '%s' (each scenario must change "
                 "the model: it would only be simulated twice)", p->design.scenario[t].name);
        report_lines(c, sc, s, msg);
        break;
      }
  }
  gs_free(q);
}
