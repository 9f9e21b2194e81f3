//! The parent side of process isolation: a pool of worker processes (`gust-uq worker`),
//! one request at a time each, with run time limits; a worker that dies, hangs or answers
//! garbage costs only its run (see [`crate::isolate`]).

use super::protocol::{Hello, Reply, Request, HELLO_TIMEOUT_S, MAX_REPLY_BYTES};
use crate::dist::Input;
use crate::error::{ModelError, UqError};
use crate::model::{Evaluation, Model};
use serde::{Deserialize, Serialize};
use std::io::{BufRead, BufReader, Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, Command, Stdio};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError};
use std::sync::{Arc, Condvar, Mutex};
use std::time::{Duration, Instant};

/// How much of a worker's standard error is quoted in a failure reason (bytes).
const STDERR_TAIL: usize = 600;

/// The name of a POSIX signal, for failure reasons.
pub fn signal_name(signal: i32) -> &'static str {
    match signal {
        1 => "SIGHUP",
        2 => "SIGINT",
        4 => "SIGILL",
        6 => "SIGABRT",
        7 => "SIGBUS",
        8 => "SIGFPE",
        9 => "SIGKILL",
        11 => "SIGSEGV",
        13 => "SIGPIPE",
        15 => "SIGTERM",
        _ => "signal",
    }
}

/// How to start a worker process.
#[derive(Clone, Debug)]
pub struct WorkerCommand {
    /// The program (normally the `gust-uq` executable).
    pub program: PathBuf,
    /// Its arguments (normally `worker --model SPEC [--study FILE]`).
    pub args: Vec<String>,
}

impl WorkerCommand {
    /// `PROGRAM worker --model SPEC [--study FILE]`.
    pub fn gust_uq(program: &Path, spec: &str, study: Option<&Path>) -> WorkerCommand {
        let mut args = vec!["worker".to_string(), "--model".into(), spec.into()];
        if let Some(s) = study {
            args.push("--study".into());
            args.push(s.display().to_string());
        }
        WorkerCommand {
            program: program.to_path_buf(),
            args,
        }
    }

    fn describe(&self) -> String {
        format!(
            "{} {} (isolated worker)",
            self.program.display(),
            self.args.join(" ")
        )
    }
}

/// One live worker process.
struct Worker {
    child: Child,
    stdin: Option<ChildStdin>,
    lines: Receiver<Result<String, String>>,
    stderr: Arc<Mutex<String>>,
}

impl Worker {
    fn spawn(cmd: &WorkerCommand) -> Result<Worker, String> {
        let mut child = Command::new(&cmd.program)
            .args(&cmd.args)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .map_err(|e| format!("cannot start: {e}"))?;
        let stdout = child.stdout.take().ok_or("no stdout pipe")?;
        let stderr = child.stderr.take().ok_or("no stderr pipe")?;
        let (tx, lines) = mpsc::channel();
        std::thread::spawn(move || {
            let mut r = BufReader::new(stdout);
            loop {
                let mut buf = Vec::new();
                match (&mut r)
                    .take(MAX_REPLY_BYTES + 1)
                    .read_until(b'\n', &mut buf)
                {
                    Ok(0) => return,
                    Ok(n) if n as u64 > MAX_REPLY_BYTES => {
                        let _ = tx.send(Err(format!("reply longer than {MAX_REPLY_BYTES} bytes")));
                        return;
                    }
                    Ok(_) => {
                        let line =
                            String::from_utf8(buf).map_err(|_| "reply is not UTF-8".to_string());
                        if tx.send(line).is_err() {
                            return;
                        }
                    }
                    Err(e) => {
                        let _ = tx.send(Err(format!("cannot read reply: {e}")));
                        return;
                    }
                }
            }
        });
        let tail = Arc::new(Mutex::new(String::new()));
        let tail2 = tail.clone();
        std::thread::spawn(move || {
            // Forward the worker's messages and keep the last few for failure reasons.
            let r = BufReader::new(stderr);
            for line in r.split(b'\n').map_while(Result::ok) {
                let line = String::from_utf8_lossy(&line).into_owned();
                eprintln!("{line}");
                if let Ok(mut t) = tail2.lock() {
                    t.push_str(&line);
                    t.push('\n');
                    if t.len() > 4 * STDERR_TAIL {
                        let cut = t.len() - STDERR_TAIL;
                        let cut = (cut..t.len())
                            .find(|&i| t.is_char_boundary(i))
                            .unwrap_or(t.len());
                        t.drain(..cut);
                    }
                }
            }
        });
        let stdin = child.stdin.take();
        Ok(Worker {
            child,
            stdin,
            lines,
            stderr: tail,
        })
    }

    /// Waits for the next line, up to `timeout` (None: forever).
    fn next_line(&self, timeout: Option<Duration>) -> Result<String, Failure> {
        let r = match timeout {
            Some(t) => self.lines.recv_timeout(t),
            None => self
                .lines
                .recv()
                .map_err(|_| RecvTimeoutError::Disconnected),
        };
        match r {
            Ok(Ok(line)) => Ok(line),
            Ok(Err(why)) => Err(Failure::Garbage(why)),
            Err(RecvTimeoutError::Timeout) => Err(Failure::Timeout),
            Err(RecvTimeoutError::Disconnected) => Err(Failure::Died),
        }
    }

    /// Kills the worker (if alive) and says how it ended.
    fn finish(mut self, failure: &Failure) -> String {
        if !matches!(failure, Failure::Died) {
            let _ = self.child.kill();
        }
        drop(self.stdin.take());
        let status = self.child.wait();
        // Give the stderr forwarder a moment to drain the last messages.
        std::thread::sleep(Duration::from_millis(20));
        let tail = self
            .stderr
            .lock()
            .map(|t| t.trim().to_string())
            .unwrap_or_default();
        let tail = if tail.is_empty() {
            String::new()
        } else {
            let start = tail.len().saturating_sub(STDERR_TAIL);
            let start = (start..tail.len())
                .find(|&i| tail.is_char_boundary(i))
                .unwrap_or(0);
            format!("; its last messages: {:?}", &tail[start..])
        };
        let how = match status {
            Ok(s) => exit_description(&s),
            Err(e) => format!("cannot be waited for: {e}"),
        };
        format!("{how}{tail}")
    }
}

impl Drop for Worker {
    fn drop(&mut self) {
        // Closing stdin ends a healthy worker; give it a moment, then make sure.
        drop(self.stdin.take());
        let t0 = Instant::now();
        while t0.elapsed() < Duration::from_millis(500) {
            if let Ok(Some(_)) = self.child.try_wait() {
                return;
            }
            std::thread::sleep(Duration::from_millis(5));
        }
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// Describes how a process ended: `exit code N` or `killed by signal N (NAME)`.
pub fn exit_description(s: &std::process::ExitStatus) -> String {
    #[cfg(unix)]
    {
        use std::os::unix::process::ExitStatusExt;
        if let Some(sig) = s.signal() {
            return format!("killed by signal {sig} ({})", signal_name(sig));
        }
    }
    match s.code() {
        Some(c) => format!("exited with code {c}"),
        None => "ended".to_string(),
    }
}

enum Failure {
    Died,
    Timeout,
    Garbage(String),
}

struct Pool {
    idle: Vec<Worker>,
    live: usize,
    next_id: u64,
}

/// Counters of an [`IsolatedModel`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct IsolationCounts {
    /// Worker processes started.
    pub started: usize,
    /// Runs lost to a worker that died (signal or exit).
    pub crashed: usize,
    /// Runs killed at the time limit.
    pub timed_out: usize,
    /// Runs lost to a garbage answer.
    pub garbage: usize,
}

/// A [`Model`] whose every run happens in a worker process (see the module documentation).
pub struct IsolatedModel {
    command: WorkerCommand,
    hello: Hello,
    size: usize,
    timeout: Option<Duration>,
    pool: Mutex<Pool>,
    freed: Condvar,
    counts: Mutex<IsolationCounts>,
}

impl IsolatedModel {
    /// Starts one worker with `command`, learns the model from its hello, and prepares a
    /// pool of up to `workers` processes (0 = one per core). Each run may take at most
    /// `run_timeout` (None: no limit).
    pub fn spawn(
        command: WorkerCommand,
        workers: usize,
        run_timeout: Option<Duration>,
    ) -> Result<IsolatedModel, UqError> {
        let size = if workers == 0 {
            std::thread::available_parallelism()
                .map(|n| n.get())
                .unwrap_or(1)
        } else {
            workers
        };
        if let Some(t) = run_timeout {
            if t.is_zero() {
                return Err(UqError::setting(
                    "--run-timeout",
                    t.as_secs_f64(),
                    "must be positive",
                ));
            }
        }
        let what = command.describe();
        let fail = |reason: String| {
            UqError::Model(ModelError::Command {
                command: what.clone(),
                reason,
            })
        };
        let worker = Worker::spawn(&command).map_err(fail)?;
        let hello = match worker.next_line(Some(Duration::from_secs_f64(HELLO_TIMEOUT_S))) {
            Ok(line) => match serde_json::from_str::<Hello>(&line) {
                Ok(h) if h.gust_uq_worker == 1 => h,
                _ => {
                    return Err(fail(format!(
                        "did not greet with a gust-uq worker hello: {}",
                        line.trim()
                    )))
                }
            },
            Err(f) => {
                let how = worker.finish(&f);
                return Err(fail(format!("did not start: {how}")));
            }
        };
        Ok(IsolatedModel {
            command,
            hello,
            size,
            timeout: run_timeout,
            pool: Mutex::new(Pool {
                idle: vec![worker],
                live: 1,
                next_id: 1,
            }),
            freed: Condvar::new(),
            counts: Mutex::new(IsolationCounts {
                started: 1,
                ..Default::default()
            }),
        })
    }

    /// Counters so far.
    pub fn counts(&self) -> IsolationCounts {
        self.counts.lock().map(|c| *c).unwrap_or_default()
    }

    fn error(&self, reason: String) -> ModelError {
        ModelError::Command {
            command: self.command.describe(),
            reason,
        }
    }

    /// Takes an idle worker, starts a new one if the pool has room, or waits.
    fn checkout(&self) -> Result<(Worker, u64), ModelError> {
        let mut pool = self
            .pool
            .lock()
            .map_err(|_| self.error("worker pool poisoned".into()))?;
        loop {
            pool.next_id += 1;
            let id = pool.next_id;
            if let Some(w) = pool.idle.pop() {
                return Ok((w, id));
            }
            if pool.live < self.size {
                pool.live += 1;
                drop(pool);
                return self.start_worker().map(|w| (w, id)).inspect_err(|_| {
                    if let Ok(mut p) = self.pool.lock() {
                        p.live -= 1;
                    }
                    self.freed.notify_one();
                });
            }
            pool = self
                .freed
                .wait(pool)
                .map_err(|_| self.error("worker pool poisoned".into()))?;
        }
    }

    fn start_worker(&self) -> Result<Worker, ModelError> {
        let w = Worker::spawn(&self.command).map_err(|e| self.error(e))?;
        if let Ok(mut c) = self.counts.lock() {
            c.started += 1;
        }
        match w.next_line(Some(Duration::from_secs_f64(HELLO_TIMEOUT_S))) {
            Ok(line) if serde_json::from_str::<Hello>(&line).ok().as_ref() == Some(&self.hello) => {
                Ok(w)
            }
            Ok(line) => {
                let how = w.finish(&Failure::Garbage(String::new()));
                Err(self.error(format!(
                    "restarted worker greeted differently ({}); {how}",
                    line.trim()
                )))
            }
            Err(f) => {
                let how = w.finish(&f);
                Err(self.error(format!("restarted worker did not start: {how}")))
            }
        }
    }

    fn give_back(&self, w: Option<Worker>) {
        if let Ok(mut p) = self.pool.lock() {
            match w {
                Some(w) => p.idle.push(w),
                None => p.live -= 1,
            }
        }
        self.freed.notify_one();
    }

    fn run_on(
        &self,
        w: &mut Worker,
        id: u64,
        x: &[f64],
        want_gradient: bool,
    ) -> Result<Reply, Failure> {
        let req = serde_json::to_string(&Request {
            id,
            x: x.to_vec(),
            want_gradient,
        })
        .map_err(|e| Failure::Garbage(e.to_string()))?;
        let sent = w
            .stdin
            .as_mut()
            .map(|s| writeln!(s, "{req}").and_then(|_| s.flush()));
        if !matches!(sent, Some(Ok(()))) {
            return Err(Failure::Died);
        }
        let line = w.next_line(self.timeout)?;
        match serde_json::from_str::<Reply>(&line) {
            Ok(r) if r.id == id => Ok(r),
            Ok(r) => Err(Failure::Garbage(format!(
                "answered request {} to request {id}",
                r.id
            ))),
            Err(e) => {
                let shown: String = line.trim().chars().take(120).collect();
                Err(Failure::Garbage(format!(
                    "answer {shown:?} is not a reply: {e}"
                )))
            }
        }
    }
}

impl Model for IsolatedModel {
    fn inputs(&self) -> &[Input] {
        &self.hello.inputs
    }
    fn qoi_names(&self) -> &[String] {
        &self.hello.qois
    }
    fn provides_gradients(&self) -> bool {
        self.hello.gradients
    }
    fn evaluate(&self, x: &[f64], want_gradient: bool) -> Result<Evaluation, ModelError> {
        if x.len() != self.hello.inputs.len() {
            return Err(ModelError::Dimension {
                model: self.command.describe(),
                expected: self.hello.inputs.len(),
                got: x.len(),
            });
        }
        if let Some((i, v)) = x.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(ModelError::Domain {
                model: self.command.describe(),
                name: self.hello.inputs[i].name.clone(),
                value: *v,
                reason: "not finite".into(),
            });
        }
        let (mut w, id) = self.checkout()?;
        let t0 = Instant::now();
        match self.run_on(&mut w, id, x, want_gradient) {
            Ok(reply) => {
                self.give_back(Some(w));
                match (reply.values, reply.error) {
                    (_, Some(e)) => Err(self.error(e)),
                    (Some(values), None) => Ok(Evaluation {
                        values,
                        gradients: reply.gradients,
                    }),
                    (None, None) => Err(self.error("reply has neither values nor error".into())),
                }
            }
            Err(f) => {
                let secs = t0.elapsed().as_secs_f64();
                let how = w.finish(&f);
                self.give_back(None);
                let mut c = self.counts.lock().unwrap_or_else(|p| p.into_inner());
                let reason = match f {
                    Failure::Died => {
                        c.crashed += 1;
                        format!("worker process crashed after {secs:.3} s: {how}")
                    }
                    Failure::Timeout => {
                        c.timed_out += 1;
                        format!(
                            "timeout: no answer within {} s, worker {how}",
                            self.timeout
                                .map(|t| t.as_secs_f64())
                                .unwrap_or(f64::INFINITY)
                        )
                    }
                    Failure::Garbage(why) => {
                        c.garbage += 1;
                        format!("worker answered garbage ({why}); {how}")
                    }
                };
                Err(self.error(format!("{reason} at x = {x:?}")))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn signals_are_named() {
        assert_eq!(signal_name(11), "SIGSEGV");
        assert_eq!(signal_name(6), "SIGABRT");
    }
}
