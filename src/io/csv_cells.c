/*
 * csv_cells.c - one line of a CSV data file split into cells, and a cell's
 * number (see csv_cells.h for the format).
 */
#include "io/csv_cells.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>

int csv_split(const char *line, int max, csv_cell *cell)
{
  int n = 0;
  size_t i = 0;
  for (;;) {
    size_t b = i;
    while (line[i] && line[i] != '\n' && line[i] != ',') i++;
    size_t e = i;
    while (b < e && (line[b] == ' ' || line[b] == '\t')) b++;
    while (e > b && (line[e - 1] == ' ' || line[e - 1] == '\t' || line[e - 1] == '\r')) e--;
    if (n < max) {
      cell[n].start = b;
      cell[n].len = e - b;
    }
    n++;
    if (line[i] != ',') break;
    i++;
  }
  return n;
}

csv_number_kind csv_number(const char *text, double *v)
{
  if (!text[0]) return CSV_NUMBER_EMPTY;
  char *end;
  errno = 0;
  *v = strtod(text, &end);
  if (end == text || *end) return CSV_NUMBER_BAD;
  return isfinite(*v) ? CSV_NUMBER_OK : CSV_NUMBER_INFINITE;
}
