"""Who is sweeping an output folder: a running sweep, or the lock a dead one left.

Snakemake locks the folder it works in (``.snakemake/locks``) and removes the
lock when it ends; a sweep killed with ``kill -9`` (or a machine that went
down) leaves it, and the next Snakemake stops with ``LockException`` until
``--unlock``.  The sweep records itself in ``.snakemake/sandswim-sweep.json``
(host, the sweep's and Snakemake's process ids and start times, its SLURM
tag) and, before it starts, tells the cases apart:

* no lock: go on;
* a sweep of this host is alive in the folder: refuse, naming its process;
* the lock's sweep ran on another host: refuse (it cannot be checked from
  here), and say how to unlock if it is dead;
* processes of a dead sweep still run in the folder (its runs, orphaned):
  refuse, naming them (two engines must not write one run folder);
* otherwise the lock is stale: say so, cancel the dead sweep's SLURM jobs
  still queued or running (their runs resume from their last restart), and
  unlock.
"""

import json
import os
import pathlib
import socket
import time

from .profile import SweepError

RECORD = pathlib.Path(".snakemake") / "sandswim-sweep.json"


def _stat(pid):
    """The fields of /proc/PID/stat after the command name (state, ppid, ...), or
    None for a process that is gone."""
    try:
        return pathlib.Path(f"/proc/{pid}/stat").read_text().rpartition(")")[2].split()
    except OSError:
        return None


def _start_time(pid):
    """A live process's start (clock ticks since boot), to tell it from a reused id;
    None for a process that is gone or a zombie (killed, not yet reaped)."""
    fields = _stat(pid)
    return None if fields is None or fields[0] in ("Z", "X") else int(fields[19])


def alive(pid, start):
    return pid is not None and _start_time(pid) is not None and (
        start is None or _start_time(pid) == start)


def descendants(pid):
    """The live processes below ``pid`` (children, their children, ...), from /proc."""
    children = {}
    for entry in pathlib.Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        fields = _stat(entry.name)
        if fields:
            children.setdefault(int(fields[1]), []).append(int(entry.name))
    found, todo = [], list(children.get(pid, []))
    while todo:
        p = todo.pop()
        found.append(p)
        todo += children.get(p, [])
    return found


def _ancestors():
    pids, pid = set(), os.getpid()
    while pid > 1:
        pids.add(pid)
        fields = _stat(pid)
        if not fields:
            break
        pid = int(fields[1])
    return pids


def processes_in(folder, exclude=()):
    """[(pid, command)] of this host's sweep processes (Snakemake, the runs, the
    engines) working in ``folder`` or below it (their current folder), except
    ``exclude``, this process's ancestors and SLURM job steps."""
    folder = os.path.realpath(folder)
    exclude = set(exclude) | _ancestors()
    found = []
    for entry in pathlib.Path("/proc").iterdir():
        if not entry.name.isdigit() or int(entry.name) in exclude:
            continue
        if _start_time(int(entry.name)) is None:
            continue
        try:
            cwd = os.readlink(entry / "cwd")
            cmd = (entry / "cmdline").read_bytes().replace(b"\0", b" ").decode().strip()
        except OSError:
            continue
        if (cwd == folder or cwd.startswith(folder + os.sep)) and (
                "snakemake" in cmd or "sandswim" in cmd) and "--slurm-jobstep" not in cmd:
            found.append((int(entry.name), cmd))
    return found


def locks(out):
    return sorted((pathlib.Path(out) / ".snakemake" / "locks").glob("*.lock"))


def read_record(out):
    try:
        record = json.loads((pathlib.Path(out) / RECORD).read_text())
    except (OSError, ValueError):
        return None
    return record if isinstance(record, dict) else None     # not a record: as if none


def write_record(out, snakemake_pid, tag):
    path = pathlib.Path(out) / RECORD
    path.parent.mkdir(parents=True, exist_ok=True)
    me = os.getpid()
    path.write_text(json.dumps(dict(
        host=socket.gethostname(), pid=me, start=_start_time(me), snakemake=snakemake_pid,
        snakemake_start=_start_time(snakemake_pid), tag=tag,
        started=time.strftime("%Y-%m-%d %H:%M:%S"))))


def clear_record(out):
    try:
        (pathlib.Path(out) / RECORD).unlink()
    except OSError:
        pass


def check(out, say):
    """Refuse a folder another sweep works in; returns the dead sweep's record when
    its lock is stale (the caller cancels its jobs and unlocks), else None.
    ``say`` prints a line to the user."""
    if not locks(out):
        return None
    rec = read_record(out) or {}
    where = f"{out} is locked by a sweep"
    if rec.get("host") not in (None, socket.gethostname()):
        raise SweepError(f"{where} on host {rec['host']} (pid {rec.get('pid')}, started "
                         f"{rec.get('started')}): it cannot be checked from here; if it is no "
                         "longer running, sweep again with '-- --unlock' after the options")
    for pid, start in ((rec.get("pid"), rec.get("start")),
                       (rec.get("snakemake"), rec.get("snakemake_start"))):
        if alive(pid, start) and pid != os.getpid():
            raise SweepError(f"{where} that is still running (pid {pid}, started "
                             f"{rec.get('started')}): wait for it, or stop it (Ctrl-C "
                             "cancels its jobs)")
    others = processes_in(out)
    if others:
        listed = "; ".join(f"pid {pid}: {cmd[:120]}" for pid, cmd in others[:5])
        raise SweepError(f"{where}, and processes are still working in it ({listed}): "
                         "a sweep still running, or the runs of one that was killed; "
                         "stop them (kill PID) or wait, then sweep again")
    said = f" (pid {rec['pid']}, started {rec.get('started')})" if rec.get("pid") else ""
    say(f"sandswim sweep: {out} is locked by a sweep that is no longer running{said}: it "
        "was killed, so its lock is stale; removing it (snakemake --unlock) and going on, "
        "and the runs it left unfinished resume from their last restart")
    return rec
