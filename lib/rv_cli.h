/*
 * rv_cli — the command line every railvib program shares (SPEC §4):
 * --help, --version, --set PATH=VALUE (repeatable), -o/--output FILE,
 * --progress/--no-progress, -q, --no-follow, plus options a program
 * declares itself.  Whatever a program prints about its input goes through
 * rv_cli_report and rv_cli_warn, which never pass a control character or a
 * terminal escape sequence from a file or an argument to the terminal.
 */
#ifndef RV_CLI_H
#define RV_CLI_H

#include <stddef.h>

#include "rv_err.h"
#include "rv_out.h"
#include "rv_tree.h"

#define RV_VERSION "0.1.0"

typedef struct rv_cli_opt {
    const char *name;    /* long name without "--" */
    int has_arg;         /* 1: takes a value, 0: a flag */
    const char **value;  /* out: the value (has_arg) */
    int *flag;           /* out: set to 1 (flags) */
} rv_cli_opt;

typedef struct rv_cli {
    const char *program;
    const char **positional;   /* the arguments that are not options */
    size_t n_positional;
    const char **sets;   /* the --set assignments in order (argv pointers) */
    size_t n_sets;
    const char *output;  /* -o, NULL = stdout */
    int progress;        /* RV_PROGRESS_* (rv_progress.h): a bar on a
                            terminal, else periodic lines; 0 none */
    int quiet;
    int no_follow;       /* --no-follow: outputs replace a link at their
                            name instead of writing through it */
    int lock_fd;         /* --lock FILE: held (flock, shared) until
                            rv_cli_free; -1 when none */
    int help, version;
} rv_cli;

/*
 * Parse argv.  extra lists the program's own options (NULL-terminated by a
 * zero name).  Usage errors are RV_EUSAGE.  cli->sets and cli->positional
 * must be freed with rv_cli_free.  --lock FILE takes a shared flock on FILE
 * (a sweep folder's lock, for the jobs `pipeline --emit-jobs` writes) for
 * the program's life; a pipeline holding it is RV_EIO.
 */
int rv_cli_parse(rv_cli *cli, const char *program, int argc, char **argv,
                 const rv_cli_opt *extra, rv_err *e);
void rv_cli_free(rv_cli *cli);

/*
 * Load the case file (following `base:`, rv_tree_load_based) and apply the
 * --set overrides in order (rv_schemas_set: an item of a list left at its
 * default can be set).  The whole case is then checked against every
 * stage's schema (rv_schemas_check), and bare numbers outside their key's
 * plausible range are warned about (rv_plausible), as is a sweep section
 * the program does not run.
 */
int rv_cli_load_case(const rv_cli *cli, const char *path, rv_tree **out,
                     rv_err *e);

/* Open an output the user named: rv_out_open, or with --no-follow
   rv_out_openat in the working folder (what the pipeline asks of the stages
   it runs in its run folders). */
int rv_cli_open_output(const rv_cli *cli, rv_out *o, const char *path, rv_err *e);

/* Print "program: message" to stderr (made safe for a terminal). */
void rv_cli_report(const char *program, const rv_err *e);

/* --help (the usage text) or --version (with the source revision the
   program was built from), printed: 1 when one was asked. */
int rv_cli_info(const rv_cli *cli, const char *program, const char *usage);

/*
 * A whole-number option's value: digits only, from lo to hi (hi = LONG_MAX:
 * no upper bound but the type's).  A sign, a space, a leading zero or a
 * number beyond a long is RV_EUSAGE naming the option, not a value strtol
 * would quietly bend.
 */
int rv_cli_whole(const char *option, const char *text, long lo, long hi, long *out,
                 rv_err *e);

/*
 * A program's end: the error reported (rc != RV_OK), stdout flushed (a
 * write error there is RV_EIO), cli freed; returns the exit code.
 */
int rv_cli_exit(rv_cli *cli, const char *program, int rc, const rv_err *e);

/* "PROGRAM: text" on stderr, made safe for a terminal (rv_esc_term);
   nothing with --quiet.  The one way programs speak besides errors. */
void rv_cli_say(const rv_cli *cli, const char *text);

/* Print a warning unless quiet (made safe for a terminal). */
void rv_cli_warn(const rv_cli *cli, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));

/* A warning about a value, at its place: "program: where: warning: ..."
   (where is "file:line:col"), unless quiet; made safe for a terminal. */
void rv_cli_warn_at(const rv_cli *cli, const char *where, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* A warning at the place of case node n, when the case file (the
   command's first positional) or a --set wrote it; a node a base file
   gave is a template's, and is not warned about.  Returns whether it
   warned. */
int rv_cli_warn_node(const rv_cli *cli, const rv_node *n, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

#endif
