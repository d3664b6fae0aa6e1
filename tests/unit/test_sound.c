/*
 * pl_sound, the pipeline's reading of trackfreq's records and its fit of
 * the sound power against a swept path, against truths it does not
 * compute:
 *   - a record's columns found by name whatever their order, a column
 *     added at the end (as trackfreq may add) skipped, the header totals
 *     read to the last digit; a missing column or total refused with the
 *     file and line;
 *   - Lw_A = a + b·ln x through points made from known a and b, exact to
 *     round-off, the logarithmic family chosen when every x is positive and
 *     the linear one when not; with scatter, b the closed-form least
 *     squares slope on ln x;
 *   - the receptance's peak;
 *   - a sleeper velocity record's rows read by name, and each way it can
 *     be malformed (a missing column or count line, counts that disagree,
 *     a row out of order or missing, a negative velocity) refused with
 *     the file and, for a row, its line.
 */
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "pl_sound.h"

/* text as a stream to read */
static FILE *stream(const char *text)
{
    FILE *f = tmpfile();
    if (f) {
        fputs(text, f);
        rewind(f);
    }
    return f;
}

/* Read a sound power record from text into *p (freed first). */
static int read_power(const char *text, pl_sound *p, rv_err *e)
{
    FILE *f = stream(text);
    int rc;
    pl_sound_free(p);
    rv_err_clear(e);
    rc = f ? pl_sound_read_power(f, "p.tsv", p, e) : RV_EIO;
    if (f)
        fclose(f);
    return rc;
}

int main(void)
{
    pl_sound p;
    rv_err e;
    FILE *f;
    int rc;
    rv_err_clear(&e);
    memset(&p, 0, sizeof p);

    /* 1. Columns by name: Lw_dB before f_c_Hz, a later column at the end. */
    rc = read_power("# format: railvib-sleeper-power 1\n# Lw_A_dB: 86.29157574263041\n"
               "# Lw_ref_A_dB: 87.98399832713264\n# bands: 2\n"
               "Lw_dB\tsigma\tf_c_Hz\tforce_rms_N\trail_velocity_rms_m_s\n"
               "79.5\t0.1\t80\t805.5\t1e-3\n80.25\t0.2\t100\t512\t2e-3\n", &p, &e);
    CHECK("sound: a sleeper-power record read by its columns' names", rc == RV_OK &&
          p.n_bands == 2 && p.f_c[0] == 80 && p.f_c[1] == 100 && p.lw[0] == 79.5 &&
          p.lw[1] == 80.25 && p.force[0] == 805.5 && p.force[1] == 512,
          "rc %d (%s), %zu bands", rc, e.msg, p.n_bands);
    CHECK("sound: the record's # Lw_A_dB: and # Lw_ref_A_dB: to the last digit",
          rc == RV_OK && p.lw_a_dB == 86.29157574263041 && p.lw_ref_a_dB == 87.98399832713264,
          "%.17g %.17g", p.lw_a_dB, p.lw_ref_a_dB);
    CHECK("sound: the format lines known", pl_sound_kind("# format: railvib-sleeper-power 1\n") == 1 &&
          pl_sound_kind("# format: railvib-receptance 1\n") == 2 &&
          pl_sound_kind("# format: railvib-load 1\n") == 0, "kinds");

    /* 2. The receptance's peak: the largest magnitude, at its frequency. */
    f = stream("# format: railvib-receptance 1\nf_Hz\tphase_rad\tabs_m_N\tseat_abs_m_N\n"
               "20\t-0.3\t9e-9\t1\n105\t-0.7\t1.1e-8\t9\n268\t-1\t9.4e-9\t2\n");
    rc = f ? pl_sound_read_receptance(f, "r.tsv", &p, &e) : RV_EIO;
    if (f)
        fclose(f);
    {
        double fp, ap;
        pl_sound_peak(&p, &fp, &ap);
        CHECK("sound: the receptance's peak (105 Hz, 1.1e-8 m/N), other columns ignored",
              rc == RV_OK && p.n_freq == 3 && fp == 105 && ap == 1.1e-8 && p.rec_phase[1] == -0.7,
              "rc %d (%s): %g Hz %g", rc, e.msg, fp, ap);
    }
    pl_sound_free(&p);

    /* 3. Refusals name the file and line. */
    rc = read_power("# format: railvib-sleeper-power 1\n# Lw_A_dB: 80\n# Lw_ref_A_dB: 81\n"
               "f_c_Hz\tforce_rms_N\n80\t1\n", &p, &e);
    CHECK("sound: a record without Lw_dB refused with its place", rc == RV_EINPUT &&
          strstr(e.msg, "p.tsv:4: no column Lw_dB"), "rc %d: %s", rc, e.msg);
    rc = read_power("# format: railvib-sleeper-power 1\n# Lw_ref_A_dB: 81\n"
               "f_c_Hz\tLw_dB\tforce_rms_N\n80\t70\t1\n", &p, &e);
    CHECK("sound: a record without # Lw_A_dB: refused", rc == RV_EINPUT &&
          strstr(e.msg, "no # Lw_A_dB: line"), "rc %d: %s", rc, e.msg);
    rc = read_power("# format: railvib-sleeper-power 1\n# Lw_A_dB: 80\n# Lw_ref_A_dB: 81\n"
               "f_c_Hz\tLw_dB\tforce_rms_N\n80\tinf\t1\n", &p, &e);
    CHECK("sound: a value that is not a finite number refused with its line", rc == RV_EINPUT &&
          strstr(e.msg, "p.tsv:5: Lw_dB is not a finite number"), "rc %d: %s", rc, e.msg);
    pl_sound_free(&p);

    /* 4. The sleeper velocity record: read by name, then each refusal. */
    {
        static const char head[] = "# format: railvib-sleeper-velocity 1\n# bands: 2\n"
                                   "# nodes: 2\n";
        static const struct {
            const char *rest, *want, *what;
        } bad[] = {
            {"# rows: 4\nf_c_Hz\tv_rms_m_s\n80\t1\n", "s.tsv:5: no column x_m", "no x_m column"},
            {"f_c_Hz\tx_m\tv_rms_m_s\n80\t0\t1\n", "s.tsv: no # rows: line", "no # rows: line"},
            {"# rows: 3\nf_c_Hz\tx_m\tv_rms_m_s\n80\t0\t1\n80\t1\t1\n100\t0\t1\n",
             "do not agree", "# rows: other than bands × nodes"},
            {"# rows: 4\nf_c_Hz\tx_m\tv_rms_m_s\n80\t0\t1\n80\t1\t1\n100\t0\t1\n",
             "s.tsv:8: 3 rows, but # rows: says 4", "a row missing"},
            {"# rows: 4\nf_c_Hz\tx_m\tv_rms_m_s\n80\t0\t1\n80\t1\t-1\n100\t0\t1\n"
             "100\t1\t1\n", "s.tsv:7: v_rms_m_s is negative", "a negative velocity"},
            {"# rows: 4\nf_c_Hz\tx_m\tv_rms_m_s\n80\t1\t1\n80\t0\t1\n100\t0\t1\n"
             "100\t1\t1\n", "s.tsv:7: x_m does not increase", "nodes out of order"},
            {"# rows: 4\nf_c_Hz\tx_m\tv_rms_m_s\n80\t0\t1\n80\t1\t1\n100\t0\t1\n"
             "100\t0.5\t1\n", "s.tsv:9: x_m differs from the first band's", "other nodes in a band"},
            {"# rows: 4\nf_c_Hz\tx_m\tv_rms_m_s\n80\t0\t1\n100\t1\t1\n100\t0\t1\n"
             "100\t1\t1\n", "s.tsv:7: f_c_Hz differs from its band's", "a band cut short"},
            {"# rows: 4\nf_c_Hz\tx_m\tv_rms_m_s\n80\t0\t1\n80\t1\t1\n63\t0\t1\n"
             "63\t1\t1\n", "s.tsv:8: f_c_Hz does not increase", "bands out of order"},
            {"# rows: 4\nf_c_Hz\tx_m\tv_rms_m_s\n80\t-0.5\t1\n80\t1\t1\n100\t-0.5\t1\n"
             "100\t1\t1\n", "s.tsv:6: x_m is below 0", "a node below x = 0"},
            {"# rows: 4\nf_c_Hz\tx_m\tv_rms_m_s\n80\t0\t1\n80\t1\tnan\n100\t0\t1\n"
             "100\t1\t1\n", "s.tsv:7: v_rms_m_s is not a finite number", "a NaN velocity"},
        };
        char text[512], name[160];
        size_t k;
        snprintf(text, sizeof text, "%s# rows: 4\nv_rms_m_s\tx_m\tf_c_Hz\textra\n"
                 "1.5e-3\t0\t80\t9\n2.5e-3\t1.25\t80\t9\n1e-3\t0\t100\t9\n"
                 "0\t1.25\t100\t9\n", head);
        f = stream(text);
        rc = f ? pl_sound_read_sleeper(f, "s.tsv", &p, &e) : RV_EIO;
        if (f)
            fclose(f);
        CHECK("sound: a sleeper velocity record read by its columns' names, a later column "
              "skipped", rc == RV_OK && p.n_along == 4 && p.n_nodes == 2 && p.al_f[1] == 80 &&
              p.al_f[2] == 100 && p.al_x[1] == 1.25 && p.al_v[0] == 1.5e-3 && p.al_v[3] == 0 &&
              pl_sound_kind("# format: railvib-sleeper-velocity 1\n") == 3,
              "rc %d (%s), %zu rows", rc, e.msg, p.n_along);
        pl_sound_free(&p);
        for (k = 0; k < sizeof bad / sizeof bad[0]; k++) {
            snprintf(text, sizeof text, "%s%s", head, bad[k].rest);
            rv_err_clear(&e);
            f = stream(text);
            rc = f ? pl_sound_read_sleeper(f, "s.tsv", &p, &e) : RV_EIO;
            if (f)
                fclose(f);
            snprintf(name, sizeof name, "sound: a sleeper velocity record with %s refused with "
                     "its place", bad[k].what);
            CHECK(name, rc == RV_EINPUT && strstr(e.msg, bad[k].want) && !p.al_f &&
                  !p.n_along, "rc %d: %s (want %s)", rc, e.msg, bad[k].want);
            pl_sound_free(&p);
        }
    }

    /* 5. The fit: exact points of a + b ln x, then scatter. */
    {
        const double x[] = {40, 80, 160, 320}, a = 48.3, b = 7.4;
        const double noise[] = {0.3, -0.2, -0.25, 0.15};
        double y[4], u[4], su = 0, sy = 0, suu = 0, suy = 0, slope;
        pl_fit fits[PL_N_MODELS];
        size_t i;
        for (i = 0; i < 4; i++)
            y[i] = a + b * log(x[i]);
        rc = pl_sound_fit(x, y, 4, -1, fits, &e);
        CHECK("sound: Lw_A = a + b ln x through exact points (1e-12), logarithmic the family",
              rc == RV_OK && fits[PL_LOGARITHMIC].best && !fits[PL_LINEAR].best &&
              fabs(fits[PL_LOGARITHMIC].par[1] - b) < 1e-12 * b &&
              fabs(fits[PL_LOGARITHMIC].par[0] - a) < 1e-12 * a,
              "rc %d: a %.15g b %.15g", rc, fits[PL_LOGARITHMIC].par[0],
              fits[PL_LOGARITHMIC].par[1]);
        for (i = 0; i < 4; i++) {
            y[i] += noise[i];
            u[i] = log(x[i]);
            su += u[i];
            sy += y[i];
            suu += u[i] * u[i];
            suy += u[i] * y[i];
        }
        slope = (4 * suy - su * sy) / (4 * suu - su * su);
        rc = pl_sound_fit(x, y, 4, -1, fits, &e);
        CHECK_REL("sound: with scatter, b the closed-form least-squares slope on ln x",
                  rc == RV_OK ? fits[PL_LOGARITHMIC].par[1] : NAN, slope, 1e-12);
        {
            const double xn[] = {-1, 0, 1, 2};
            rc = pl_sound_fit(xn, y, 4, -1, fits, &e);
            CHECK("sound: a path with x <= 0 is fitted linear", rc == RV_OK &&
                  fits[PL_LINEAR].best && !fits[PL_LOGARITHMIC].ok, "rc %d", rc);
        }
    }
    return check_exit();
}
