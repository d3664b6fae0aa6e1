/* pipeline's assessment: DIN 4150-3 guideline values and the distance
   beyond which PPV stays below a level. */
#include "check.h"
#include "pl_assess.h"

int main(void)
{
    /* DIN 4150-3:2016 Table 1 (short term, foundation), hand values at the
       breakpoints and between them (linear interpolation). */
    CHECK("DIN 4150-3 line 1: 20 mm/s below 10 Hz, 30 at 30 Hz, 45 at 75 Hz, 50 above 100",
          pl_din4150(1, 5) == 20 && pl_din4150(1, 30) == 30 && pl_din4150(1, 75) == 45 &&
          pl_din4150(1, 150) == 50, "%g %g %g %g", pl_din4150(1, 5), pl_din4150(1, 30),
          pl_din4150(1, 75), pl_din4150(1, 150));
    CHECK("DIN 4150-3 line 2: 5, 10 at 30 Hz, 15 at 50 Hz, 20 at 100 Hz",
          pl_din4150(2, 9.9) == 5 && pl_din4150(2, 30) == 10 && pl_din4150(2, 50) == 15 &&
          pl_din4150(2, 100) == 20, "%g %g", pl_din4150(2, 30), pl_din4150(2, 100));
    CHECK("DIN 4150-3 line 3: 3, 5.5 at 30 Hz, 8 at 50 Hz, 10 at 100 Hz",
          pl_din4150(3, 1) == 3 && pl_din4150(3, 30) == 5.5 && pl_din4150(3, 50) == 8 &&
          pl_din4150(3, 100) == 10, "%g", pl_din4150(3, 30));
    {
        const double x[5] = {0, 5, 10, 15, 20}, p[5] = {8, 4, 2, 1, 0.5};
        const double bump[5] = {8, 1, 3, 0.5, 0.2};
        /* PPV 2 at 10 m, 1 at 15 m: 1.5 mm/s is crossed at 12.5 m */
        CHECK_REL("beyond: linear crossing between nodes", pl_beyond(x, p, 5, 1.5), 12.5, 1e-12);
        CHECK("beyond: a level never reached is 0 m", pl_beyond(x, p, 5, 10) == 0.0, "%g",
              pl_beyond(x, p, 5, 10));
        CHECK("beyond: a level still exceeded at the edge is NaN",
              isnan(pl_beyond(x, p, 5, 0.1)), "%g", pl_beyond(x, p, 5, 0.1));
        /* a curve that dips and rises again: the last exceedance counts */
        CHECK_REL("beyond: the farthest exceedance decides (non-monotonic curve)",
                  pl_beyond(x, bump, 5, 2.0), 10.0 + 5.0 * (2.0 - 3.0) / (0.5 - 3.0), 1e-12);
    }
    return check_exit();
}
