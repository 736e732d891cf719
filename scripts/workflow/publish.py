"""The campaign scripts' file rule, the programs' own (README, the file contract):

- a result is written whole or not at all: into a unique temporary beside it (created
  exclusively), then renamed over the target, so that a failure leaves no half-file, no fixed
  temporary name can meet a file of the user's, and a link at the target is replaced, never
  written through (publish);
- a file a campaign appends to (a run's .out, runs.txt) is opened without following a link
  (O_NOFOLLOW) and must be a regular file: a link planted there is refused, never written
  through (open_append, append_text);
- no file of a log another process is writing (it holds the writer's lock: the log, its sidecar,
  its checkpoints) is replaced (refuse_running_log_file), as tumble-analyze and tumble-render
  refuse it.
"""
import fcntl
import os
import re
import stat
import struct
import tempfile


class FileRuleError(Exception):
    """One line: PATH: REASON."""


def _locked_by_another(path):
    """Whether another process holds a writer's lock (tumble-sim's open-file-description lock) on
    the file path names (not following a link)."""
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NOFOLLOW | os.O_NONBLOCK | os.O_CLOEXEC)
    except OSError:
        return False
    try:
        # struct flock: l_type, l_whence (short), l_start, l_len (off_t), l_pid (int), padding.
        query = struct.pack("hhqqi4x", fcntl.F_RDLCK, os.SEEK_SET, 0, 0, 0)
        command = getattr(fcntl, "F_OFD_GETLK", 36)  # Linux's F_OFD_GETLK
        answer = fcntl.fcntl(fd, command, query)
        return struct.unpack("hhqqi4x", answer)[0] != fcntl.F_UNLCK
    except OSError:
        return False
    finally:
        os.close(fd)


def refuse_running_log_file(path):
    """FileRuleError when path is a file of a log that another process is writing now: the log
    itself, its sidecar (STEM.xmf of STEM.EXT) or one of its checkpoints (LOG.ckpt.STEP)."""
    if _locked_by_another(path):
        raise FileRuleError(f"{path}: is being written by another tumble-sim now (it holds the log's lock)")
    folder, name = os.path.split(path)
    m = re.match(r"^(.+)\.ckpt\.[0-9]+$", name)
    if m and _locked_by_another(os.path.join(folder, m.group(1))):
        raise FileRuleError(f"{path}: is a checkpoint of {m.group(1)}, which another tumble-sim is writing now")
    if name.endswith(".xmf"):
        stem = name[:-4]
        try:
            siblings = [n for n in os.listdir(folder or ".") if n == stem or (n.startswith(stem + ".") and "." not in n[len(stem) + 1:])]
        except OSError:
            siblings = []
        for log in siblings:
            if log != name and _locked_by_another(os.path.join(folder, log)):
                raise FileRuleError(f"{path}: is the XDMF sidecar of {log}, which another tumble-sim is writing now")


def publish(path, write, mode="w"):
    """write(file) fills a unique temporary in path's folder, which then replaces path."""
    folder, name = os.path.split(os.path.abspath(path))
    refuse_running_log_file(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{name}.", suffix=".tmp", dir=folder)
    try:
        with os.fdopen(fd, mode, **({"newline": ""} if "b" not in mode else {})) as f:
            write(f)
        os.chmod(tmp, 0o644)
        refuse_running_log_file(path)  # again, at the moment of replacing
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def publish_lines(path, lines):
    """A text file of lines (a run's heat variants for tumble-sim --variants-file, say), the same way."""
    publish(path, lambda f: f.write("".join(line + "\n" for line in lines)))


def publish_figure(path, fig, **savefig):
    """A matplotlib figure, the same way (its format named, as the temporary's suffix is not)."""
    publish(path, lambda f: fig.savefig(f, format=os.path.splitext(path)[1][1:] or "png", **savefig), mode="wb")


def open_append(path):
    """A descriptor open for appending to path (made when missing, mode 0644 less the umask),
    never through a link, and only to a regular file; FileRuleError otherwise."""
    try:
        st = os.lstat(path)
        if not stat.S_ISREG(st.st_mode) and not stat.S_ISLNK(st.st_mode):
            raise FileRuleError(f"{path}: is not a regular file; a campaign appends only to its own files")
    except FileNotFoundError:
        pass
    try:
        fd = os.open(path, os.O_WRONLY | os.O_APPEND | os.O_CREAT | os.O_NOFOLLOW | os.O_NONBLOCK | os.O_CLOEXEC, 0o644)
    except OSError as e:
        if os.path.islink(path):
            raise FileRuleError(f"{path}: is a symbolic link; a campaign never writes through one (remove it)")
        raise FileRuleError(f"{path}: cannot append ({e.strerror})")
    if not stat.S_ISREG(os.fstat(fd).st_mode):
        os.close(fd)
        raise FileRuleError(f"{path}: is not a regular file; a campaign appends only to its own files")
    os.set_blocking(fd, True)
    return fd


def append_text(path, text):
    """Appends text to path as open_append opens it."""
    fd = open_append(path)
    with os.fdopen(fd, "a") as f:
        f.write(text)
