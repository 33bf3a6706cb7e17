/*
 * units.h - pi and the unit factors of the whole program, defined once.
 *
 * The engine computes in SI (m, s, kg, N, Pa, rad, rad/s); the config file
 * and the reports speak mm, um, GPa, MPa, deg and rpm.  A value in the
 * config unit times the factor is the SI value (x_mm * GS_MM = x_m), and
 * the SI value divided by the factor is the config value.
 *
 * The factors are macros, not functions, so that every use site keeps the
 * exact double expression it had (x * (GS_PI / 30.0) and x * 30.0 / GS_PI
 * round differently; the model is chaotic, and its results are pinned to
 * the last bit).  GS_PI is the same literal as glibc's M_PI, which is not
 * part of C17.
 */
#ifndef GS_UNITS_H
#define GS_UNITS_H

#define GS_PI 3.14159265358979323846 /* pi, rounded to the nearest double */

#define GS_MM  1e-3 /* m per mm   */
#define GS_UM  1e-6 /* m per um   */
#define GS_GPA 1e9  /* Pa per GPa */
#define GS_MPA 1e6  /* Pa per MPa */

/* Angles: rad per degree and its inverse, degrees per rad (x / GS_DEG and
 * x * GS_DEG_PER_RAD may differ in the last bit: each use keeps its own). */
#define GS_DEG         (GS_PI / 180.0)
#define GS_DEG_PER_RAD (180.0 / GS_PI)

/* Shaft speed: rad/s per rpm (2 pi / 60) and its inverse, rpm per rad/s.
 * 30/pi and 60/(2 pi) are the same double: scaling by 2 is exact. */
#define GS_RPM           (GS_PI / 30.0)
#define GS_RPM_PER_RAD_S (30.0 / GS_PI)

#endif
