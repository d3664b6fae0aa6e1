#include "rv_fmt.h"

#include <stdio.h>
#include <stdlib.h>

char *rv_fmt_num(double v, char *buf)
{
    int prec;
    if (v == 0.0) {
        buf[0] = '0';   /* also folds -0 to 0: same value, stable bytes */
        buf[1] = '\0';
        return buf;
    }
    for (prec = 15; prec < 17; prec++) {
        snprintf(buf, RV_FMT_NUM, "%.*g", prec, v);
        if (strtod(buf, NULL) == v)
            return buf;
    }
    snprintf(buf, RV_FMT_NUM, "%.17g", v);
    return buf;
}
