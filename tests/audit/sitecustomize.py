"""File and network audit of every Python process of a test run (PEP 578 audit hooks).

Put this folder first on ``PYTHONPATH`` and set ``FORKRIDE_AUDIT_LOG`` to a file: every Python
process started with that environment (Snakemake and each job it runs) appends one line per
event, tab-separated::

    pid  event  cwd  path  mode  write(0/1)

Events: ``open`` (built-in and ``os.open``), renames, removals, directory creation, links,
``shutil`` copies, ``urllib`` requests and socket connections. Opens made by C libraries (fonts,
for example) are not seen; every file a Python reader or fetcher opens is. Without
``FORKRIDE_AUDIT_LOG`` this module does nothing.
"""

import os
import sys

_LOG = os.environ.get("FORKRIDE_AUDIT_LOG")

_WRITE_FLAGS = os.O_WRONLY | os.O_RDWR | os.O_CREAT | os.O_TRUNC | os.O_APPEND
_PATH_EVENTS = {
    "os.remove": 0, "os.rmdir": 0, "os.mkdir": 0, "os.truncate": 0, "os.chmod": 0, "os.utime": 0,
    "shutil.rmtree": 0, "os.symlink": 1, "os.link": 1,
}
#: Events whose last argument is a directory file descriptor the path is relative to (or None/-1).
_DIR_FD_EVENTS = {"os.remove", "os.rmdir", "os.mkdir"}


def _text(value) -> str:
    if isinstance(value, bytes):
        value = value.decode("utf-8", "backslashreplace")
    return str(value).replace("\t", "\\t").replace("\n", "\\n")


def _install(log_path: str) -> None:
    fd = os.open(log_path, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o644)
    busy = []

    def emit(event, path, mode="", write=False):
        try:
            cwd = os.getcwd()
        except OSError:
            cwd = "?"
        line = "\t".join([str(os.getpid()), event, _text(cwd), _text(path), _text(mode), "1" if write else "0"])
        os.write(fd, (line + "\n").encode("utf-8", "backslashreplace"))

    def hook(event, args):
        if busy:
            return
        busy.append(1)
        try:
            if event == "open":
                path, mode, flags = (list(args) + [None, None, None])[:3]
                if isinstance(path, int) or path is None:
                    return
                if mode is not None:
                    write = any(ch in str(mode) for ch in "wax+")
                else:
                    write = bool((flags or 0) & _WRITE_FLAGS)
                emit("open", os.fspath(path), mode if mode is not None else f"flags={flags}", write)
            elif event == "os.rename":
                emit("os.rename", os.fspath(args[0]), "", True)
                emit("os.rename", os.fspath(args[1]), "", True)
            elif event in _PATH_EVENTS:
                path = os.fspath(args[_PATH_EVENTS[event]])
                dir_fd = args[-1] if event in _DIR_FD_EVENTS else None
                if isinstance(dir_fd, int) and dir_fd >= 0 and not os.path.isabs(path):
                    # shutil.rmtree removes by names relative to an open directory, not to the cwd
                    path = os.path.join(os.readlink(f"/proc/self/fd/{dir_fd}"), path)
                emit(event, path, "", True)
            elif event == "shutil.copyfile":
                emit("shutil.copyfile", os.fspath(args[0]), "read", False)
                emit("shutil.copyfile", os.fspath(args[1]), "write", True)
            elif event == "urllib.Request":
                emit("urllib.Request", args[0], str(args[3]) if len(args) > 3 else "", False)
            elif event == "socket.connect":
                emit("socket.connect", repr(args[1]), "", False)
            elif event == "socket.getaddrinfo":
                emit("socket.getaddrinfo", repr(args[0]), "", False)
        except Exception:  # an audit hook must never break the process it watches
            pass
        finally:
            busy.pop()

    sys.addaudithook(hook)


if _LOG:
    _install(_LOG)
