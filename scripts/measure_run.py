#!/usr/bin/env python3
"""measure_run.py OUT LIMIT COMMAND...: run COMMAND (stdin, stdout and stderr
inherited), kill it after LIMIT seconds, and write one line to OUT:
"wall_s maxrss_kb cpu_pct". Exit status: COMMAND's, 128 + N if a signal N
ended it, 124 if the limit did (as timeout(1)).

Wall time is taken with a nanosecond clock from just before the process is
spawned to just after it is reaped (GNU time's %e rounds to 10 ms, which is the
whole run of a small mesh). Peak memory is GNU time's %M: COMMAND runs under
/usr/bin/time, whose own start (well under a millisecond) is in the wall time,
because a process forked from this Python would inherit Python's resident size
as its peak. CPU time (user + system, COMMAND included) comes from wait4.
"""
import os
import signal
import sys
import time


def main():
    if len(sys.argv) < 4:
        sys.exit("usage: measure_run.py OUT LIMIT COMMAND...")
    out, limit, cmd = sys.argv[1], float(sys.argv[2]), sys.argv[3:]
    timed_out = False
    pid = None

    def on_alarm(signum, frame):
        nonlocal timed_out
        timed_out = True
        if pid is not None:
            os.killpg(pid, signal.SIGKILL)

    signal.signal(signal.SIGALRM, on_alarm)
    mem_file = out + ".mem"
    t0 = time.perf_counter_ns()
    # A process group of its own: the limit kills COMMAND with GNU time.
    pid = os.posix_spawn("/usr/bin/time", ["/usr/bin/time", "-f", "%M", "-o", mem_file] + cmd, os.environ,
                         setpgroup=0)
    signal.setitimer(signal.ITIMER_REAL, limit)
    _, status, ru = os.wait4(pid, 0)
    wall = (time.perf_counter_ns() - t0) * 1e-9
    signal.setitimer(signal.ITIMER_REAL, 0)
    cpu = 100.0 * (ru.ru_utime + ru.ru_stime) / wall if wall > 0 else 0.0
    try:
        with open(mem_file) as f:
            lines = f.read().split()
        os.remove(mem_file)
        mem = lines[-1] if lines and lines[-1].isdigit() else ""
    except OSError:
        mem = ""
    with open(out, "w") as f:
        f.write(f"{wall:.6f} {mem} {cpu:.0f}\n")
    if timed_out:
        sys.exit(124)
    if os.WIFSIGNALED(status):
        sys.exit(128 + os.WTERMSIG(status))
    # GNU time exits with COMMAND's status, or 128 + N if a signal N ended it.
    sys.exit(os.WEXITSTATUS(status))


if __name__ == "__main__":
    main()
