/*
 * store_diff.c - the keys two resolved configs differ in (see
 * store_diff.h).
 */
#include "optim/store_diff.h"

#include <jansson.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void value_text(const json_t *v, char *b, size_t size)
{
  if (!v) {
    snprintf(b, size, "(absent)");
    return;
  }
  char *t = json_dumps(v, JSON_ENCODE_ANY | JSON_COMPACT | JSON_REAL_PRECISION(10));
  snprintf(b, size, "%.60s", t ? t : "?");
  free(t); /* jansson allocated it */
}

int store_config_diff(const char *old_json, const char *new_json, int max, char *out,
                      size_t size)
{
  if (size) out[0] = '\0';
  json_t *a = old_json ? json_loads(old_json, 0, NULL) : NULL;
  json_t *b = new_json ? json_loads(new_json, 0, NULL) : NULL;
  int count = 0;
  size_t used = 0;
  if (!json_is_object(a) || !json_is_object(b)) goto cleanup;
  const char *sec;
  json_t *sb;
  json_object_foreach(b, sec, sb) {
    /* the envelope and the optimiser's settings are not the model */
    if (!json_is_object(sb) || !strcmp(sec, "envelope") || !strcmp(sec, "design")) continue;
    json_t *sa = json_object_get(a, sec);
    const char *key;
    json_t *vb;
    json_object_foreach(sb, key, vb) {
      json_t *va = json_is_object(sa) ? json_object_get(sa, key) : NULL;
      if (va && json_equal(va, vb)) continue;
      if (!strcmp(sec, "ges") && (!strcmp(key, "arc_count") || !strcmp(key, "beam_thickness_mm") ||
                                  !strcmp(key, "groove_gap_mm") ||
                                  !strcmp(key, "transition_angle_deg")))
        continue; /* the design variables key their own rows */
      if (!strcmp(sec, "operating") && (!strcmp(key, "radial_load_N") || !strcmp(key, "speed_rpm")))
        continue;
      if (!strcmp(sec, "model") && !strcmp(key, "support")) continue;
      count++;
      if (count > max || used + 1 >= size) continue;
      char ta[80], tb[80];
      value_text(va, ta, sizeof ta);
      value_text(vb, tb, sizeof tb);
      int n = snprintf(out + used, size - used, "%s%s.%s: %s -> %s", used ? "; " : "", sec, key,
                       ta, tb);
      if (n > 0) used += (size_t)n < size - used ? (size_t)n : size - used - 1;
    }
  }
cleanup:
  json_decref(a);
  json_decref(b);
  return count;
}

/* The project's default model form as it changed across model revisions:
 * a store made under the old default with a config that now resolves to
 * the new one was not made "with another model" the user chose, but with
 * the project's earlier default. */
typedef struct default_change {
  int revision;            /* GS_MODEL_REVISION that made the change      */
  const char *section, *key, *old_value, *new_value;
} default_change;

static const default_change default_changes[] = {
  {3, "ring", "flexure", "modal", "quasi_static"},
  {3, "ges", "coupling", "beam", "seed"},
  {6, "ges", "coupling", "seed", "fe"},
};

static int has_string(const json_t *doc, const char *sec, const char *key, const char *v)
{
  const json_t *s = json_object_get(doc, sec);
  const char *t = json_string_value(json_object_get(s, key));
  return t && strcmp(t, v) == 0;
}

int store_default_change(const char *old_json, const char *new_json, char *out, size_t size)
{
  if (size) out[0] = '\0';
  json_t *a = old_json ? json_loads(old_json, 0, NULL) : NULL;
  json_t *b = new_json ? json_loads(new_json, 0, NULL) : NULL;
  int count = 0, revision = 0;
  size_t used = 0;
  const size_t nchg = sizeof default_changes / sizeof default_changes[0];
  if (!json_is_object(a) || !json_is_object(b)) goto cleanup;
  for (size_t i = 0; i < nchg; i++) {
    const default_change *c = &default_changes[i];
    if (!has_string(a, c->section, c->key, c->old_value) ||
        !has_string(b, c->section, c->key, c->new_value))
      continue;
    count++;
    revision = c->revision;
    if (used + 1 >= size) continue;
    int n = snprintf(out + used, size - used, "%s%s.%s %s -> %s", used ? ", " : "", c->section,
                     c->key, c->old_value, c->new_value);
    if (n > 0) used += (size_t)n < size - used ? (size_t)n : size - used - 1;
  }
  if (count > 0 && used + 1 < size) {
    char tail[200];
    snprintf(tail, sizeof tail, " (model revision %d); to continue with the earlier default, set "
             "those keys to their old values", revision);
    snprintf(out + used, size - used, "%s", tail);
  }
cleanup:
  json_decref(a);
  json_decref(b);
  return count;
}
