#include "rv_record.h"

#include "rv_fmt.h"

void rv_record_header_num(FILE *f, const char *key, double v)
{
    char buf[RV_FMT_NUM];
    fprintf(f, "# %s: %s\n", key, rv_fmt_num(v, buf));
}

void rv_record_row(FILE *f, const double *x, size_t n)
{
    char buf[RV_FMT_NUM];
    size_t i;
    for (i = 0; i < n; i++) {
        fputs(rv_fmt_num(x[i], buf), f);
        fputc(i + 1 < n ? '\t' : '\n', f);
    }
}

int rv_record_write_load(FILE *f, const rv_load_header *h, const double *t,
                         const double *force, size_t n, rv_err *e)
{
    size_t i;
    fprintf(f, "# format: %s %d\n", RV_LOAD_FORMAT, RV_LOAD_VERSION);
    fprintf(f, "# case: %s\n", h->case_name);
    fprintf(f, "# sleeper: %ld\n", h->sleeper);
    rv_record_header_num(f, "spacing_m", h->spacing_m);
    rv_record_header_num(f, "peak_force_N", h->peak_force_N);
    rv_record_header_num(f, "peak_time_s", h->peak_time_s);
    rv_record_header_num(f, "peak_sleeper_displacement_m",
                         h->peak_sleeper_displacement_m);
    rv_record_header_num(f, "support_k_N_m", h->support_k_N_m);
    rv_record_header_num(f, "speed_m_s", h->speed_m_s);
    fputs("t_s\tforce_N\n", f);
    for (i = 0; i < n; i++) {
        const double row[2] = {t[i], force[i]};
        rv_record_row(f, row, 2);
    }
    (void)e; /* write errors are caught where the output is committed */
    return RV_OK;
}
