/*
 * csv_cells.h - the cells of one line of a CSV data file, and a cell's
 * number: the one splitter of the measured-data readers (sensor.frf_csv,
 * src/io/config_sensor.c; a calibration's data, studies/calib_data.c).
 * Prefix csv_.
 *
 * The format is the plain one those files use: cells separated by commas,
 * no quoting (a '"' is a character of its cell like any other, and a comma
 * inside quotes still ends the cell), blanks (' ', '\t') around a cell not
 * part of it, a '\r' before the end (CRLF files) dropped with the trailing
 * blanks.  A line ends at its NUL or its first '\n'.  Skipping comment and
 * blank lines, and what a cell must hold, are the readers' own rules; a
 * cell's column for a reader's FILE:LINE:COL message is start + 1 (the
 * 1-based column of its first character after blanks).
 */
#ifndef GS_CSV_CELLS_H
#define GS_CSV_CELLS_H

#include <stddef.h>

/* One cell of a line: its first character after blanks (offset into the
 * line, bytes) and its length (blanks and a '\r' at its end cut). */
typedef struct csv_cell {
  size_t start;
  size_t len;
} csv_cell;

/* The cells of line into cell[0 .. max-1]; returns the number of cells of
 * the line, which counts on past max (a return above max means a line of
 * more cells than the caller takes; those past max are not stored).  An
 * empty line is one empty cell. */
int csv_split(const char *line, int max, csv_cell *cell);

/* What a cell's text holds as a number (csv_number). */
typedef enum csv_number_kind {
  CSV_NUMBER_OK,       /* a finite number filling the text                */
  CSV_NUMBER_EMPTY,    /* the text is empty                               */
  CSV_NUMBER_BAD,      /* not a number, or trailing characters after one  */
  CSV_NUMBER_INFINITE  /* a number, but inf or nan                        */
} csv_number_kind;

/* The number filling text (NUL-terminated, trimmed: csv_split's cell as a
 * string) by strtod into *v (set for OK and INFINITE); the caller words its
 * own message for the three refusals. */
csv_number_kind csv_number(const char *text, double *v);

#endif
