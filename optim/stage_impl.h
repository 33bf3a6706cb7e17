/*
 * stage_impl.h - what stage.c (the stages, the verdict, the form spread)
 * and stage_io.c (history.csv and best.json of the staged strategy) share.
 * Not for use outside them.
 */
#ifndef GS_STAGE_IMPL_H
#define GS_STAGE_IMPL_H

#include "optim/stage.h"
#include "optim/store.h"

enum { RUN_SCREEN = 0, RUN_CONFIRM = 1 };
enum { ST_SCREEN = 0, ST_SEARCH = 1, ST_CONFIRM = 2 };

/* The stages' names, ST_* order (stage.c). */
extern const char *const stage_names[STAGE_COUNT];

typedef struct hist_rec {
  int stage;                /* ST_*                                           */
  int run;                  /* RUN_*                                          */
  char role[40];            /* "sample 3", "EI 0.41 dB", "candidate 1", ...   */
  opt_eval_info info;
} hist_rec;

struct stage_run {
  stage_setup s;
  char confirm_phase[64];   /* the confirmation's progress phase            */
  gs_params *base;          /* private copy                                   */
  gs_params *tmp;           /* workspace                                      */
  opt_run *run[2];          /* the first scenario's (the config's without
                               design.scenarios): verdict, seed, form spread */
  opt_store *own[2];        /* stores opened here (NULL: none or s.store)     */
  /* design.scenarios (stage.h "Scenarios"): nscen runs per fidelity, srun[0]
   * the run above; rigid_from[s][k]: the scenario whose rigid levels serve
   * scenario s at fidelity k (s itself: its own rigid runs) */
  int nscen;
  opt_run *srun[GS_MAX_SCENARIOS][2];
  opt_store *sown[GS_MAX_SCENARIOS][2];
  int rigid_from[GS_MAX_SCENARIOS][2];
  opt_eval_info *sinfo;     /* nscen workspaces of one evaluation           */
  unsigned long long cfg_hash; /* the handed-in store's: the config's, salted */
  opt_fidelity fid[2];
  char fid_text[2][96];
  opt_space space;
  hist_rec *h;
  int nh, cap;
  opt_eval_info cinfo[STAGE_MAX_CONFIRM]; /* nominal confirmation of each cand */
  opt_eval_info seed_info;
  int have_seed;
  double t_start;           /* monotonic s at stage_solve's start            */
  int out_of_time;          /* 1 once design.max_time_s has been reached     */
};

#endif
