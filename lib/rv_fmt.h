/*
 * rv_fmt — numbers written so that they read back exactly (SPEC §5): the
 * shortest of %.15g, %.16g, %.17g that strtod returns to the same double.
 * C locale is assumed (railvib never calls setlocale).
 */
#ifndef RV_FMT_H
#define RV_FMT_H

#include <stddef.h>

#define RV_FMT_NUM 32  /* enough for any double */

/* Format v into buf (at least RV_FMT_NUM bytes); returns buf. */
char *rv_fmt_num(double v, char *buf);

#endif
