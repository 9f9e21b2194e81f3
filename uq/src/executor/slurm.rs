//! Slurm's client commands as the coordinator uses them: checks before submission
//! ([`Slurm::preflight`]), `sbatch --array` ([`Slurm::submit_array`]) and the state of each
//! array task ([`Slurm::task_states`]: `scontrol show job`, with the final state and exit
//! code from `sacct` where the cluster keeps accounting).

use super::ClusterError;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Command;

/// States in which an array task may still produce results (Slurm's `JOB_STATE_CODES`).
const ACTIVE_STATES: &[&str] = &[
    "PENDING",
    "RUNNING",
    "CONFIGURING",
    "COMPLETING",
    "SUSPENDED",
    "REQUEUED",
    "REQUEUE_FED",
    "REQUEUE_HOLD",
    "RESIZING",
    "SIGNALING",
    "STAGE_OUT",
    "STOPPED",
];

/// What Slurm says of one array task.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TaskState {
    /// Slurm's state, e.g. `RUNNING`, `COMPLETED`, `CANCELLED`, `TIMEOUT`, `NODE_FAIL`.
    pub state: String,
    /// Slurm's exit code `CODE:SIGNAL` (e.g. `0:15` for a task ended by SIGTERM).
    pub exit_code: String,
}

impl TaskState {
    /// Whether the task has ended (it will write no more results).
    pub fn ended(&self) -> bool {
        !ACTIVE_STATES.contains(&self.state.as_str())
    }
}

/// The Slurm client commands on this machine.
#[derive(Clone, Debug)]
pub struct Slurm {
    sbatch: PathBuf,
    scontrol: PathBuf,
    sacct: Option<PathBuf>,
}

/// The first executable `name` on `PATH`.
fn which(name: &str) -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .map(|d| d.join(name))
        .find(|p| is_executable(p))
}

fn is_executable(p: &Path) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        p.metadata()
            .map(|m| m.is_file() && m.permissions().mode() & 0o111 != 0)
            .unwrap_or(false)
    }
    #[cfg(not(unix))]
    {
        p.is_file()
    }
}

/// Runs `cmd` and returns its standard output, or the command line and why it failed.
fn output(cmd: &mut Command) -> Result<String, ClusterError> {
    let line = format!(
        "{} {}",
        cmd.get_program().to_string_lossy(),
        cmd.get_args()
            .map(|a| a.to_string_lossy())
            .collect::<Vec<_>>()
            .join(" ")
    );
    let out = cmd.output().map_err(|e| ClusterError::Command {
        command: line.clone(),
        reason: e.to_string(),
    })?;
    if !out.status.success() {
        return Err(ClusterError::Command {
            command: line,
            reason: format!(
                "{}: {}",
                crate::isolate::exit_description(&out.status),
                String::from_utf8_lossy(&out.stderr).trim()
            ),
        });
    }
    Ok(String::from_utf8_lossy(&out.stdout).into_owned())
}

impl Slurm {
    /// Finds `sbatch` and `scontrol` on `PATH` (and `sacct`, used when present).
    pub fn locate() -> Result<Slurm, ClusterError> {
        let find = |name: &str| {
            which(name).ok_or_else(|| ClusterError::MissingCommand {
                command: name.into(),
                path: std::env::var("PATH").unwrap_or_default(),
            })
        };
        Ok(Slurm {
            sbatch: find("sbatch")?,
            scontrol: find("scontrol")?,
            sacct: which("sacct"),
        })
    }

    /// Checks, before anything is submitted, that `partition` (when given) exists.
    pub fn preflight(&self, partition: Option<&str>) -> Result<(), ClusterError> {
        let Some(p) = partition else {
            return Ok(());
        };
        let text = output(Command::new(&self.scontrol).args(["show", "partition", "-o"]))?;
        let known: Vec<&str> = text
            .lines()
            .filter_map(|l| field(l, "PartitionName"))
            .collect();
        if known.contains(&p) {
            Ok(())
        } else {
            Err(ClusterError::UnknownPartition {
                partition: p.into(),
                known: known.join(", "),
            })
        }
    }

    /// The CPUs of `partition` (default: the default partition), from `sinfo`; None when
    /// `sinfo` is missing or answers nothing readable.
    pub fn partition_cpus(&self, partition: Option<&str>) -> Option<usize> {
        let sinfo = self.scontrol.with_file_name("sinfo");
        let mut cmd = Command::new(if sinfo.is_file() {
            sinfo
        } else {
            "sinfo".into()
        });
        // `%C`: CPUs allocated/idle/other/total of each line.
        cmd.args(["-h", "-o", "%C"]);
        if let Some(p) = partition {
            cmd.args(["-p", p]);
        }
        let total: usize = output(&mut cmd)
            .ok()?
            .lines()
            .filter_map(|l| l.trim().rsplit('/').next()?.parse::<usize>().ok())
            .sum();
        (total > 0).then_some(total)
    }

    /// Submits `script` as an array of `tasks` tasks (`0..tasks`), at most `max_tasks`
    /// running at once, with `options` (partition, time, extra) and the tasks' standard
    /// output in `log_pattern` (Slurm's `%A`/`%a` patterns). Returns the array's job id.
    pub fn submit_array(
        &self,
        script: &Path,
        tasks: usize,
        max_tasks: Option<usize>,
        log_pattern: &Path,
        options: &[String],
    ) -> Result<u64, ClusterError> {
        let mut array = format!("--array=0-{}", tasks.saturating_sub(1));
        if let Some(m) = max_tasks {
            array.push_str(&format!("%{m}"));
        }
        let mut cmd = Command::new(&self.sbatch);
        cmd.args(["--parsable", "--job-name=gust-uq", &array])
            .arg(format!("--output={}", log_pattern.display()))
            .args(options)
            .arg(script);
        let text = output(&mut cmd)?;
        // `--parsable` prints `JOBID` or `JOBID;CLUSTER`.
        let id = text.trim().split(';').next().unwrap_or("");
        id.parse().map_err(|_| ClusterError::Command {
            command: format!("{} --parsable …", self.sbatch.display()),
            reason: format!("answered {:?}, not a job id", text.trim()),
        })
    }

    /// The state of every task of array `job` that Slurm still knows: `scontrol show job`
    /// for the live picture, and for tasks that have ended the state and exit code that
    /// `sacct` records (clusters with accounting) in place of `scontrol`'s. Tasks Slurm
    /// has forgotten (older than `MinJobAge`, and no accounting) are absent.
    pub fn task_states(&self, job: u64) -> Result<HashMap<usize, TaskState>, ClusterError> {
        let id = job.to_string();
        let mut states = match output(Command::new(&self.scontrol).args(["show", "job", "-o", &id]))
        {
            Ok(text) => parse_scontrol(&text, job),
            // A job Slurm has forgotten entirely.
            Err(ClusterError::Command { reason, .. }) if reason.contains("Invalid job id") => {
                HashMap::new()
            }
            Err(e) => return Err(e),
        };
        if states.is_empty() || states.values().any(TaskState::ended) {
            for (task, s) in self.sacct_states(job) {
                if s.ended() || !states.contains_key(&task) {
                    states.insert(task, s);
                }
            }
        }
        Ok(states)
    }

    /// `sacct`'s record of the tasks of `job` (empty without accounting).
    fn sacct_states(&self, job: u64) -> HashMap<usize, TaskState> {
        let Some(sacct) = &self.sacct else {
            return HashMap::new();
        };
        let id = job.to_string();
        match output(Command::new(sacct).args([
            "-j",
            &id,
            "-n",
            "-P",
            "-X",
            "-o",
            "JobID,State,ExitCode",
        ])) {
            Ok(text) => parse_sacct(&text, job),
            Err(_) => HashMap::new(),
        }
    }
}

/// The value of `key=` in one line of `scontrol -o` output.
fn field<'a>(line: &'a str, key: &str) -> Option<&'a str> {
    line.split_whitespace()
        .find_map(|t| t.strip_prefix(key).and_then(|r| r.strip_prefix('=')))
}

/// Task ids of an `ArrayTaskId` value: `3`, `2-9`, `1,3,5-7`, `2-9%4`.
pub fn parse_task_ids(text: &str) -> Vec<usize> {
    let body = text.split('%').next().unwrap_or("");
    let mut ids = Vec::new();
    for part in body.split(',') {
        let range = part.split(':').next().unwrap_or("");
        match range.split_once('-') {
            Some((a, b)) => {
                if let (Ok(a), Ok(b)) = (a.parse::<usize>(), b.parse::<usize>()) {
                    ids.extend(a..=b);
                }
            }
            None => ids.extend(range.parse::<usize>().ok()),
        }
    }
    ids
}

/// Task states of array `job` from `scontrol show job -o` output (one line per task, or
/// per group of pending tasks).
pub fn parse_scontrol(text: &str, job: u64) -> HashMap<usize, TaskState> {
    let mut states = HashMap::new();
    for line in text.lines() {
        let array = field(line, "ArrayJobId").and_then(|a| a.parse::<u64>().ok());
        let (Some(a), Some(ids), Some(state)) =
            (array, field(line, "ArrayTaskId"), field(line, "JobState"))
        else {
            continue;
        };
        if a != job {
            continue;
        }
        let exit_code = field(line, "ExitCode").unwrap_or("0:0").to_string();
        for t in parse_task_ids(ids) {
            states.insert(
                t,
                TaskState {
                    state: state.to_string(),
                    exit_code: exit_code.clone(),
                },
            );
        }
    }
    states
}

/// Task states of array `job` from `sacct -n -P -X -o JobID,State,ExitCode` output
/// (`123_4|CANCELLED by 0|0:15`, pending groups as `123_[5-9%2]`).
pub fn parse_sacct(text: &str, job: u64) -> HashMap<usize, TaskState> {
    let mut states = HashMap::new();
    for line in text.lines() {
        let cols: Vec<&str> = line.trim().split('|').collect();
        let [id, state, exit_code, ..] = cols[..] else {
            continue;
        };
        let Some((array, tasks)) = id.split_once('_') else {
            continue;
        };
        if array.parse::<u64>().ok() != Some(job) {
            continue;
        }
        let tasks = tasks.trim_start_matches('[').trim_end_matches(']');
        // `CANCELLED by 0`: the state without who did it.
        let state = state.split_whitespace().next().unwrap_or("").to_string();
        for t in parse_task_ids(tasks) {
            states.insert(
                t,
                TaskState {
                    state: state.clone(),
                    exit_code: exit_code.to_string(),
                },
            );
        }
    }
    states
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn task_id_lists_expand() {
        assert_eq!(parse_task_ids("3"), vec![3]);
        assert_eq!(parse_task_ids("2-5%2"), vec![2, 3, 4, 5]);
        assert_eq!(parse_task_ids("1,3,5-6"), vec![1, 3, 5, 6]);
    }

    #[test]
    fn scontrol_and_sacct_lines_give_task_states() {
        let sc = "JobId=12 ArrayJobId=10 ArrayTaskId=2 JobName=gust-uq JobState=CANCELLED Reason=None ExitCode=0:15\n\
                  JobId=10 ArrayJobId=10 ArrayTaskId=3-4%2 JobState=PENDING Reason=JobArrayTaskLimit ExitCode=0:0\n\
                  JobId=7 ArrayJobId=7 ArrayTaskId=0 JobState=RUNNING ExitCode=0:0\n";
        let s = parse_scontrol(sc, 10);
        assert_eq!(s.len(), 3);
        assert_eq!(s[&2].state, "CANCELLED");
        assert_eq!(s[&2].exit_code, "0:15");
        assert!(s[&2].ended());
        assert!(!s[&4].ended());
        let sa =
            "10_0|COMPLETED|0:0\n10_1|CANCELLED by 0|0:15\n10_[2-3]|PENDING|0:0\n11_0|FAILED|1:0\n";
        let s = parse_sacct(sa, 10);
        assert_eq!(s.len(), 4);
        assert_eq!(s[&1].state, "CANCELLED");
        assert_eq!(s[&3].state, "PENDING");
    }
}
