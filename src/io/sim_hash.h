/*
 * sim_hash.h - the one hash of everything that changes a simulation except
 * the coordinates that key a stored point by themselves.
 *
 * A stored point (optim/store.h) is keyed by
 *   (design key n, H, H', alpha;  radial load;  speed;  support;  sim hash)
 * so the sim hash must cover every other input that can move a trajectory:
 * every hashed key of the config schema (cfg_model_hash: bearing, cage,
 * lube, ring, the non-design ges keys, model, solver, steady) and the
 * operating extras that cfg_model_hash leaves out (load angle, gravity and
 * its angle, unbalance, misalignment).  The evaluation store, every study
 * and optimise use this function and no other, so a resumed run or a
 * re-run study can never serve a point simulated with other inputs.
 *
 * Value: cfg_model_hash(p) when the five operating extras are all zero
 * (stores written before the extras were hashed stay valid), else the
 * FNV-1a 64 mix of cfg_model_hash's 8 bytes with the extras' IEEE-754 bit
 * patterns (-0 taken as +0), little-endian, in the order above.
 */
#ifndef GS_SIM_HASH_H
#define GS_SIM_HASH_H

#include "physics/params.h"

unsigned long long cfg_sim_hash(const gs_params *p);

#endif
