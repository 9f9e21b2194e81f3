//! The worker protocol: one JSON document per line (see [`crate::isolate`]), and the worker
//! side of it ([`serve`], [`worker_main`]).

use crate::dist::Input;
use crate::error::UqError;
use crate::model::{check_evaluation, Model};
use serde::{Deserialize, Serialize};
use std::io::{BufRead, Write};

/// Longest reply line accepted from a worker (bytes); a longer one is garbage.
pub const MAX_REPLY_BYTES: u64 = 16 << 20;
/// How long a new worker may take to build its model and say hello (s).
pub const HELLO_TIMEOUT_S: f64 = 120.0;

/// The first line a worker writes: what model it serves.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Hello {
    /// Protocol version (1).
    pub gust_uq_worker: u32,
    /// The model's inputs.
    pub inputs: Vec<Input>,
    /// The model's QoI names.
    pub qois: Vec<String>,
    /// Whether the model gives gradients.
    pub gradients: bool,
}

/// One run asked of a worker.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Request {
    /// Sequence number, echoed in the reply.
    pub id: u64,
    /// The input values, in the model's input order (the JSON round-trips every float exactly).
    pub x: Vec<f64>,
    /// Whether gradients are wanted.
    pub want_gradient: bool,
}

/// A worker's answer to one [`Request`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Reply {
    /// The request's id.
    pub id: u64,
    /// QoI values, on success.
    #[serde(default)]
    pub values: Option<Vec<f64>>,
    /// Gradients `[qoi][input]`, on success when asked.
    #[serde(default)]
    pub gradients: Option<Vec<Vec<f64>>>,
    /// Why the run failed (a model error, not a crash).
    #[serde(default)]
    pub error: Option<String>,
}

/// Answers requests read from `input` with replies on `output` until `input` ends. Model
/// errors and panics become error replies; an unreadable request line gets an error reply
/// with id 0.
pub fn serve(
    model: &dyn Model,
    input: impl BufRead,
    mut output: impl Write,
) -> std::io::Result<()> {
    let hello = Hello {
        gust_uq_worker: 1,
        inputs: model.inputs().to_vec(),
        qois: model.qoi_names().to_vec(),
        gradients: model.provides_gradients(),
    };
    writeln!(
        output,
        "{}",
        serde_json::to_string(&hello).map_err(std::io::Error::other)?
    )?;
    output.flush()?;
    let name = model.qoi_names().join(",");
    for line in input.lines() {
        let line = line?;
        if line.trim().is_empty() {
            continue;
        }
        let reply = match serde_json::from_str::<Request>(&line) {
            Err(e) => Reply {
                id: 0,
                values: None,
                gradients: None,
                error: Some(format!("worker cannot read request: {e}")),
            },
            Ok(r) => {
                let run = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                    model.evaluate(&r.x, r.want_gradient)
                }));
                let outcome = match run {
                    Ok(Ok(e)) => check_evaluation(
                        &name,
                        model.inputs().len(),
                        model.qoi_names().len(),
                        &r.x,
                        r.want_gradient,
                        &e,
                    )
                    .map(|_| e)
                    .map_err(|e| e.to_string()),
                    Ok(Err(e)) => Err(e.to_string()),
                    Err(p) => Err(format!(
                        "model panicked: {}",
                        p.downcast_ref::<&str>()
                            .map(|s| s.to_string())
                            .or_else(|| p.downcast_ref::<String>().cloned())
                            .unwrap_or_default()
                    )),
                };
                match outcome {
                    Ok(e) => Reply {
                        id: r.id,
                        values: Some(e.values),
                        gradients: e.gradients,
                        error: None,
                    },
                    Err(why) => Reply {
                        id: r.id,
                        values: None,
                        gradients: None,
                        error: Some(why),
                    },
                }
            }
        };
        writeln!(
            output,
            "{}",
            serde_json::to_string(&reply).map_err(std::io::Error::other)?
        )?;
        output.flush()?;
    }
    Ok(())
}

/// The `gust-uq worker` entry point: keeps the real standard output for the protocol,
/// points file descriptor 1 at standard error (so prints of the model cannot corrupt the
/// protocol), builds the model with `build` and [`serve`]s stdin until it closes. The
/// worker knows nothing of studies: the caller says how its model is built.
pub fn worker_main(build: impl FnOnce() -> Result<Box<dyn Model>, UqError>) -> Result<(), UqError> {
    let protocol = protocol_stdout()?;
    let model = build()?;
    let stdin = std::io::stdin();
    serve(
        model.as_ref(),
        stdin.lock(),
        std::io::BufWriter::new(protocol),
    )
    .map_err(|e| UqError::io("serve requests on", "stdin/stdout", e))
}

#[cfg(unix)]
fn protocol_stdout() -> Result<std::fs::File, UqError> {
    use std::os::fd::AsFd;
    extern "C" {
        fn dup2(old: i32, new: i32) -> i32;
    }
    let owned = std::io::stdout()
        .as_fd()
        .try_clone_to_owned()
        .map_err(|e| UqError::io("duplicate", "stdout", e))?;
    // SAFETY: dup2 on the process's own descriptors 2 and 1; Rust's stdout handle keeps
    // working (it now writes to standard error).
    if unsafe { dup2(2, 1) } < 0 {
        return Err(UqError::io(
            "redirect stdout to stderr",
            "fd 1",
            std::io::Error::last_os_error(),
        ));
    }
    Ok(std::fs::File::from(owned))
}

#[cfg(not(unix))]
fn protocol_stdout() -> Result<std::fs::File, UqError> {
    Err(UqError::setting(
        "worker",
        "this platform",
        "process isolation needs a Unix system",
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analytic::AnalyticModel;

    #[test]
    fn serve_answers_each_request_and_survives_a_bad_line() {
        let m = AnalyticModel::from_spec("sum").unwrap();
        let input = "{\"id\":7,\"x\":[0.1,0.2,0.3],\"want_gradient\":false}\nnot json\n{\"id\":8,\"x\":[1.0],\"want_gradient\":false}\n";
        let mut out = Vec::new();
        serve(&m, input.as_bytes(), &mut out).unwrap();
        let lines: Vec<&str> = std::str::from_utf8(&out).unwrap().lines().collect();
        assert_eq!(lines.len(), 4);
        let hello: Hello = serde_json::from_str(lines[0]).unwrap();
        assert_eq!(hello.inputs.len(), 3);
        let r: Reply = serde_json::from_str(lines[1]).unwrap();
        let direct = m.evaluate(&[0.1, 0.2, 0.3], false).unwrap().values;
        assert_eq!(
            (r.id, r.values.as_deref().map(|v| v[0].to_bits())),
            (7, Some(direct[0].to_bits()))
        );
        let r: Reply = serde_json::from_str(lines[2]).unwrap();
        assert!(r.error.unwrap().contains("cannot read request"));
        let r: Reply = serde_json::from_str(lines[3]).unwrap();
        assert_eq!(r.id, 8);
        assert!(r.error.unwrap().contains("expects 3 inputs"));
    }
}
