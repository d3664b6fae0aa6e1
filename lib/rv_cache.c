#define _POSIX_C_SOURCE 200809L   /* getline */
#include "rv_cache.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

int rv_cache_line(FILE *f, const char *name, const char *made_by, const char *want,
                  char **value, size_t *line_no, rv_err *e)
{
    char *line = NULL;
    size_t cap = 0, len = strlen(want);
    ssize_t got = getline(&line, &cap, f);
    (*line_no)++;
    if (got <= 0 || strncmp(line, "# ", 2) != 0 || strncmp(line + 2, want, len) != 0 ||
        strncmp(line + 2 + len, ": ", 2) != 0 || line[got - 1] != '\n' ||
        strlen(line) != (size_t)got) {
        free(line);
        return rv_fail(e, RV_EINPUT, "%s:%zu: expected the header line '# %s: ...' of a "
                       "file made by %s", name, *line_no, want, made_by);
    }
    line[got - 1] = '\0';
    memmove(line, line + 4 + len, (size_t)got - 4 - len);
    *value = line;
    return RV_OK;
}

int rv_cache_num(FILE *f, const char *name, const char *made_by, const char *want,
                 int positive, double *v, size_t *line_no, rv_err *e)
{
    char *s, *end;
    int rc = rv_cache_line(f, name, made_by, want, &s, line_no, e);
    if (rc)
        return rc;
    *v = strtod(s, &end);
    if (end == s || *end || !isfinite(*v) || (positive ? !(*v > 0.0) : !(*v >= 0.0)))
        rc = rv_fail(e, RV_EINPUT, "%s:%zu: %s must be a %s number, not '%s'", name,
                     *line_no, want, positive ? "positive" : "non-negative", s);
    free(s);
    return rc;
}

int rv_cache_count(FILE *f, const char *name, const char *made_by, const char *want,
                   size_t *v, size_t *line_no, rv_err *e)
{
    double d;
    int rc = rv_cache_num(f, name, made_by, want, 0, &d, line_no, e);
    if (rc == RV_OK && (d != floor(d) || d > 1e12))
        rc = rv_fail(e, RV_EINPUT, "%s:%zu: %s must be a whole number", name, *line_no,
                     want);
    *v = rc == RV_OK ? (size_t)d : 0;
    return rc;
}

int rv_cache_data(FILE *f, const char *name, const char *made_by, size_t n_doubles,
                  size_t *line_no, rv_err *e)
{
    char *data = NULL;
    double one = 0.0;
    struct stat st;
    int rc = rv_cache_line(f, name, made_by, "data", &data, line_no, e);
    if (rc)
        return rc;
    if (strcmp(data, "binary") != 0)
        rc = rv_fail(e, RV_EINPUT, "%s:%zu: data must be 'binary'", name, *line_no);
    free(data);
    if (rc)
        return rc;
    if (fread(&one, sizeof one, 1, f) != 1)
        return rv_fail(e, RV_EINPUT, "%s: truncated after its header", name);
    if (one != 1.0)
        return rv_fail(e, RV_EINPUT, "%s: written on a machine of another byte order: "
                       "make it again here (%s)", name, made_by);
    /* Before anything is allocated for them: the promised doubles are
       there, no more and no fewer. */
    if (fstat(fileno(f), &st) == 0 && S_ISREG(st.st_mode)) {
        long at = ftell(f);
        if (at >= 0 && n_doubles <= ((size_t)-1) / sizeof(double) &&
            (unsigned long long)st.st_size - (unsigned long long)at !=
                (unsigned long long)n_doubles * sizeof(double))
            return rv_fail(e, RV_EINPUT, "%s: truncated or damaged: its header promises %zu "
                           "numbers, but the file holds %.0f; make it again (%s)",
                           name, n_doubles,
                           ((double)st.st_size - (double)at) / (double)sizeof(double),
                           made_by);
    }
    return RV_OK;
}

void rv_cache_data_write(FILE *f)
{
    const double one = 1.0;
    fputs("# data: binary\n", f);
    fwrite(&one, sizeof one, 1, f);
}

int rv_cache_read(FILE *f, const char *name, double *x, size_t n, rv_err *e)
{
    if (n && fread(x, sizeof *x, n, f) != n)
        return rv_fail(e, RV_EINPUT, "%s: truncated: fewer numbers than its header "
                       "promises", name);
    return RV_OK;
}

int rv_cache_read_alloc(FILE *f, const char *name, size_t n, double **x, rv_err *e)
{
    size_t have = 0, cap = 0;
    double *buf = NULL;
    *x = NULL;
    if (n > ((size_t)-1) / sizeof(double))
        return rv_fail(e, RV_EINPUT, "%s: its header promises more numbers than memory "
                       "can hold", name);
    while (have < n) {
        size_t want, got;
        if (have == cap) {
            size_t grown = cap ? 2 * cap : 65536;
            double *nb;
            if (grown > n)
                grown = n;
            if (!(nb = realloc(buf, grown * sizeof *nb))) {
                free(buf);
                return rv_fail(e, RV_EIO, "%s: out of memory for %zu numbers", name, n);
            }
            buf = nb;
            cap = grown;
        }
        want = cap - have;
        got = fread(buf + have, sizeof *buf, want, f);
        have += got;
        if (got < want) {
            free(buf);
            return rv_fail(e, RV_EINPUT, "%s: truncated: fewer numbers than its header "
                           "promises", name);
        }
    }
    *x = buf ? buf : malloc(sizeof *buf);
    if (!*x)
        return rv_fail(e, RV_EIO, "out of memory");
    return RV_OK;
}

int rv_cache_end(FILE *f, const char *name, rv_err *e)
{
    if (fgetc(f) != EOF)
        return rv_fail(e, RV_EINPUT, "%s: data after what its header promises", name);
    return RV_OK;
}

unsigned long long rv_cache_hash(const char *text)
{
    unsigned long long h = 1469598103934665603ULL;
    for (; *text; text++) {
        h ^= (unsigned char)*text;
        h *= 1099511628211ULL;
    }
    return h;
}
