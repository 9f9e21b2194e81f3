//! A one-node Slurm cluster on this machine for tests and benchmarks: munged, slurmctld
//! and slurmd started in the foreground from a generated `slurm.conf` (this host's short
//! name and CPU count; state, spool, logs and the munge socket under a temporary folder;
//! free ports chosen at start), and stopped by the process ids held here when the
//! [`Cluster`] is dropped — also when a test panics. Needs root and Debian's `slurm-wlm`
//! and `munge` packages (`.ci/run` installs them); without them [`Cluster::start`] panics
//! saying what is missing.

#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// How long the daemons may take to bring the node up.
const START_TIMEOUT: Duration = Duration::from_secs(60);

/// A running one-node cluster.
pub struct Cluster {
    dir: tempfile::TempDir,
    daemons: Vec<(&'static str, Child)>,
}

fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0")
        .and_then(|l| l.local_addr())
        .map(|a| a.port())
        .expect("a free TCP port")
}

fn output(cmd: &str, args: &[&str]) -> String {
    let out = Command::new(cmd)
        .args(args)
        .output()
        .unwrap_or_else(|e| panic!("cannot run `{cmd}`: {e}"));
    String::from_utf8_lossy(&out.stdout).trim().to_string()
}

fn require(program: &str) -> PathBuf {
    ["/usr/sbin", "/usr/bin", "/sbin", "/bin"]
        .iter()
        .map(|d| Path::new(d).join(program))
        .find(|p| p.is_file())
        .unwrap_or_else(|| {
            panic!(
                "`{program}` is not installed: the Slurm tests start a one-node cluster and need \
                 Debian's slurm-wlm and munge packages (`apt-get install slurm-wlm munge`, as \
                 .ci/run does) and root"
            )
        })
}

impl Cluster {
    /// Starts munged, slurmctld and slurmd and waits until the node is idle.
    pub fn start() -> Cluster {
        let uid = output("id", &["-u"]);
        assert_eq!(
            uid, "0",
            "the Slurm tests start slurmd, which needs root (uid is {uid}); run them as CI does"
        );
        let (munged, slurmctld, slurmd) =
            (require("munged"), require("slurmctld"), require("slurmd"));
        let dir = tempfile::Builder::new()
            .prefix("gust-uq-slurm")
            .tempdir()
            .expect("temporary folder");
        let d = dir.path();
        for sub in ["state", "spool", "munge"] {
            std::fs::create_dir_all(d.join(sub)).expect("cluster folder");
        }
        let key = d.join("munge/munge.key");
        let mut bytes = vec![0u8; 1024];
        std::fs::File::open("/dev/urandom")
            .and_then(|mut f| std::io::Read::read_exact(&mut f, &mut bytes))
            .expect("random munge key");
        std::fs::write(&key, &bytes).expect("munge key");
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            std::fs::set_permissions(&key, std::fs::Permissions::from_mode(0o400))
                .expect("munge key mode");
        }
        let host = output("hostname", &["-s"]);
        let cpus = std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1);
        let socket = d.join("munge/munge.socket");
        let conf = format!(
            "ClusterName=gustuq\n\
             SlurmctldHost={host}\n\
             SlurmctldPort={}\n\
             SlurmdPort={}\n\
             SlurmUser=root\n\
             SlurmdUser=root\n\
             AuthType=auth/munge\n\
             AuthInfo=socket={socket}\n\
             CredType=cred/munge\n\
             StateSaveLocation={d}/state\n\
             SlurmdSpoolDir={d}/spool\n\
             SlurmctldPidFile={d}/slurmctld.pid\n\
             SlurmdPidFile={d}/slurmd.pid\n\
             SlurmctldLogFile={d}/slurmctld.log\n\
             SlurmdLogFile={d}/slurmd.log\n\
             ProctrackType=proctrack/linuxproc\n\
             TaskPlugin=task/none\n\
             MpiDefault=none\n\
             SchedulerType=sched/builtin\n\
             SelectType=select/cons_tres\n\
             SelectTypeParameters=CR_CPU\n\
             ReturnToService=2\n\
             MinJobAge=3600\n\
             KillWait=2\n\
             AccountingStorageType=accounting_storage/none\n\
             JobCompType=jobcomp/filetxt\n\
             JobCompLoc={d}/jobcomp.txt\n\
             NodeName={host} CPUs={cpus} State=UNKNOWN\n\
             PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP\n",
            free_port(),
            free_port(),
            socket = socket.display(),
            d = d.display(),
        );
        std::fs::write(d.join("slurm.conf"), conf).expect("slurm.conf");
        let mut cluster = Cluster {
            dir,
            daemons: Vec::new(),
        };
        let d = cluster.dir.path().to_path_buf();
        let m = d.join("munge");
        cluster.spawn(
            "munged",
            Command::new(munged)
                .arg("-F")
                .arg("-f")
                .arg(format!("--socket={}", socket.display()))
                .arg(format!("--key-file={}", key.display()))
                .arg(format!("--pid-file={}", m.join("munged.pid").display()))
                .arg(format!("--log-file={}", m.join("munged.log").display()))
                .arg(format!("--seed-file={}", m.join("munged.seed").display())),
        );
        cluster.wait_for("the munge socket", || socket.exists());
        let conf = d.join("slurm.conf");
        cluster.spawn(
            "slurmctld",
            Command::new(slurmctld)
                .arg("-D")
                .arg("-i")
                .arg("-f")
                .arg(&conf),
        );
        cluster.spawn(
            "slurmd",
            Command::new(slurmd).arg("-D").arg("-f").arg(&conf),
        );
        cluster.wait_for("the node to be idle", || {
            Command::new("sinfo")
                .env("SLURM_CONF", &conf)
                .args(["-h", "-o", "%T"])
                .output()
                .map(|o| String::from_utf8_lossy(&o.stdout).trim() == "idle")
                .unwrap_or(false)
        });
        cluster
    }

    fn spawn(&mut self, name: &'static str, cmd: &mut Command) {
        let log = std::fs::File::create(self.dir.path().join(format!("{name}.out")))
            .expect("daemon output file");
        let child = cmd
            .env("SLURM_CONF", self.conf())
            .stdin(Stdio::null())
            .stdout(log.try_clone().expect("daemon output file"))
            .stderr(log)
            .spawn()
            .unwrap_or_else(|e| panic!("cannot start {name}: {e}"));
        self.daemons.push((name, child));
    }

    fn wait_for(&mut self, what: &str, mut ready: impl FnMut() -> bool) {
        let t0 = Instant::now();
        while !ready() {
            let ended = self
                .daemons
                .iter_mut()
                .find_map(|(name, child)| Some((*name, child.try_wait().ok()??)));
            if let Some((name, status)) = ended {
                panic!(
                    "{name} ended ({status}) while waiting for {what}:\n{}",
                    self.logs()
                );
            }
            if t0.elapsed() > START_TIMEOUT {
                panic!("no {what} after {START_TIMEOUT:?}:\n{}", self.logs());
            }
            std::thread::sleep(Duration::from_millis(100));
        }
    }

    /// The tails of the daemons' logs, for failure messages.
    pub fn logs(&self) -> String {
        let mut s = String::new();
        for f in [
            "munged.out",
            "munge/munged.log",
            "slurmctld.out",
            "slurmctld.log",
            "slurmd.out",
            "slurmd.log",
        ] {
            let text = std::fs::read_to_string(self.dir.path().join(f)).unwrap_or_default();
            let tail: Vec<&str> = text.lines().rev().take(15).collect();
            s.push_str(&format!("--- {f}\n"));
            for l in tail.into_iter().rev() {
                s.push_str(l);
                s.push('\n');
            }
        }
        s
    }

    /// The cluster's `slurm.conf`.
    pub fn conf(&self) -> PathBuf {
        self.dir.path().join("slurm.conf")
    }

    /// The completion records slurmctld writes for each finished job (`jobcomp/filetxt`).
    pub fn jobcomp(&self) -> PathBuf {
        self.dir.path().join("jobcomp.txt")
    }

    /// Points `cmd` (a Slurm client command, or anything that runs one) at this cluster.
    pub fn configure<'c>(&self, cmd: &'c mut Command) -> &'c mut Command {
        cmd.env("SLURM_CONF", self.conf())
    }

    /// Runs a Slurm client command against the cluster and returns its standard output.
    pub fn run(&self, program: &str, args: &[&str]) -> String {
        let out = self
            .configure(&mut Command::new(program))
            .args(args)
            .output()
            .unwrap_or_else(|e| panic!("cannot run {program}: {e}"));
        assert!(
            out.status.success(),
            "{program} {args:?} failed: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        String::from_utf8_lossy(&out.stdout).into_owned()
    }

    /// Distinct job ids slurmctld knows (`scontrol show job`, kept for `MinJobAge` = 1 h),
    /// array tasks counted once under their array's id.
    pub fn job_ids(&self) -> Vec<u64> {
        let text = self
            .configure(&mut Command::new("scontrol"))
            .args(["show", "job", "-o"])
            .output()
            .map(|o| String::from_utf8_lossy(&o.stdout).into_owned())
            .unwrap_or_default();
        let mut ids: Vec<u64> = text
            .lines()
            .filter_map(|l| {
                let f = |k: &str| {
                    l.split_whitespace()
                        .find_map(|t| t.strip_prefix(k))
                        .and_then(|v| v.parse::<u64>().ok())
                };
                f("ArrayJobId=").or_else(|| f("JobId="))
            })
            .collect();
        ids.sort_unstable();
        ids.dedup();
        ids
    }
}

impl Drop for Cluster {
    fn drop(&mut self) {
        // Cancel what still runs (a test that failed part way), then stop slurmd,
        // slurmctld and munged: the daemons this cluster started, by pid.
        let _ = self
            .configure(&mut Command::new("scancel"))
            .args(["--user=root", "--full"])
            .status();
        let t0 = Instant::now();
        while t0.elapsed() < Duration::from_secs(15)
            && self
                .configure(&mut Command::new("squeue"))
                .args(["-h", "-o", "%i"])
                .output()
                .is_ok_and(|o| !o.stdout.is_empty())
        {
            std::thread::sleep(Duration::from_millis(100));
        }
        for (_, child) in self.daemons.iter_mut().rev() {
            let _ = Command::new("kill")
                .arg("-TERM")
                .arg(child.id().to_string())
                .status();
            let t0 = Instant::now();
            while matches!(child.try_wait(), Ok(None)) && t0.elapsed() < Duration::from_secs(10) {
                std::thread::sleep(Duration::from_millis(50));
            }
            let _ = child.kill();
            let _ = child.wait();
        }
    }
}
