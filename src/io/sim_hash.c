/*
 * sim_hash.c - the store/study/optimise hash of a simulation's inputs (see
 * sim_hash.h).
 */
#include "io/sim_hash.h"

#include "base/util.h"
#include "io/config.h"

#include <stdint.h>
#include <string.h>

static unsigned long long fnv_double(unsigned long long h, double v)
{
  if (v == 0.0) v = 0.0; /* -0 as +0 */
  uint64_t bits;
  memcpy(&bits, &v, sizeof bits);
  unsigned char le[8];
  for (int i = 0; i < 8; i++) le[i] = (unsigned char)(bits >> (8 * i));
  return gs_fnv1a(h, le, 8);
}

unsigned long long cfg_sim_hash(const gs_params *p)
{
  unsigned long long h = cfg_model_hash(p);
  const operating_params *o = &p->operating;
  if (o->load_angle == 0.0 && o->gravity == 0.0 && o->gravity_angle == 0.0 &&
      o->unbalance == 0.0 && o->misalignment == 0.0)
    return h;
  unsigned long long m = 14695981039346656037ULL;
  for (int i = 0; i < 8; i++) {
    unsigned char c = (unsigned char)(h >> (8 * i));
    m = gs_fnv1a(m, &c, 1);
  }
  m = fnv_double(m, o->load_angle);
  m = fnv_double(m, o->gravity);
  m = fnv_double(m, o->gravity_angle);
  m = fnv_double(m, o->unbalance);
  m = fnv_double(m, o->misalignment);
  return m;
}
