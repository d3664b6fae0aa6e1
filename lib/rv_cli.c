#include "rv_cli.h"

#include <dlfcn.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include "rv_esc.h"
#include "rv_plausible.h"
#include "rv_schemas.h"
#include "rv_progress.h"
#include "rv_units.h"

/* OpenBLAS, when it is the BLAS, would start threads for every tiny solve;
   railvib parallelizes over runs instead, and one thread keeps results
   bit-identical whatever the machine.  Looked up at run time: Debian's
   libblas.so.3 is OpenBLAS's only through the alternatives, and then the
   function lives in the libopenblas.so.0 it loads — a weak reference
   would be bound to nothing when the program is linked (measured: it
   was, and OpenBLAS ran two threads that spun in sched_yield). */
static void blas_single_thread(void)
{
    void (*set)(int);
    *(void **)&set = dlsym(RTLD_DEFAULT, "openblas_set_num_threads");
    if (set)
        set(1);
}

/* The options a command line has given a value, by destination (-o and
   --output are one), so that a second one is refused, not silently taken. */
typedef struct taken {
    const char **slot[64];
    const char *name[64];
    size_t n;
} taken;

static int take_arg(int argc, char **argv, int *k, const char *inline_val,
                    const char *name, const char **out, taken *t, rv_err *e)
{
    const char *v;
    size_t i;
    if (inline_val) {
        v = inline_val;
    } else {
        if (*k + 1 >= argc)
            return rv_fail(e, RV_EUSAGE, "option %s needs a value", name);
        v = argv[++*k];
    }
    /* An empty word is a shell variable that was not set: said now, not
       after the run. */
    if (!*v)
        return rv_fail(e, RV_EUSAGE, "option %s needs a value, got an empty one (\"\")", name);
    for (i = 0; i < t->n; i++)
        if (t->slot[i] == out)
            return rv_fail(e, RV_EUSAGE, "option %s given twice (%s \"%s\", then %s \"%s\"): "
                           "give it once", name, t->name[i], *out, name, v);
    if (t->n < sizeof t->slot / sizeof t->slot[0]) {
        t->slot[t->n] = out;
        t->name[t->n++] = name;
    }
    *out = v;
    return RV_OK;
}

/* A word after --set PATH=NUMBER that is a unit ("MN/m", "km/h") and no
   file: the shell split an unquoted value. */
static int split_value(const char *set, const char *next)
{
    const char *eq = set ? strchr(set, '=') : NULL;
    double v, factor;
    rv_dim dim;
    char why[64];
    return eq && next && next[0] != '-' && rv_parse_number(eq + 1, &v) == 0 &&
           rv_unit_parse(next, &factor, &dim, why, sizeof why) == 0 && access(next, F_OK) != 0;
}

/* --lock FILE: a shared flock, so that no pipeline works on the folder
   while this job runs; the file must be there (the pipeline made it). */
static int take_lock(rv_cli *cli, const char *path, rv_err *e)
{
    struct stat st;
    int fd = open(path, O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
    if (fd < 0)
        return rv_fail(e, RV_EIO, "--lock %s: cannot open: %s", path, strerror(errno));
    if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        close(fd);
        return rv_fail(e, RV_EIO, "--lock %s: not a regular file", path);
    }
    if (flock(fd, LOCK_SH | LOCK_NB) != 0) {
        int err = errno;
        char pid[32];
        ssize_t got = pread(fd, pid, sizeof pid - 1, 0);
        close(fd);
        pid[got > 0 ? got : 0] = '\0';
        pid[strcspn(pid, "\n")] = '\0';
        return err == EWOULDBLOCK
                   ? rv_fail(e, RV_EIO, "--lock %s: the sweep folder is in use by a "
                             "pipeline (PID %s): run this job when it has finished",
                             path, *pid ? pid : "unknown")
                   : rv_fail(e, RV_EIO, "--lock %s: cannot lock: %s", path, strerror(err));
    }
    cli->lock_fd = fd;
    return RV_OK;
}

int rv_cli_parse(rv_cli *cli, const char *program, int argc, char **argv,
                 const rv_cli_opt *extra, rv_err *e)
{
    int k, explicit_progress = -1, rc, options_done = 0;
    const char *lock = NULL;
    taken t;
    t.n = 0;
    memset(cli, 0, sizeof *cli);
    cli->program = program;
    cli->lock_fd = -1;
    cli->sets = calloc((size_t)argc + 1, sizeof *cli->sets);
    cli->positional = calloc((size_t)argc + 1, sizeof *cli->positional);
    if (!cli->sets || !cli->positional)
        return rv_fail(e, RV_EIO, "out of memory");
    /* A closed pipe must be an I/O error we report, not a silent death. */
    signal(SIGPIPE, SIG_IGN);
    blas_single_thread();
    for (k = 1; k < argc; k++) {
        const char *a = argv[k], *val = NULL, *eq;
        char name[64];
        size_t j;
        if (options_done || a[0] != '-' || strcmp(a, "-") == 0) {
            cli->positional[cli->n_positional++] = a;
            continue;
        }
        if (strcmp(a, "--") == 0) {
            options_done = 1;
            continue;
        }
        if (strcmp(a, "-o") == 0) {
            if ((rc = take_arg(argc, argv, &k, NULL, "-o", &cli->output, &t, e)))
                return rc;
            continue;
        }
        if (strcmp(a, "-q") == 0) {
            cli->quiet = 1;
            continue;
        }
        if (strcmp(a, "-h") == 0) {
            cli->help = 1;
            continue;
        }
        if (a[1] != '-')
            return rv_fail(e, RV_EUSAGE, "unknown option \"%s\" (see --help)", a);
        eq = strchr(a, '=');
        snprintf(name, sizeof name, "%.*s", (int)(eq ? eq - a : (long)strlen(a)), a);
        if (eq)
            val = eq + 1;
        if (strcmp(name, "--help") == 0) {
            cli->help = 1;
        } else if (strcmp(name, "--version") == 0) {
            cli->version = 1;
        } else if (strcmp(name, "--quiet") == 0) {
            cli->quiet = 1;
        } else if (strcmp(name, "--no-follow") == 0) {
            cli->no_follow = 1;
        } else if (strcmp(name, "--lock") == 0) {
            if ((rc = take_arg(argc, argv, &k, val, "--lock", &lock, &t, e)))
                return rc;
        } else if (strcmp(name, "--progress") == 0) {
            explicit_progress = 1;
        } else if (strcmp(name, "--no-progress") == 0) {
            explicit_progress = 0;
        } else if (strcmp(name, "--output") == 0) {
            if ((rc = take_arg(argc, argv, &k, val, "--output", &cli->output, &t, e)))
                return rc;
        } else if (strcmp(name, "--set") == 0) {
            /* --set takes the whole next word: PATH=VALUE (repeatable). */
            if (!val) {
                if (k + 1 >= argc)
                    return rv_fail(e, RV_EUSAGE, "option %s needs a value", name);
                val = argv[++k];
            }
            if (k + 1 < argc && split_value(val, argv[k + 1]))
                return rv_fail(e, RV_EUSAGE, "--set %s %s: \"%s\" looks like the rest of the "
                               "value, split off by the shell: quote the whole assignment, "
                               "--set '%s %s'", val, argv[k + 1], argv[k + 1], val, argv[k + 1]);
            cli->sets[cli->n_sets++] = val;
        } else {
            for (j = 0; extra && extra[j].name; j++)
                if (strcmp(name + 2, extra[j].name) == 0)
                    break;
            if (!extra || !extra[j].name)
                return rv_fail(e, RV_EUSAGE, "unknown option \"%s\" (see --help)",
                               name);
            if (extra[j].has_arg) {
                if ((rc = take_arg(argc, argv, &k, val, name, extra[j].value, &t, e)))
                    return rc;
            } else {
                if (val)
                    return rv_fail(e, RV_EUSAGE, "option %s takes no value", name);
                *extra[j].flag = 1;
            }
        }
    }
    if (lock && (rc = take_lock(cli, lock, e)))
        return rc;
    /* A bar on a terminal; elsewhere (a log, CI, `| tee`) a line every
       10 s, as a bar's carriage returns would garble a log and silence
       there looks like a hang.  --quiet silences it unless --progress. */
    cli->progress = explicit_progress == 0 || (cli->quiet && explicit_progress < 0)
                        ? RV_PROGRESS_OFF
                    : isatty(STDERR_FILENO) ? RV_PROGRESS_BAR : RV_PROGRESS_LINES;
    return RV_OK;
}

void rv_cli_free(rv_cli *cli)
{
    if (!cli)
        return;
    if (cli->lock_fd >= 0)
        close(cli->lock_fd);
    cli->lock_fd = -1;
    free(cli->sets);
    free(cli->positional);
    cli->sets = NULL;
    cli->positional = NULL;
    cli->n_positional = 0;
    cli->n_sets = 0;
}

/* rv_plausible's warnings, through rv_cli_warn_at. */
static void warn_at(void *ctx, const char *where, const char *msg)
{
    rv_cli_warn_at(ctx, where, "%s", msg);
}

int rv_cli_load_case(const rv_cli *cli, const char *path, rv_tree **out,
                     rv_err *e)
{
    size_t i;
    /* A case on top of `base: FILE` (a sweep file's, or a base's own) reads
       as the merged case, as the pipeline reads it. */
    int rc = rv_tree_load_based(path, out, e);
    for (i = 0; rc == RV_OK && i < cli->n_sets; i++)
        rc = rv_schemas_set(*out, cli->sets[i], e);
    /* Every stage's keys, not only this program's: a typo in a section the
       next stage reads is found now, with that stage's message. */
    if (rc == RV_OK)
        rc = rv_schemas_check(*out, e);
    if (rc != RV_OK) {
        rv_tree_free(out);
        return rc;
    }
    if (!cli->quiet) {
        const rv_node *sw = rv_tree_get(*out, "sweep");
        rv_plausible_scan(*out, warn_at, (void *)cli);
        if (sw) {
            char where[512], msg[600];
            snprintf(msg, sizeof msg, "sweep: %s runs the case once, without its sweep "
                     "(the pipeline runs a sweep: pipeline %s -o DIR)", cli->program, path);
            rv_cli_warn_at(cli, rv_node_where(sw, where, sizeof where), "%s", msg);
        }
    }
    return RV_OK;
}

int rv_cli_open_output(const rv_cli *cli, rv_out *o, const char *path, rv_err *e)
{
    return cli->no_follow ? rv_out_openat(o, AT_FDCWD, path, e) : rv_out_open(o, path, e);
}

void rv_cli_report(const char *program, const rv_err *e)
{
    /* An escaped byte takes up to four: room for a whole message. */
    char safe[4 * RV_ERR_MSG];
    rv_esc_term(e->msg[0] ? e->msg : "failed", safe, sizeof safe);
    fprintf(stderr, "%s: %s\n", program, safe);
}

void rv_cli_say(const rv_cli *cli, const char *text)
{
    char safe[8 * RV_ERR_MSG];
    if (cli->quiet)
        return;
    rv_esc_term(text, safe, sizeof safe);
    fprintf(stderr, "%s: %s\n", cli->program, safe);
}

void rv_cli_warn(const rv_cli *cli, const char *fmt, ...)
{
    char msg[RV_ERR_MSG], line[RV_ERR_MSG + 16];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    snprintf(line, sizeof line, "warning: %s", msg);
    rv_cli_say(cli, line);
}

void rv_cli_warn_at(const rv_cli *cli, const char *where, const char *fmt, ...)
{
    char msg[RV_ERR_MSG], line[2 * RV_ERR_MSG];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    snprintf(line, sizeof line, "%s: warning: %s", where, msg);
    rv_cli_say(cli, line);
}

int rv_cli_warn_node(const rv_cli *cli, const rv_node *n, const char *fmt, ...)
{
    char msg[RV_ERR_MSG], where[600];
    va_list ap;
    if (!n || (n->origin && cli->n_positional > 0 &&
               strcmp(n->origin, cli->positional[0]) != 0 && strncmp(n->origin, "--set", 5) != 0))
        return 0;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    snprintf(where, sizeof where, "%s:%d:%d", n->origin ? n->origin : "case", n->line, n->col);
    rv_cli_warn_at(cli, where, "%s", msg);
    return 1;
}

/* The source revision the Makefile found (git describe at build time),
   empty for a tree without its history (a tarball): said so, not guessed. */
#ifndef RV_REVISION
#define RV_REVISION ""
#endif

int rv_cli_info(const rv_cli *cli, const char *program, const char *usage)
{
    if (cli->help)
        fputs(usage, stdout);
    else if (cli->version)
        printf("%s (railvib) %s (%s%s)\n", program, RV_VERSION,
               RV_REVISION[0] ? "revision " : "unknown revision", RV_REVISION);
    return cli->help || cli->version;
}

int rv_cli_whole(const char *option, const char *text, long lo, long hi, long *out,
                 rv_err *e)
{
    char range[96], note[64] = "";
    const char *p;
    long v = 0;
    int over = 0;
    if (hi == LONG_MAX)
        snprintf(range, sizeof range, ">= %ld", lo);
    else
        snprintf(range, sizeof range, "from %ld to %ld", lo, hi);
    /* Digits alone: strtol would take " 5", "+5" and "5 " too, and clamp
       99999999999999999999 to LONG_MAX without a word. */
    for (p = text; *p >= '0' && *p <= '9'; p++) {
        if (v > (LONG_MAX - (*p - '0')) / 10)
            over = 1;
        else
            v = 10 * v + (*p - '0');
    }
    if (p == text || *p)
        return rv_fail(e, RV_EUSAGE, "%s needs a whole number %s, got \"%s\"", option, range,
                       text);
    if (over)
        snprintf(note, sizeof note, " (too large: at most %ld)", hi);
    else if (text[0] == '0' && text[1])
        snprintf(note, sizeof note, " (write it without leading zeros: %ld)", v);
    if (over || *note || v < lo || v > hi)
        return rv_fail(e, RV_EUSAGE, "%s needs a whole number %s, got \"%s\"%s", option,
                       range, text, note);
    *out = v;
    return RV_OK;
}

int rv_cli_exit(rv_cli *cli, const char *program, int rc, const rv_err *e)
{
    if (rc != RV_OK)
        rv_cli_report(program, e);
    if (rc == RV_OK && (fflush(stdout) != 0 || ferror(stdout))) {
        fprintf(stderr, "%s: stdout: write error: %s\n", program, strerror(errno));
        rc = RV_EIO;
    }
    rv_cli_free(cli);
    return rc;
}
