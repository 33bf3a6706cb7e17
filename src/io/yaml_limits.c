/*
 * yaml_limits.c - the depth and size caps of a config document (see
 * yaml_limits.h).
 */
#include "io/yaml_limits.h"

#include <stdio.h>

int yaml_check_limits(const char *buf, size_t len, char *why, size_t size, unsigned long *line_out,
                      unsigned long *col_out)
{
  *line_out = 0;
  *col_out = 0;
  if (len > YAML_MAX_BYTES) {
    snprintf(why, size,
             "%zu bytes: larger than the %u kB a config may have (a config is a few kB; is "
             "this the right file?)",
             len, YAML_MAX_BYTES >> 10);
    return -1;
  }
  int depth = 0;
  unsigned long line = 0, col = 0;
  char quote = 0;      /* '\'' or '"' inside a quoted scalar, else 0     */
  int comment = 0;     /* inside a # comment                             */
  int space_before = 1; /* previous character was a space or line start  */
  for (size_t i = 0; i < len; i++, col++) {
    char ch = buf[i];
    if (ch == '\n') {
      line++;
      col = (unsigned long)-1; /* the loop's col++ makes it 0 */
      comment = 0;
      space_before = 1;
      continue;
    }
    if (comment) continue;
    if (quote) {
      if (quote == '"' && ch == '\\' && i + 1 < len && buf[i + 1] != '\n') {
        i++;
        col++;
      } else if (ch == quote) {
        if (quote == '\'' && i + 1 < len && buf[i + 1] == '\'') {
          i++; /* '' is a quote inside '...' */
          col++;
        } else {
          quote = 0;
        }
      }
      space_before = 0;
      continue;
    }
    if (ch == '#' && space_before) {
      comment = 1;
      continue;
    }
    if ((ch == '"' || ch == '\'') && (space_before || depth > 0)) quote = ch;
    else if (ch == '[' || ch == '{') {
      if (++depth > YAML_MAX_DEPTH) {
        snprintf(why, size,
                 "nested deeper than %d levels of [ ] / { }: refused before parsing (a config "
                 "needs 3)",
                 YAML_MAX_DEPTH);
        *line_out = line;
        *col_out = col;
        return -1;
      }
    } else if ((ch == ']' || ch == '}') && depth > 0) {
      depth--;
    }
    space_before = ch == ' ' || ch == '\t' || ch == '[' || ch == '{' || ch == ',' || ch == ':';
  }
  return 0;
}
