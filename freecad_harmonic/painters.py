"""A figure process forked before the engine runs, so that matplotlib's import and
the drawing go on beside the engine's work."""
import os
import pickle
import signal


def _draw(draws):
    """Run the draws [(function of :mod:`.report.plots`, *args)], the first here and
    each other in a process forked from this one (matplotlib is imported already, so
    a fork costs milliseconds); returns 0 when every one succeeded."""
    from .report import plots
    forks = []
    for draw in draws[1:]:
        pid = os.fork()
        if pid == 0:
            code = 1
            try:
                getattr(plots, draw[0])(*draw[1:])
                code = 0
            finally:
                os._exit(code)
        forks.append(pid)
    code = 0
    try:
        getattr(plots, draws[0][0])(*draws[0][1:])
    except Exception:
        code = 1
    for pid in forks:
        if os.waitpid(pid, 0)[1] != 0:
            code = 1
    return code


class Painters:
    """Figures drawn by forked children that import matplotlib while this process
    computes (see docs/BENCHMARKS.md: one child beats drawing after the engine, and
    beats two children, on 2 cores). Each child waits on a pipe for the name of one
    pickled job, a list of draws [(function of :mod:`.report.plots`, *args, path)];
    once it has the job it forks one process per draw after the first (matplotlib
    already imported), so the figures are drawn side by side while this process
    writes its files; a pipe closed without a job (the run failed) makes it exit
    quietly. Without fork (not POSIX), or with FH_FIGURES_INLINE set, the draws run in
    this process, one after another."""

    def __init__(self, count):
        self.children = []
        if not hasattr(os, "fork") or os.environ.get("FH_FIGURES_INLINE"):  # the benchmark's comparison
            count = 0
        for _ in range(count):
            read, write = os.pipe()
            pid = os.fork()
            if pid == 0:  # the child: keep only its own pipe's reading end
                os.close(write)
                for _, other in self.children:
                    os.close(other)
                code = 1
                try:
                    signal.signal(signal.SIGINT, signal.SIG_DFL)
                    from .report import plots  # noqa: F401  (imported before the job arrives)
                    with os.fdopen(read, "rb") as fh:
                        where = fh.read().decode()
                    if where:
                        with open(where, "rb") as fh:
                            job = pickle.load(fh)
                        os.remove(where)
                        code = _draw(job)
                    else:  # no job: the run failed, nothing to draw
                        code = 0
                finally:
                    os._exit(code)
            os.close(read)
            self.children.append((pid, write))

    def send(self, jobs):
        """Hand the jobs to the children (or draw them here, without fork)."""
        self.jobs = jobs
        if not self.children:
            from .report import plots
            for job in jobs:
                for draw in job:
                    getattr(plots, draw[0])(*draw[1:])
            return
        for k, ((pid, write), job) in enumerate(zip(self.children, jobs)):
            # the job goes through a file beside the figure and only its name through
            # the pipe, so that this process never waits for a child still importing
            where = os.path.join(os.path.dirname(job[0][-1]), f".job-{k}.pickle")
            with open(where, "wb") as fh:
                pickle.dump(job, fh, protocol=pickle.HIGHEST_PROTOCOL)
            with os.fdopen(write, "wb") as fh:
                fh.write(where.encode())
            self.children[k] = (pid, None)  # closed: never close that number again

    def wait(self):
        """Wait for the children; OSError names the figures that failed."""
        failed = [draw[-1] for (pid, _), job in zip(self.children, self.jobs) if os.waitpid(pid, 0)[1] != 0
                  for draw in job]
        self.children = []
        if failed:
            raise OSError(f"could not draw {' or '.join(os.path.basename(p) for p in failed)}")

    def cancel(self):
        """End the children that got no job (a failed run); they write nothing."""
        for pid, write in self.children:
            if write is not None:
                os.close(write)
            os.waitpid(pid, 0)
        self.children = []
