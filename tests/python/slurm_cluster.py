"""A one-node SLURM cluster on this host, in a temporary folder, for the tests.

Debian's ``munge``, ``slurmctld`` and ``slurmd`` (``tools/install-deps.sh``)
with their own munge key and socket, ``slurm.conf``, state, spool, logs and
ports in the folder: nothing of the host's own SLURM (if any) is read or
touched.  The cluster keeps no accounting (``accounting_storage/none``), so
``sacct`` answers "accounting storage is disabled" and Snakemake's SLURM
executor follows each job through ``scontrol`` instead (it does so by
itself); ``MinJobAge`` keeps a finished job known to ``scontrol`` for an hour.

    cluster = OneNodeSlurm(tmp_path / "slurm")
    cluster.start()            # raises SlurmUnavailable with the reason
    env = cluster.env()        # SLURM_CONF for sbatch, squeue, sacct, scontrol
    ...
    cluster.stop()             # cancels every job, stops the three daemons
"""

import os
import pathlib
import shutil
import signal
import socket
import subprocess
import time

DAEMONS = ("munged", "slurmctld", "slurmd")
CLIENTS = ("sbatch", "squeue", "scontrol", "scancel", "sinfo", "sacct", "srun")


class SlurmUnavailable(RuntimeError):
    """SLURM could not be started here; the message says why."""


def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _memory_mb():
    for line in pathlib.Path("/proc/meminfo").read_text().splitlines():
        if line.startswith("MemTotal:"):
            return int(line.split()[1]) // 1024
    return 2048


def missing_programs():
    """The SLURM and munge programs that are not installed."""
    found = {name: shutil.which(name) or shutil.which(name, path="/usr/sbin:/sbin")
             for name in (*DAEMONS, *CLIENTS)}
    return sorted(name for name, path in found.items() if path is None)


class OneNodeSlurm:
    def __init__(self, folder, cpus=2):
        self.dir = pathlib.Path(folder).resolve()
        self.cpus = cpus
        self.node = "sandswim0"

    def _path(self, name):
        return self.dir / name

    def env(self, base=None):
        env = dict(os.environ if base is None else base)
        env["SLURM_CONF"] = str(self._path("slurm.conf"))
        return env

    def _write_config(self):
        d = self.dir
        host = socket.gethostname().split(".")[0]
        memory = max(1024, int(_memory_mb() * 0.8))
        (d / "slurm.conf").write_text(f"""\
# a one-node cluster for sandswim's tests (tests/python/slurm_cluster.py)
ClusterName=sandswimtest
SlurmctldHost={host}(127.0.0.1)
SlurmctldPort={_free_port()}
SlurmdPort={_free_port()}
AuthType=auth/munge
AuthInfo=socket={d}/munge.socket
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation={d}/state
SlurmdSpoolDir={d}/spool
SlurmctldPidFile={d}/slurmctld.pid
SlurmdPidFile={d}/slurmd.pid
SlurmctldLogFile={d}/slurmctld.log
SlurmdLogFile={d}/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU_Memory
SchedulerType=sched/builtin
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
MpiDefault=none
ReturnToService=2
MinJobAge=3600
KillWait=5
InactiveLimit=0
SlurmctldTimeout=30
SlurmdTimeout=30
NodeName={self.node} NodeHostname={host} NodeAddr=127.0.0.1 CPUs={self.cpus} RealMemory={memory} State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
""")

    def _log_tails(self):
        text = []
        for name in ("munged.log", "slurmctld.log", "slurmd.log"):
            path = self._path(name)
            if path.exists():
                lines = path.read_text(errors="replace").splitlines()[-8:]
                text.append(f"--- {path}:\n" + "\n".join(lines))
        return "\n".join(text)

    def _start(self, argv, what):
        proc = subprocess.run(argv, capture_output=True, text=True, env=self.env(), timeout=60)
        if proc.returncode != 0:
            raise SlurmUnavailable(f"{what} did not start ({' '.join(argv)}: exit "
                                   f"{proc.returncode}): {proc.stderr.strip()}\n"
                                   f"{self._log_tails()}")

    def start(self, timeout=60):
        missing = missing_programs()
        if missing:
            raise SlurmUnavailable(f"not installed: {', '.join(missing)} (tools/install-deps.sh "
                                   "installs munge, slurmctld, slurmd and slurm-client)")
        if os.geteuid() != 0:
            raise SlurmUnavailable("slurmd runs jobs as their users, so it needs root; this "
                                   f"test runs as uid {os.geteuid()}")
        self.dir.mkdir(parents=True, exist_ok=True)
        for sub in ("state", "spool"):
            (self.dir / sub).mkdir(exist_ok=True)
        key = self._path("munge.key")
        key.write_bytes(os.urandom(1024))
        key.chmod(0o400)
        self._write_config()
        d = self.dir
        munged = shutil.which("munged", path="/usr/sbin:/sbin:" + os.environ.get("PATH", ""))
        self._start([munged, "--force", f"--socket={d}/munge.socket", f"--key-file={key}",
                     f"--log-file={d}/munged.log", f"--pid-file={d}/munged.pid",
                     f"--seed-file={d}/munged.seed"], "munged")
        sbin = "/usr/sbin:/sbin:" + os.environ.get("PATH", "")
        self._start([shutil.which("slurmctld", path=sbin), "-i"], "slurmctld")
        self._start([shutil.which("slurmd", path=sbin), "-N", self.node], "slurmd")
        deadline = time.time() + timeout
        state = ""
        while time.time() < deadline:
            out = subprocess.run(["sinfo", "-h", "-o", "%t"], capture_output=True, text=True,
                                 env=self.env())
            state = out.stdout.strip() or out.stderr.strip()
            if out.returncode == 0 and state.startswith("idle"):
                return self
            time.sleep(0.5)
        raise SlurmUnavailable(f"the node did not come up within {timeout} s (sinfo: {state!r})"
                               f"\n{self._log_tails()}")

    def jobs(self):
        out = subprocess.run(["squeue", "-h", "-o", "%i %T %j"], capture_output=True, text=True,
                             env=self.env())
        return [line.split() for line in out.stdout.splitlines() if line.strip()]

    def stop(self):
        """Cancel every job of this cluster and stop its daemons (by their pid files)."""
        env = self.env()
        subprocess.run(["scancel", "--full", "-u", "root"], capture_output=True, env=env)
        subprocess.run(["scontrol", "shutdown"], capture_output=True, env=env, timeout=60)
        for name in ("slurmd", "slurmctld", "munged"):
            try:
                pid = int(self._path(f"{name}.pid").read_text().split()[0])
            except (OSError, ValueError, IndexError):
                continue
            _stop_process(pid)


def _stop_process(pid, grace=10.0):
    """SIGTERM, then SIGKILL after ``grace`` seconds; returns when ``pid`` is gone."""
    try:
        os.kill(pid, signal.SIGTERM)
    except ProcessLookupError:
        return
    deadline = time.time() + grace
    while time.time() < deadline:
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            return
        time.sleep(0.2)
    try:
        os.kill(pid, signal.SIGKILL)
    except ProcessLookupError:
        pass
