/* test_csv_cells.c - the one CSV cell splitter of the measured-data readers
 * (src/io/csv_cells.h): cells' offsets and lengths with blanks cut, quotes
 * kept as characters (no quoting), empty cells, a trailing newline and a
 * CRLF end, the count past the caller's maximum; a cell's number and the
 * column a bad one is reported at (offset + 1), here and through both
 * readers (sensor.frf_csv and calibrate's data) on the same bad line. */
#include "helpers.h"
#include "io/config.h"
#include "io/csv_cells.h"
#include "studies/calib.h"

#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

/* cell k of line as a string (at most 63 characters) */
static const char *text_of(const char *line, const csv_cell *c, int k)
{
  static char t[64];
  snprintf(t, sizeof t, "%.*s", (int)c[k].len, line + c[k].start);
  return t;
}

Test(csv_cells, blanks_quotes_and_empty_cells)
{
  const char *line = "  12.5 ,\t\"a, b\" ,,  ,x";
  csv_cell c[8];
  int n = csv_split(line, 8, c);
  cr_assert_eq(n, 6);
  cr_expect_str_eq(text_of(line, c, 0), "12.5");
  cr_expect_eq(c[0].start, 2);
  cr_expect_str_eq(text_of(line, c, 1), "\"a"); /* no quoting: the comma ends the cell */
  cr_expect_eq(c[1].start, 9);
  cr_expect_str_eq(text_of(line, c, 2), "b\"");
  cr_expect_eq(c[2].start, 13);
  cr_expect_eq(c[3].len, 0);                    /* ",," */
  cr_expect_eq(c[3].start, 17);
  cr_expect_eq(c[4].len, 0);                    /* blanks only */
  cr_expect_eq(c[4].start, 20);
  cr_expect_str_eq(text_of(line, c, 5), "x");
  cr_expect_eq(c[5].start, 21);
  (void)n;
}

Test(csv_cells, line_ends_newline_crlf_and_count_past_max)
{
  csv_cell c[3];
  const char *lf = "1,2.25\n3,4";
  cr_assert_eq(csv_split(lf, 3, c), 2);          /* the line ends at '\n' */
  cr_expect_str_eq(text_of(lf, c, 1), "2.25");
  const char *crlf = "7.5 , 8.125 \r\n";
  cr_assert_eq(csv_split(crlf, 3, c), 2);
  cr_expect_str_eq(text_of(crlf, c, 1), "8.125");  /* ' \r' cut */
  cr_expect_eq(c[1].len, 5);
  const char *tail = "a,b,";                      /* a trailing comma: an empty last cell */
  cr_assert_eq(csv_split(tail, 3, c), 3);
  cr_expect_eq(c[2].len, 0);
  cr_expect_eq(c[2].start, 4);
  const char *wide = "a,b,c,d,e";
  cr_expect_eq(csv_split(wide, 3, c), 5);         /* counted on past max */
  cr_expect_str_eq(text_of(wide, c, 2), "c");
  cr_expect_eq(csv_split("", 3, c), 1);
  cr_expect_eq(c[0].len, 0);
}

Test(csv_cells, numbers)
{
  double v = 0.0;
  cr_expect_eq(csv_number("-2.385e-3", &v), CSV_NUMBER_OK);
  cr_expect_eq(v, -2.385e-3);
  cr_expect_eq(csv_number("", &v), CSV_NUMBER_EMPTY);
  cr_expect_eq(csv_number("1.5x", &v), CSV_NUMBER_BAD);
  cr_expect_eq(csv_number("x", &v), CSV_NUMBER_BAD);
  cr_expect_eq(csv_number("\"3\"", &v), CSV_NUMBER_BAD);
  cr_expect_eq(csv_number("inf", &v), CSV_NUMBER_INFINITE);
  cr_expect_eq(csv_number("nan", &v), CSV_NUMBER_INFINITE);
  cr_expect_eq(csv_number("1e999", &v), CSV_NUMBER_INFINITE);
}

/* A bad number through both readers: line 3 (after a header, and a comment
 * line for the data), a cell two blanks in, CRLF ends: column 12 of
 * "10 ,2e-4,  1.5x", column 13 of "ges,1000 ,  8000x,71.25". */
Test(csv_cells, readers_report_a_bad_number_at_its_column)
{
  char dir[] = "/tmp/gesopt_csvcells_XXXXXX";
  cr_assert(mkdtemp(dir));
  char frf[256], yaml[256], data[256];
  snprintf(frf, sizeof frf, "%s/h.csv", dir);
  snprintf(yaml, sizeof yaml, "%s/c.yaml", dir);
  snprintf(data, sizeof data, "%s/d.csv", dir);
  FILE *f = fopen(frf, "w");
  cr_assert(f);
  fputs("frequency_Hz,magnitude_m_s2_per_N,phase_deg\r\n5,1e-4,0\r\n10 ,2e-4,  1.5x\r\n", f);
  fclose(f);
  f = fopen(yaml, "w");
  cr_assert(f);
  fprintf(f, "sensor:\n  frf_csv: %s\n", frf);
  fclose(f);
  gs_params p;
  gs_error e;
  cr_assert_neq(cfg_load(yaml, NULL, 0, &p, &e), GS_OK);
  char want[512];
  snprintf(want, sizeof want, "%s:3:12: column 'phase_deg': expected a number, found '1.5x'", frf);
  cr_expect(strstr(e.msg, want), "sensor: %s", e.msg);

  f = fopen(data, "w");
  cr_assert(f);
  fputs("# a rig\nsupport,radial_load_N,speed_rpm,level_dB\r\nges,1000 ,  8000x,71.25\r\n", f);
  fclose(f);
  gs_params base;
  cr_assert_eq(cfg_load("configs/quick.yaml", NULL, 0, &base, &e), GS_OK, "%s", e.msg);
  calib_data *d = NULL;
  cr_assert_neq(calib_data_read(data, &base, 1, &d, &e), GS_OK);
  snprintf(want, sizeof want, "%s:3:13: column 'speed_rpm': expected a number, found '8000x'",
           data);
  cr_expect(strstr(e.msg, want), "calib: %s", e.msg);
  unlink(frf);
  unlink(yaml);
  unlink(data);
  rmdir(dir);
}
