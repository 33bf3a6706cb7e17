/*
 * config_impl.h - what the three parts of the config module share; private
 * to src/io/config_*.c (the public contract is config.h).
 *
 *   config_schema.c  the key table (name, type, unit factor, range, field,
 *                    default), field access, key suggestions, defaults and
 *                    the table-driven queries (cfg_get, cfg_to_json,
 *                    cfg_model_hash);
 *   config_yaml.c    the YAML loader and --set: error collection, scalars,
 *                    mappings, the envelope, documents, reading a file;
 *   config_check.c   the consistency checks (cfg_check), one per section.
 *
 * Invariant: every value is converted between config units and SI only
 * through a cfg_key's `scale` (SI = config value x scale), so a key has one
 * unit everywhere - file, --set, cfg_get, JSON and hash.
 */
#ifndef GS_CONFIG_IMPL_H
#define GS_CONFIG_IMPL_H

#include "io/config.h"

#include <stddef.h>
#include <yaml.h>

#define MAX_ERRORS 50 /* lines collected from one load */
#define MAX_KEY 128   /* longest dotted key handled    */

typedef enum key_type {
  KT_DOUBLE,
  KT_INT,
  KT_LONG,
  KT_UINT,
  KT_BOOL,   /* int 0/1                                                    */
  KT_ENUM,   /* int index into names                                       */
  KT_STRING  /* char[size], letters, digits and '_'                        */
} key_type;

enum {
  LO_OPEN = 1, /* range excludes lo                                         */
  HI_OPEN = 2, /* range excludes hi                                         */
  NOHASH = 4,  /* not part of cfg_model_hash (design/operating/...)         */
  ROTOR = 8,   /* of the optional rotor feature: not in cfg_to_json when the
                  config has no rotor (rotor.mass_kg = 0), so that a config
                  without one gives the JSON and hashes it gave before      */
  FEHASH = 16, /* with NOHASH: hashed after all when ges.coupling is fe (the
                  FE-reduced support reads it, no other form does), so the
                  other forms' hashes stay what they were                   */
  SCEN = 32,   /* of design.scenarios: not in cfg_to_json when the config
                  has none, so that a config without them gives the JSON it
                  gave before them                                          */
  SENSOR = 64  /* of the optional sensor (SDOF housing): not in cfg_to_json
                  without one; hashed apart, only when the config has a
                  sensor (cfg_model_hash)                                   */
};

/* The measured accelerance's key: not a table row (its value is a file
 * whose rows fill sensor_params' table), applied by cfg_apply_frf. */
#define CFG_FRF_KEY "sensor.frf_csv"


typedef struct cfg_key {
  const char *name;          /* "section.key_unit"                         */
  key_type type;
  const char *unit;          /* config unit as printed, "" if none          */
  double scale;              /* SI = config value x scale                   */
  double lo, hi;             /* range in config units                       */
  int flags;                 /* LO_OPEN | HI_OPEN | NOHASH | ROTOR          */
  size_t offset;             /* offsetof(gs_params, field)                  */
  size_t size;               /* sizeof the field                            */
  const char *const *names;  /* KT_ENUM: NULL-terminated, index = value     */
  /* KT_ENUM from a form table instead of names: row i's name and help
   * (0 past the last row); the key's help is then `help`: name (help) | ... */
  int (*rows)(int i, const char **name, const char **help);
  double def;                /* default, config units (bool 0/1, enum idx)  */
  const char *def_str;       /* KT_STRING default                           */
  const char *help;          /* one line: meaning (the unit is in `unit`)   */
} cfg_key;

/* One load or check: where its errors go and what it applies to. */
typedef struct cfg_ctx {
  gs_params *p;           /* parameters being filled (NULL in cfg_check) */
  gs_error *err;          /* every problem, one line each                */
  const char *file;       /* file name, or NULL for an option            */
  char origin[600];       /* "--set key=value" when file == NULL         */
  yaml_document_t *doc;   /* document being applied                      */
  int nerr;               /* lines reported so far                       */
  int rotor_given;        /* 1: the file or a --set gives a rotor section
                             (empty included): it must have a rotor      */
  int sensor_given;       /* 1: likewise a sensor section: it must be one
                             of the two sensors                          */
} cfg_ctx;

/* --- config_schema.c ---------------------------------------------------- */

extern const cfg_key cfg_schema[];   /* every key of gs_params, table order */
extern const size_t cfg_nkeys;       /* its length                          */
/* The envelope's point fields (offset/size unused). */
extern const cfg_key cfg_env_load_key, cfg_env_speed_key, cfg_env_weight_key;
/* Keys outside the table (envelope.points, envelope.grid, its two axes),
 * NULL-terminated, for lookups and suggestions. */
extern const char *const cfg_envelope_keys[];

/* Store v (config units; bool 0/1, enum index) or a name into k's field. */
void cfg_put_value(gs_params *p, const cfg_key *k, double v);
void cfg_put_string(gs_params *p, const cfg_key *k, const char *s);
/* The value of k in config units (integers as they are). */
double cfg_key_value(const gs_params *p, const cfg_key *k);
/* SI -> config units, rounded to 15 significant digits. */
double cfg_to_config_units(double si, double scale);
/* The row of a dotted key, or NULL. */
const cfg_key *cfg_find_key(const char *name);
/* 1 when v (config units) lies in k's range. */
int cfg_in_range(const cfg_key *k, double v);
/* 1 when s is a name of 1 to size-1 letters, digits or '_'. */
int cfg_valid_name(const char *s, size_t size);
/* "a finite number in (0, 500] mm", "one of a|b", ... for k, into b. */
void cfg_expect_text(const cfg_key *k, char *b, size_t size);
/* Nearest valid key to name (table and envelope keys), or NULL. */
const char *cfg_suggest_key(const char *name);
/* The names of enum key k into nm (NULL-terminated, CFG_MAX_ENUM + 1
 * slots); returns their count. */
#define CFG_MAX_ENUM 16
int cfg_enum_names(const cfg_key *k, const char **nm);
/* Nearest entry of a NULL-terminated list, or NULL when nothing is close. */
const char *cfg_suggest_in(const char *name, const char *const *list);
/* e = the load-major grid loads x speeds (SI), weights 1. */
void cfg_build_grid(envelope_params *e, const double *loads, int nl, const double *speeds,
                    int ns);

/* --- config_yaml.c ------------------------------------------------------ */

/* config_schema.c: add one located error line to c (m may be NULL; at most
 * MAX_ERRORS). */
__attribute__((format(printf, 3, 4)))
void cfg_report(cfg_ctx *c, const yaml_mark_t *m, const char *fmt, ...);

/* --- config_sensor.c ---------------------------------------------------- */

/* sensor.frf_csv from node n: the scalar names a CSV file (relative to the
 * config file's folder; to the working directory for --set) with a header
 * row frequency_Hz,magnitude_m_s2_per_N,phase_deg and 2 to GS_MAX_FRF
 * rows; read into c->p->sensor (frf_path resolved, frf_f, frf_mag).  Every
 * problem of the file is reported as FRF:LINE:COL: column: why; the table
 * is left as it was after an error. */
void cfg_apply_frf(cfg_ctx *c, const yaml_node_t *n);

/* --- config_check.c ----------------------------------------------------- */

/* Report every consistency problem of p into c. */
void cfg_check_all(cfg_ctx *c, const gs_params *p);

/* --- config_scenario.c -------------------------------------------------- */

/* design.scenarios from node n (a sequence of mappings {name, key: value,
 * ...}) into c->p->design, every override checked as its key is (type,
 * range) at its own file:line:col.  Reports into c; leaves the scenarios
 * as they were after an error. */
void cfg_apply_scenarios(cfg_ctx *c, const yaml_node_t *n);
/* Each scenario of p applied over p and checked as a whole config
 * (cfg_check, cfg_check_plausible), its problems reported at the
 * scenario's mark; and no two scenarios the same model. */
void cfg_check_scenarios(cfg_ctx *c, const gs_params *p);
/* design.scenarios as JSON (cfg_to_json's design.scenarios): a list of
 * objects {name, key: value text, ...}.  New reference, NULL on memory. */
json_t *cfg_scenarios_json(const design_params *d);

#endif
