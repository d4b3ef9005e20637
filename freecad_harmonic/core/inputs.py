"""Reading the files a user gives: bounded, and every odd case in one line.

Every input file is read through :func:`read_bytes` with a size limit (a design file
LIMITS["config"], a tooth outline LIMITS["outline"], a DXF LIMITS["dxf"] bytes): a
folder, a FIFO or device (``/dev/zero``), a symbolic-link loop, a missing file and a
file over its limit are refused before anything is read past the limit. JSON goes
through :func:`parse_json`: duplicate keys and nesting deeper than the parser allows
are refused rather than taken silently or as a traceback.
"""
import errno
import json
import os
import stat

from .errors import DesignError

#: the largest file (bytes) read as a design, a tooth outline (CSV/JSON) and a DXF
LIMITS = {"config": 16 * 2 ** 20, "outline": 16 * 2 ** 20, "dxf": 64 * 2 ** 20}


def check_file(path, key, kind):
    """Refuse (DesignError naming ``key``) a path that is not a regular file of at most
    LIMITS[kind] bytes; returns its size."""
    try:
        info = os.stat(path)
    except OSError as exc:
        if exc.errno == errno.ELOOP:
            raise DesignError(key, f"{path}: a loop of symbolic links, not a file") from None
        if exc.errno in (errno.ENOENT, errno.ENOTDIR):
            raise DesignError(key, f"no such file: {path}") from None
        raise DesignError(key, f"cannot read {path}: {exc.strerror}") from None
    if stat.S_ISDIR(info.st_mode):
        raise DesignError(key, f"{path} is a folder, not a file")
    if not stat.S_ISREG(info.st_mode):
        raise DesignError(key, f"{path} is not a regular file (a FIFO, socket or device cannot be read as a "
                          "design or an outline)")
    if info.st_size > LIMITS[kind]:
        raise DesignError(key, f"{path} is {info.st_size / 2 ** 20:.1f} MB: allowed at most "
                          f"{LIMITS[kind] / 2 ** 20:g} MB for a {'design file' if kind == 'config' else kind}")
    return info.st_size


def read_bytes(path, key, kind):
    """The bytes of a checked file (:func:`check_file`), at most LIMITS[kind] + 1 read."""
    check_file(path, key, kind)
    try:
        with open(path, "rb") as fh:
            data = fh.read(LIMITS[kind] + 1)
    except OSError as exc:
        raise DesignError(key, f"cannot read {path}: {exc.strerror}") from None
    if len(data) > LIMITS[kind]:
        raise DesignError(key, f"{path} grew past {LIMITS[kind] / 2 ** 20:g} MB while it was read")
    return data


def _no_duplicates(pairs):
    out = {}
    for k, v in pairs:
        if k in out:
            raise _Duplicate(k)
        out[k] = v
    return out


class _Duplicate(ValueError):
    pass


def parse_json(text, key, path):
    """The value of a JSON text; one line for invalid JSON, a duplicate key (which
    JSON parsers otherwise resolve by taking the last) and too deep a nesting."""
    try:
        return json.loads(text, object_pairs_hook=_no_duplicates)
    except _Duplicate as exc:
        raise DesignError(key, f"{path}: the key {exc.args[0]!r} is given twice in one object") from None
    except json.JSONDecodeError as exc:
        raise DesignError(key, f"{path} is not valid JSON: {exc.msg} at line {exc.lineno} column {exc.colno}") \
            from None
    except RecursionError:
        raise DesignError(key, f"{path}: JSON nested too deeply (a design is at most a few levels deep)") from None
