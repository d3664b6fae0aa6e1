/* Units, numbers and exact number output (lib/rv_units, lib/rv_fmt). */
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "rv_fmt.h"
#include "rv_units.h"

static double q(const char *text, rv_dim want, int *ok)
{
    double v = NAN;
    char why[256];
    *ok = rv_quantity_parse(text, want, &v, why, sizeof why, NULL) == 0;
    return v;
}

int main(void)
{
    int ok;
    double v;
    char why[256], buf[RV_FMT_NUM];
    unsigned long seed = 12345;
    int i, roundtrip_bad = 0;

    /* The SPEC's examples, against values worked out by hand. */
    v = q("50 MN/m", RV_DIM_STIFFNESS, &ok);
    CHECK("units: 50 MN/m", ok && v == 5e7, "got %g ok=%d", v, ok);
    v = q("60 kN*s/m", RV_DIM_DAMPING, &ok);
    CHECK("units: 60 kN*s/m", ok && v == 6e4, "got %g", v);
    v = q("100 km/h", RV_DIM_SPEED, &ok);
    CHECK("units: 100 km/h", ok && fabs(v - 100.0 / 3.6) < 1e-12, "got %.17g", v);
    v = q("1.5 mm", RV_DIM_LENGTH, &ok);
    CHECK("units: 1.5 mm", ok && fabs(v - 1.5e-3) < 1e-18, "got %g", v);
    v = q("2.1e11 Pa", RV_DIM_PRESSURE, &ok);
    CHECK("units: 2.1e11 Pa", ok && v == 2.1e11, "got %g", v);
    v = q("60.34 kg/m", RV_DIM_MASS_PER_LENGTH, &ok);
    CHECK("units: 60.34 kg/m", ok && v == 60.34, "got %g", v);
    v = q("3.055e-5 m^4", RV_DIM_AREA_MOMENT, &ok);
    CHECK("units: m^4", ok && v == 3.055e-5, "got %g", v);
    v = q("1.94e6 kg*m^2", RV_DIM_INERTIA, &ok);
    CHECK("units: kg*m^2", ok && v == 1.94e6, "got %g", v);
    v = q("5e-8 m/N^(2/3)", RV_DIM_HERTZ_G, &ok);
    CHECK("units: fractional power m/N^(2/3)", ok && v == 5e-8, "got %g", v);
    v = q("80 kN·s/m", RV_DIM_DAMPING, &ok);
    CHECK("units: middle dot", ok && v == 8e4, "got %g", v);
    v = q("2 GPa", RV_DIM_PRESSURE, &ok);
    CHECK("units: GPa", ok && v == 2e9, "got %g", v);
    v = q("42", RV_DIM_STIFFNESS, &ok);
    CHECK("units: bare number is SI", ok && v == 42.0, "got %g", v);

    /* Wrong dimension: the message names both. */
    ok = rv_quantity_parse("50 MN", RV_DIM_STIFFNESS, &v, why, sizeof why, NULL) == 0;
    CHECK("units: wrong dimension rejected", !ok && strstr(why, "stiffness") &&
          strstr(why, "force"), "ok=%d why=%s", ok, why);
    ok = rv_quantity_parse("50 MN/furlong", RV_DIM_STIFFNESS, &v, why, sizeof why, NULL) == 0;
    CHECK("units: unknown unit rejected", !ok && strstr(why, "furlong"), "why=%s", why);
    ok = rv_quantity_parse("fifty", RV_DIM_STIFFNESS, &v, why, sizeof why, NULL) == 0;
    CHECK("units: non-number rejected", !ok, "why=%s", why);

    CHECK("numbers: nan rejected", rv_parse_number("nan", &v) != 0, "accepted");
    CHECK("numbers: inf rejected", rv_parse_number("inf", &v) != 0, "accepted");
    CHECK("numbers: hex rejected", rv_parse_number("0x10", &v) != 0, "accepted");
    CHECK("numbers: overflow rejected", rv_parse_number("1e999", &v) != 0, "accepted");
    CHECK("numbers: trailing junk rejected", rv_parse_number("1.5x", &v) != 0, "accepted");
    CHECK("numbers: plain", rv_parse_number(" -2.5e-3 ", &v) == 0 && v == -2.5e-3,
          "got %g", v);

    /* Output that reads back exactly: random doubles over many decades. */
    for (i = 0; i < 100000; i++) {
        double x;
        seed = seed * 6364136223846793005ul + 1442695040888963407ul;
        x = ldexp((double)(seed >> 11), (int)(seed % 200) - 100 - 53);
        if (i % 2)
            x = -x;
        if (strtod(rv_fmt_num(x, buf), NULL) != x)
            roundtrip_bad++;
    }
    CHECK("fmt: 100000 random doubles read back exactly", roundtrip_bad == 0,
          "%d did not", roundtrip_bad);
    CHECK("fmt: shortest form", strcmp(rv_fmt_num(0.1, buf), "0.1") == 0, "got %s", buf);
    return check_exit();
}
