"""What the side-by-side benchmarks share: the machine line they print first, and a
git repository's tree unpacked into a scratch folder (never a worktree here)."""
import io
import os
import platform
import subprocess
import tarfile
import time


def machine_line():
    """The machine, the interpreter, the time and the load, for the head of a run."""
    return (f"machine: {platform.node()} {platform.machine()}, {os.cpu_count()} cores, Python "
            f"{platform.python_version()}; {time.strftime('%Y-%m-%d %H:%M')}; load {os.getloadavg()[0]:.2f}")


def unpack(git, path, revision="HEAD"):
    """The tree of ``revision`` of the repository ``git`` (a git command prefix, e.g.
    ["git", "-C", folder]) into ``path``: ``git archive``, or file by file when some of
    its blobs are absent (a mirror that left out its largest files, videos and
    pictures: the code is what is run)."""
    os.makedirs(path)
    done = subprocess.run(git + ["archive", "--format=tar", revision], capture_output=True)
    if done.returncode == 0:
        with tarfile.open(fileobj=io.BytesIO(done.stdout)) as tar:
            tar.extractall(path)
        return path
    names = subprocess.run(git + ["ls-tree", "-r", "--name-only", "-z", revision], check=True,
                           capture_output=True).stdout.decode().split("\0")
    for name in filter(None, names):
        blob = subprocess.run(git + ["show", f"{revision}:{name}"], capture_output=True)
        if blob.returncode == 0:
            os.makedirs(os.path.dirname(os.path.join(path, name)), exist_ok=True)
            with open(os.path.join(path, name), "wb") as fh:
                fh.write(blob.stdout)
    return path
