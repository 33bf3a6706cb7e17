/*
 * fuzz_config.c - libFuzzer harness over the config loader and the --set
 * parser.  Built with clang -fsanitize=fuzzer,address,undefined by
 * `make fuzz` (long run) and run for a few seconds by `make test`.
 *
 * Input: if the first byte is '=', the rest is one `--set` assignment applied
 * to the defaults; otherwise the whole input is a YAML config.  Either way
 * the loader must return a status and a message, never crash, leak or read
 * out of bounds; a failure must have a non-empty message.
 */
#include "io/config.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  gs_params p;
  gs_error err;
  gs_error_clear(&err);
  if (size > 0 && data[0] == '=') {
    char *s = malloc(size);
    if (!s) return 0;
    memcpy(s, data + 1, size - 1);
    s[size - 1] = '\0';
    cfg_defaults(&p);
    gs_status st = cfg_set(&p, s, "--set", &err);
    if (st != GS_OK && err.msg[0] == '\0') abort();
    free(s);
    return 0;
  }
  gs_status st = cfg_load_buffer("fuzz.yaml", (const char *)data, size, NULL, 0, &p, &err);
  if (st != GS_OK && err.msg[0] == '\0') abort();
  if (st == GS_OK) {
    json_t *j = cfg_to_json(&p);
    json_decref(j);
  }
  return 0;
}
