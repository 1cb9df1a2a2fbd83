"""Figures written the way the C++ tools write every file (sim/io/text_io.hpp, AtomicFile): into
"<path>.tmp" under an exclusive flock, renamed over `path` once complete. A reader never sees half
a figure, and the next run tells a killed writer's temporary (no lock) from a live one's."""
import fcntl
import os


def save_figure(fig, path, **savefig_kwargs):
    """fig.savefig(path, **savefig_kwargs), atomically; the format follows path's extension."""
    tmp = path + ".tmp"
    fmt = os.path.splitext(path)[1].lstrip(".") or "png"
    while True:
        fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_CLOEXEC, 0o666)
        fcntl.flock(fd, fcntl.LOCK_EX)
        try:
            same = os.path.samestat(os.fstat(fd), os.stat(tmp))
        except FileNotFoundError:
            same = False
        if same:
            break
        os.close(fd)  # removed or renamed while it was opened: open it again
    with os.fdopen(fd, "wb") as f:  # closing releases the lock, after the rename
        try:
            f.truncate(0)
            fig.savefig(f, format=fmt, **savefig_kwargs)
            f.flush()
            os.replace(tmp, path)
        except BaseException:
            os.unlink(tmp)
            raise
