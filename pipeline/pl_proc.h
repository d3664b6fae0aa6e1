/*
 * pl_proc — the programs the pipeline runs (its stages, gnuplot), and what
 * a signal to the pipeline does to them.
 *
 * A program is started from an argument vector (no shell) in a folder
 * given as an open descriptor: the child changes into it with fchdir, so
 * no path is resolved a second time and the program is handed plain names
 * (no folder name, however odd, reaches its command line).  Its stdin and
 * stdout are /dev/null and its stderr is appended to a log named in that
 * folder, opened without following a link.
 *
 * After pl_proc_init, SIGHUP, SIGINT, SIGTERM and SIGXCPU sent to the
 * pipeline (to its PID alone, as `kill` or a batch system does, or to its
 * process group, as Ctrl-C does) are forwarded to every program it is
 * running.  From then on pl_proc_stopped() is the signal: the pipeline
 * starts nothing new, waits for what is running, discards what it had
 * begun to write, and ends by pl_proc_exit_if_stopped, which dies of the
 * same signal (exit status 128 + n, as for the stages).  The table of
 * running programs is the one process-wide state, as a signal handler
 * can reach nothing else.
 */
#ifndef PL_PROC_H
#define PL_PROC_H

#include <sys/types.h>

#include "rv_err.h"

/* Install the signal handlers (once, before any program is started). */
void pl_proc_init(void);

/* The signal that asked the pipeline to stop, or 0. */
int pl_proc_stopped(void);

/* If a signal asked the pipeline to stop: remove every output temporary
   still open and die of that signal.  Returns otherwise. */
void pl_proc_exit_if_stopped(void);

/*
 * Start argv[0] (a path, or a name looked up in PATH's absolute entries)
 * with argv in folder cwd_fd, stderr appended to log (a name in that
 * folder, not a link or FIFO; NULL: /dev/null).  Refused once stopped.
 */
int pl_proc_spawn(char *const *argv, int cwd_fd, const char *log, pid_t *pid, rv_err *e);

/* Wait for any started program: its pid and exit code (128 + signal for
   one killed).  Returns 0, or -1 when none is running.  A signal to the
   pipeline does not interrupt it: its programs end of the forwarded
   signal and are waited for as usual. */
int pl_proc_wait(pid_t *pid, int *code);

/* pl_proc_wait, giving up after about `seconds`: 1 then (nothing ended),
   so that the caller can say how far it has got while a long program
   runs. */
int pl_proc_wait_for(pid_t *pid, int *code, double seconds);

/* Start and wait for one program (argv[0] looked up in PATH when it has no
   slash): its exit code in *code. */
int pl_proc_run(char *const *argv, int cwd_fd, const char *log, int *code, rv_err *e);

#endif
