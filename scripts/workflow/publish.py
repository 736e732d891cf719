"""Writing a result whole or not at all: into a unique temporary beside it (created exclusively),
then renamed over the target, so that a failure leaves no half-file and no fixed temporary name
can meet a file of the user's."""
import os
import tempfile


def publish(path, write, mode="w"):
    """write(file) fills a unique temporary in path's folder, which then replaces path."""
    folder, name = os.path.split(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix=f".{name}.", suffix=".tmp", dir=folder)
    try:
        with os.fdopen(fd, mode, **({"newline": ""} if "b" not in mode else {})) as f:
            write(f)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def publish_figure(path, fig, **savefig):
    """A matplotlib figure, the same way (its format named, as the temporary's suffix is not)."""
    publish(path, lambda f: fig.savefig(f, format=os.path.splitext(path)[1][1:] or "png", **savefig), mode="wb")
