//! The coordinating side of a Slurm study: [`SlurmExecutor`] shards the pending runs,
//! submits one array, follows it and merges the tasks' results files into the engine's
//! `runs.jsonl` as runs finish (module documentation of [`crate::executor`]).

use super::shard::{result_path, shard_path, ResultTail, Shard};
use super::slurm::{Slurm, TaskState};
use super::{auto_shard_runs, ClusterError, ExecutorSettings};
use crate::engine::{decode_key, Executor, RunRecord};
use crate::error::UqError;
use serde::{Deserialize, Serialize};
use std::collections::HashSet;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// Polls a task may be missing from Slurm's answers before it counts as ended.
const MISSING_POLLS: usize = 3;

/// The array a coordinator follows, kept in `OUT/slurm-job.json` until its runs are merged.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ArrayJob {
    /// Slurm's job id of the array.
    pub job_id: u64,
    /// The array folder (shards, task results, script, task logs).
    pub dir: PathBuf,
    /// Number of tasks (`0..tasks`).
    pub tasks: usize,
}

/// The path of the saved [`ArrayJob`] of the study in `out`.
pub fn job_file(out: &Path) -> PathBuf {
    out.join("slurm-job.json")
}

/// An [`Executor`] that runs a batch as one Slurm job array (see [`crate::executor`]).
pub struct SlurmExecutor {
    slurm: Slurm,
    settings: ExecutorSettings,
    model: String,
    out: PathBuf,
    workdir: PathBuf,
    program: PathBuf,
    study_file: PathBuf,
    chdir: PathBuf,
    run_timeout: Option<f64>,
}

/// `s` quoted for `sh`.
fn sh_quote(s: &str) -> String {
    format!("'{}'", s.replace('\'', "'\\''"))
}

fn workdir_error(path: &Path, reason: impl std::fmt::Display) -> UqError {
    ClusterError::Workdir {
        path: path.into(),
        reason: reason.to_string(),
    }
    .into()
}

impl SlurmExecutor {
    /// Checks everything that can be checked before a submission — the Slurm commands on
    /// `PATH`, the partition, a writable work folder — and prepares the work folder: the
    /// study's text `study_toml` as `study.toml` and, when `settings.workdir` is set, a copy of this executable
    /// the tasks run. `model` is the `--model` spec the tasks evaluate, `out` the study's
    /// output folder, `run_timeout` the longest one run may take in a task (s).
    pub fn new(
        settings: &ExecutorSettings,
        model: &str,
        study_toml: &str,
        out: &Path,
        run_timeout: Option<f64>,
    ) -> Result<SlurmExecutor, UqError> {
        settings.validate()?;
        let slurm = Slurm::locate()?;
        slurm.preflight(settings.partition.as_deref())?;
        let cwd =
            std::env::current_dir().map_err(|e| UqError::io("find current folder", ".", e))?;
        let workdir = std::path::absolute(
            settings
                .workdir
                .clone()
                .unwrap_or_else(|| out.join("slurm")),
        )
        .map_err(|e| workdir_error(out, e))?;
        std::fs::create_dir_all(&workdir).map_err(|e| workdir_error(&workdir, e))?;
        let probe = workdir.join(".gust-uq-write-test");
        std::fs::write(&probe, b"ok")
            .and_then(|_| std::fs::remove_file(&probe))
            .map_err(|e| workdir_error(&workdir, e))?;
        let study_file = workdir.join("study.toml");
        std::fs::write(&study_file, study_toml)
            .map_err(|e| UqError::io("write study file for the tasks", &study_file, e))?;
        let exe = std::env::current_exe()
            .map_err(|e| UqError::io("find own executable", "gust-uq", e))?;
        let program = if settings.workdir.is_some() {
            let copy = workdir.join("gust-uq");
            std::fs::copy(&exe, &copy)
                .map_err(|e| UqError::io("copy the gust-uq executable to", &copy, e))?;
            copy
        } else {
            exe
        };
        Ok(SlurmExecutor {
            slurm,
            settings: settings.clone(),
            model: model.into(),
            out: out.into(),
            workdir,
            program,
            study_file,
            chdir: cwd,
            run_timeout,
        })
    }

    fn saved_job(&self) -> Result<Option<ArrayJob>, UqError> {
        let path = job_file(&self.out);
        match std::fs::read_to_string(&path) {
            Ok(text) => serde_json::from_str(&text).map(Some).map_err(|e| {
                ClusterError::File {
                    what: "saved Slurm job".into(),
                    path,
                    reason: e.to_string(),
                }
                .into()
            }),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
            Err(e) => Err(UqError::io("read saved Slurm job", path, e)),
        }
    }

    fn save_job(&self, job: &ArrayJob) -> Result<(), UqError> {
        let path = job_file(&self.out);
        let tmp = path.with_extension("json.tmp");
        std::fs::write(
            &tmp,
            serde_json::to_string_pretty(job).expect("job serialises"),
        )
        .and_then(|_| std::fs::rename(&tmp, &path))
        .map_err(|e| UqError::io("save Slurm job", &path, e))
    }

    /// Writes `keys` as shards into a new array folder and submits the array.
    fn submit(&self, label: &str, keys: &[String]) -> Result<ArrayJob, UqError> {
        let per_task = self.settings.shard_runs.unwrap_or_else(|| {
            let cpus = self
                .slurm
                .partition_cpus(self.settings.partition.as_deref());
            auto_shard_runs(keys.len(), cpus, self.settings.max_tasks)
        });
        let dir = (1..)
            .map(|k| self.workdir.join(format!("array-{k}")))
            .find(|d| !d.exists())
            .expect("an unused array folder");
        std::fs::create_dir_all(&dir).map_err(|e| workdir_error(&dir, e))?;
        let mut tasks = 0;
        for (t, chunk) in keys.chunks(per_task).enumerate() {
            Shard {
                keys: chunk.to_vec(),
            }
            .write(&shard_path(&dir, t))?;
            tasks += 1;
        }
        let mut line = format!(
            "exec {} shard --model {} --study {} --dir {}",
            sh_quote(&self.program.to_string_lossy()),
            sh_quote(&self.model),
            sh_quote(&self.study_file.to_string_lossy()),
            sh_quote(&dir.to_string_lossy()),
        );
        if let Some(t) = self.run_timeout {
            line.push_str(&format!(" --run-timeout {t}"));
        }
        let script = dir.join("task.sh");
        std::fs::write(
            &script,
            format!("#!/bin/sh\n# A gust-uq array task: evaluates shard-$SLURM_ARRAY_TASK_ID.json of this folder.\n{line}\n"),
        )
        .map_err(|e| UqError::io("write task script", &script, e))?;
        let mut options = vec![format!("--chdir={}", self.chdir.display())];
        if let Some(p) = &self.settings.partition {
            options.push(format!("--partition={p}"));
        }
        if let Some(t) = &self.settings.time {
            options.push(format!("--time={t}"));
        }
        if let Some(x) = &self.settings.extra {
            options.extend(x.split_whitespace().map(String::from));
        }
        let t0 = Instant::now();
        let job_id = self.slurm.submit_array(
            &script,
            tasks,
            self.settings.max_tasks,
            &dir.join("task-%a.log"),
            &options,
        )?;
        let job = ArrayJob {
            job_id,
            dir: dir.clone(),
            tasks,
        };
        self.save_job(&job)?;
        eprintln!(
            "gust-uq: submitted Slurm array job {job_id} in {:.3} s: {tasks} task(s) of up to {per_task} run(s) for {} {label} run(s); task output in {}",
            t0.elapsed().as_secs_f64(),
            keys.len(),
            dir.display()
        );
        Ok(job)
    }

    /// Follows `job` until every task that holds a run of `pending` has ended, passing each
    /// run of `pending` a task finishes to `finished` (and taking it out of `pending`); the
    /// runs of a task that ended without them are recorded as transient failures with the
    /// task's Slurm state and exit code.
    fn follow(
        &self,
        job: &ArrayJob,
        pending: &mut HashSet<String>,
        finished: &mut dyn FnMut(RunRecord) -> Result<(), UqError>,
    ) -> Result<(), UqError> {
        let shards = (0..job.tasks)
            .map(|t| Shard::read(&shard_path(&job.dir, t)))
            .collect::<Result<Vec<_>, _>>()?;
        let mut tails: Vec<ResultTail> = (0..job.tasks)
            .map(|t| ResultTail::new(result_path(&job.dir, t)))
            .collect();
        let mut missing = vec![0usize; job.tasks];
        let poll = Duration::from_secs_f64(self.settings.poll_seconds);
        loop {
            for tail in &mut tails {
                for r in tail.read_new()? {
                    if pending.remove(&r.key) {
                        finished(r)?;
                    }
                }
            }
            let waiting: Vec<usize> = (0..job.tasks)
                .filter(|&t| shards[t].keys.iter().any(|k| pending.contains(k)))
                .collect();
            if waiting.is_empty() {
                return Ok(());
            }
            let states = self.slurm.task_states(job.job_id)?;
            for t in waiting {
                let ended = match states.get(&t) {
                    Some(s) => s.ended().then(|| s.clone()),
                    None => {
                        missing[t] += 1;
                        (missing[t] >= MISSING_POLLS).then(|| TaskState {
                            state: "UNKNOWN (no longer known to Slurm)".into(),
                            exit_code: "?".into(),
                        })
                    }
                };
                let Some(s) = ended else { continue };
                // Runs written between the last read and the task's end.
                for r in tails[t].read_new()? {
                    if pending.remove(&r.key) {
                        finished(r)?;
                    }
                }
                for key in &shards[t].keys {
                    if pending.remove(key) {
                        finished(lost_run(key, job.job_id, t, &s))?;
                    }
                }
            }
            std::thread::sleep(poll);
        }
    }
}

/// The record of a run whose task `job_task` ended (`state`) before finishing it.
fn lost_run(key: &str, job: u64, task: usize, state: &TaskState) -> RunRecord {
    let (x, gradient) = decode_key(key).unwrap_or_default();
    RunRecord {
        key: key.into(),
        x,
        gradient,
        values: None,
        gradients: None,
        error: Some(format!(
            "Slurm array task {job}_{task} ended {} (exit code {}) before this run finished; the next invocation runs it again",
            state.state, state.exit_code
        )),
        seconds: 0.0,
        transient: true,
    }
}

impl Executor for SlurmExecutor {
    fn execute(
        &self,
        label: &str,
        todo: &[String],
        finished: &mut dyn FnMut(RunRecord) -> Result<(), UqError>,
    ) -> Result<(), UqError> {
        let mut pending: HashSet<String> = todo.iter().cloned().collect();
        if let Some(job) = self.saved_job()? {
            eprintln!(
                "gust-uq: attaching to Slurm array job {} ({} task(s), {})",
                job.job_id,
                job.tasks,
                job.dir.display()
            );
            self.follow(&job, &mut pending, finished)?;
            let _ = std::fs::remove_file(job_file(&self.out));
        }
        let rest: Vec<String> = todo
            .iter()
            .filter(|k| pending.contains(*k))
            .cloned()
            .collect();
        if rest.is_empty() {
            return Ok(());
        }
        let job = self.submit(label, &rest)?;
        self.follow(&job, &mut pending, finished)?;
        std::fs::remove_file(job_file(&self.out))
            .map_err(|e| UqError::io("remove saved Slurm job", job_file(&self.out), e))
    }
}
