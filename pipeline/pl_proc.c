/* posix_spawn_file_actions_addfchdir_np */
#define _GNU_SOURCE
#include "pl_proc.h"

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "rv_out.h"

extern char **environ;

/* More than -j's limit (256) plus gnuplot. */
#define MAX_CHILDREN 260

static volatile sig_atomic_t stop_signal;
static volatile sig_atomic_t child_pid[MAX_CHILDREN];

static const int forwarded[] = {SIGHUP, SIGINT, SIGTERM, SIGXCPU};
#define N_FORWARDED (sizeof forwarded / sizeof forwarded[0])

static void on_signal(int sig)
{
    int i, saved = errno;
    if (!stop_signal)
        stop_signal = sig;
    for (i = 0; i < MAX_CHILDREN; i++)
        if (child_pid[i] > 0)
            kill((pid_t)child_pid[i], sig);
    errno = saved;
}

void pl_proc_init(void)
{
    size_t k;
    for (k = 0; k < N_FORWARDED; k++) {
        struct sigaction old, sa;
        /* A signal the user ignores (nohup) stays ignored, for us and so
           for the programs we start. */
        if (sigaction(forwarded[k], NULL, &old) != 0 || old.sa_handler == SIG_IGN)
            continue;
        memset(&sa, 0, sizeof sa);
        sa.sa_handler = on_signal;
        sigemptyset(&sa.sa_mask);
        /* No SA_RESTART: a blocking wait returns, and the caller looks at
           pl_proc_stopped. */
        sa.sa_flags = 0;
        sigaction(forwarded[k], &sa, NULL);
    }
}

int pl_proc_stopped(void)
{
    return stop_signal;
}

void pl_proc_exit_if_stopped(void)
{
    int sig = stop_signal;
    struct sigaction sa;
    sigset_t set;
    if (!sig)
        return;
    rv_out_remove_pending();
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = SIG_DFL;
    sigemptyset(&sa.sa_mask);
    sigaction(sig, &sa, NULL);
    sigemptyset(&set);
    sigaddset(&set, sig);
    sigprocmask(SIG_UNBLOCK, &set, NULL);
    raise(sig);
    _exit(128 + sig);
}

static void block_forwarded(sigset_t *old)
{
    sigset_t set;
    size_t k;
    sigemptyset(&set);
    for (k = 0; k < N_FORWARDED; k++)
        sigaddset(&set, forwarded[k]);
    sigprocmask(SIG_BLOCK, &set, old);
}

/*
 * The absolute path of program (a name without a slash) in PATH, skipping
 * empty and relative entries: the child runs in another folder, where a
 * relative entry would name something else.  0 or an errno.
 */
static int find_program(const char *program, char *buf, size_t size)
{
    const char *path = getenv("PATH"), *p;
    if (!path || !*path)
        path = "/usr/local/bin:/usr/bin:/bin";
    for (p = path; *p;) {
        size_t len = strcspn(p, ":");
        if (len > 0 && p[0] == '/' && len + strlen(program) + 2 <= size) {
            struct stat st;
            snprintf(buf, size, "%.*s/%s", (int)len, p, program);
            if (stat(buf, &st) == 0 && S_ISREG(st.st_mode) && access(buf, X_OK) == 0)
                return 0;
        }
        p += len;
        if (*p == ':')
            p++;
    }
    return ENOENT;
}

int pl_proc_spawn(char *const *argv, int cwd_fd, const char *log, pid_t *pid, rv_err *e)
{
    posix_spawn_file_actions_t fa;
    posix_spawnattr_t attr;
    sigset_t old;
    char program[4096];
    int rc, i;
    if (stop_signal)
        return rv_fail(e, RV_EIO, "stopped by signal %d", (int)stop_signal);
    if (strchr(argv[0], '/'))
        snprintf(program, sizeof program, "%s", argv[0]);
    else if ((rc = find_program(argv[0], program, sizeof program)))
        return rv_fail(e, RV_EIO, "%s: cannot start: not found in PATH", argv[0]);
    posix_spawn_file_actions_init(&fa);
    posix_spawnattr_init(&attr);
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
    if (cwd_fd >= 0)
        posix_spawn_file_actions_addfchdir_np(&fa, cwd_fd);
    /* After the change of folder: the log is a name in it.  Never through
       a link, and never waiting on a FIFO put in its place. */
    posix_spawn_file_actions_addopen(&fa, 2, log ? log : "/dev/null",
                                     O_WRONLY | O_CREAT | O_APPEND | O_NOFOLLOW |
                                         O_NONBLOCK | O_NOCTTY, 0666);
    /* The signals stay blocked from here until the child is in the table,
       so none can come between its start and its forwarding; the child
       starts with the mask we had. */
    block_forwarded(&old);
    if (stop_signal) {
        sigprocmask(SIG_SETMASK, &old, NULL);
        posix_spawnattr_destroy(&attr);
        posix_spawn_file_actions_destroy(&fa);
        return rv_fail(e, RV_EIO, "stopped by signal %d", (int)stop_signal);
    }
    posix_spawnattr_setsigmask(&attr, &old);
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK);
    rc = posix_spawn(pid, program, &fa, &attr, argv, environ);
    if (rc == 0) {
        for (i = 0; i < MAX_CHILDREN && child_pid[i] > 0; i++)
            ;
        if (i < MAX_CHILDREN)
            child_pid[i] = (sig_atomic_t)*pid;
    }
    sigprocmask(SIG_SETMASK, &old, NULL);
    posix_spawnattr_destroy(&attr);
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0)
        return rv_fail(e, RV_EIO, "%s: cannot start: %s", argv[0], strerror(rc));
    return RV_OK;
}

/* Forget a child that has been waited for. */
static void forget(pid_t pid)
{
    int i;
    for (i = 0; i < MAX_CHILDREN; i++)
        if (child_pid[i] == (sig_atomic_t)pid)
            child_pid[i] = 0;
}

static int exit_code(int status)
{
    return WIFEXITED(status) ? WEXITSTATUS(status)
                             : WIFSIGNALED(status) ? 128 + WTERMSIG(status) : 128;
}

int pl_proc_wait(pid_t *pid, int *code)
{
    for (;;) {
        int status;
        pid_t p = waitpid(-1, &status, 0);
        if (p < 0 && errno == EINTR)
            continue;
        if (p < 0)
            return -1;
        forget(p);
        *pid = p;
        *code = exit_code(status);
        return 0;
    }
}

int pl_proc_wait_for(pid_t *pid, int *code, double seconds)
{
    /* Polled: a sleep of 20 ms between looks costs nothing beside a stage
       and needs no SIGCHLD handler beside the forwarding ones. */
    const struct timespec nap = {0, 20000000L};
    double waited = 0.0;
    for (;;) {
        int status;
        pid_t p = waitpid(-1, &status, WNOHANG);
        if (p < 0 && errno == EINTR)
            continue;
        if (p < 0)
            return -1;
        if (p > 0) {
            forget(p);
            *pid = p;
            *code = exit_code(status);
            return 0;
        }
        if (waited >= seconds)
            return 1;
        nanosleep(&nap, NULL);
        waited += 0.02;
    }
}

int pl_proc_run(char *const *argv, int cwd_fd, const char *log, int *code, rv_err *e)
{
    pid_t pid;
    int status, rc = pl_proc_spawn(argv, cwd_fd, log, &pid, e);
    if (rc)
        return rc;
    for (;;) {
        pid_t p = waitpid(pid, &status, 0);
        if (p < 0 && errno == EINTR)
            continue;
        forget(pid);
        if (p < 0)
            return rv_fail(e, RV_EIO, "waiting for %s: %s", argv[0], strerror(errno));
        *code = exit_code(status);
        return RV_OK;
    }
}
