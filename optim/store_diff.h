/*
 * store_diff.h - which config keys differ between the run that made a store
 * and the config that now opens it, for the "made with another model"
 * refusal (store.c): the user learns what changed, not only that a hash
 * did.
 *
 * Prefix store_: part of the store module (store.h).
 */
#ifndef GS_STORE_DIFF_H
#define GS_STORE_DIFF_H

#include <stddef.h>

/* Compare two cfg_to_json documents (JSON text) section by section and
 * write "key: old -> new; ..." for at most max keys that differ into out
 * (size bytes), "" when none differ or either text does not parse.
 * Returns the number of differing keys. */
int store_config_diff(const char *old_json, const char *new_json, int max, char *out,
                      size_t size);

/* The project default changes (a table in store_diff.c, by model revision)
 * that turn old_json's resolved model into new_json's: "ring.flexure modal
 * -> quasi_static, ges.coupling beam -> seed (model revision 3); ..." into
 * out, "" when the store's config was not made under an earlier default
 * that new_json now replaces.  Returns the number of such keys. */
int store_default_change(const char *old_json, const char *new_json, char *out, size_t size);

#endif
