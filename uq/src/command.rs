//! A model that is an external command, so users can bring any simulator.
//!
//! # Protocol (one process per run)
//!
//! The command line is run through `sh -c`. For each run the engine
//!
//! 1. writes a JSON request both to the command's **stdin** and to the file named by the
//!    environment variable `GUST_UQ_INPUT` (use whichever is convenient):
//!    ```json
//!    {"x": [50.0, 6.0, 10.0], "inputs": {"V_inf": 50.0, "l_g": 6.0, "Vp": 10.0},
//!     "want_gradient": false}
//!    ```
//! 2. waits for the command to exit with status 0 (any other status is a failed run whose
//!    reason includes the status and the last line of stderr),
//! 3. reads the JSON answer from the file named by `GUST_UQ_OUTPUT` if the command wrote
//!    it, otherwise from **stdout**:
//!    ```json
//!    {"values": {"max_tip_displacement": 0.08, "avg_strain_energy": 208.0},
//!     "gradients": {"max_tip_displacement": [0.001, 0.0, 0.008], ...}}
//!    ```
//!    `values` may also be an array in QoI order; `gradients` (only needed when
//!    `want_gradient` is true) may be an array of arrays `[qoi][input]`.

use crate::dist::Input;
use crate::error::ModelError;
use crate::model::{Evaluation, Model};
use serde_json::{json, Map, Value};
use std::io::Write;
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicU64, Ordering};

/// An external command implementing the protocol above.
#[derive(Debug)]
pub struct CommandModel {
    command: String,
    inputs: Vec<Input>,
    qois: Vec<String>,
    gradients: bool,
    counter: AtomicU64,
    scratch: std::path::PathBuf,
}

impl CommandModel {
    /// A model running `command` (through `sh -c`) with the given inputs and QoI names;
    /// `gradients` says whether the command can answer `want_gradient: true`.
    pub fn new(command: &str, inputs: Vec<Input>, qois: Vec<String>, gradients: bool) -> Self {
        CommandModel {
            command: command.into(),
            inputs,
            qois,
            gradients,
            counter: AtomicU64::new(0),
            scratch: std::env::temp_dir(),
        }
    }

    fn fail(&self, reason: String) -> ModelError {
        ModelError::Command {
            command: self.command.clone(),
            reason,
        }
    }

    /// Reads one QoI-ordered array from either a `{name: value}` object or an array.
    fn ordered<'a>(&self, v: &'a Value, what: &str) -> Result<Vec<&'a Value>, ModelError> {
        match v {
            Value::Array(a) if a.len() == self.qois.len() => Ok(a.iter().collect()),
            Value::Object(o) => self
                .qois
                .iter()
                .map(|q| {
                    o.get(q).ok_or_else(|| {
                        self.fail(format!("answer `{what}` has no entry for QoI `{q}`"))
                    })
                })
                .collect(),
            _ => Err(self.fail(format!(
                "answer `{what}` must be an object keyed by QoI or an array of {}",
                self.qois.len()
            ))),
        }
    }

    fn parse_answer(&self, text: &str, want_gradient: bool) -> Result<Evaluation, ModelError> {
        let v: Value = serde_json::from_str(text.trim())
            .map_err(|e| self.fail(format!("answer is not JSON ({e}): {:.200}", text)))?;
        let values = self
            .ordered(
                v.get("values")
                    .ok_or_else(|| self.fail("answer has no `values`".into()))?,
                "values",
            )?
            .into_iter()
            .zip(&self.qois)
            .map(|(x, q)| {
                x.as_f64()
                    .ok_or_else(|| self.fail(format!("value of `{q}` is not a number")))
            })
            .collect::<Result<Vec<f64>, _>>()?;
        let gradients = if want_gradient {
            let g = v
                .get("gradients")
                .ok_or_else(|| self.fail("gradient asked but answer has no `gradients`".into()))?;
            let rows = self.ordered(g, "gradients")?;
            let mut out = Vec::with_capacity(rows.len());
            for (row, q) in rows.into_iter().zip(&self.qois) {
                let r = row
                    .as_array()
                    .filter(|r| r.len() == self.inputs.len())
                    .ok_or_else(|| {
                        self.fail(format!(
                            "gradient of `{q}` must be an array of {} numbers",
                            self.inputs.len()
                        ))
                    })?;
                out.push(
                    r.iter()
                        .map(|x| {
                            x.as_f64().ok_or_else(|| {
                                self.fail(format!("gradient of `{q}` has a non-number"))
                            })
                        })
                        .collect::<Result<Vec<_>, _>>()?,
                );
            }
            Some(out)
        } else {
            None
        };
        Ok(Evaluation { values, gradients })
    }
}

impl Model for CommandModel {
    fn inputs(&self) -> &[Input] {
        &self.inputs
    }
    fn qoi_names(&self) -> &[String] {
        &self.qois
    }
    fn provides_gradients(&self) -> bool {
        self.gradients
    }
    fn evaluate(&self, x: &[f64], want_gradient: bool) -> Result<Evaluation, ModelError> {
        if x.len() != self.inputs.len() {
            return Err(ModelError::Dimension {
                model: self.command.clone(),
                expected: self.inputs.len(),
                got: x.len(),
            });
        }
        if want_gradient && !self.gradients {
            return Err(ModelError::NoGradients {
                model: self.command.clone(),
            });
        }
        let named: Map<String, Value> = self
            .inputs
            .iter()
            .zip(x)
            .map(|(i, v)| (i.name.clone(), json!(v)))
            .collect();
        let request = json!({"x": x, "inputs": named, "want_gradient": want_gradient}).to_string();
        let id = self.counter.fetch_add(1, Ordering::Relaxed);
        let stem = format!("gust-uq-{}-{id}", std::process::id());
        let in_path = self.scratch.join(format!("{stem}-in.json"));
        let out_path = self.scratch.join(format!("{stem}-out.json"));
        std::fs::write(&in_path, &request)
            .map_err(|e| self.fail(format!("cannot write {}: {e}", in_path.display())))?;
        let _ = std::fs::remove_file(&out_path);
        let result = (|| {
            let mut child = Command::new("sh")
                .arg("-c")
                .arg(&self.command)
                .env("GUST_UQ_INPUT", &in_path)
                .env("GUST_UQ_OUTPUT", &out_path)
                .stdin(Stdio::piped())
                .stdout(Stdio::piped())
                .stderr(Stdio::piped())
                .spawn()
                .map_err(|e| self.fail(format!("cannot start: {e}")))?;
            if let Some(mut stdin) = child.stdin.take() {
                // A command that ignores stdin may close it early: not an error.
                let _ = stdin.write_all(request.as_bytes());
            }
            let out = child
                .wait_with_output()
                .map_err(|e| self.fail(format!("cannot wait: {e}")))?;
            if !out.status.success() {
                let err = String::from_utf8_lossy(&out.stderr);
                let last = err.lines().last().unwrap_or("").to_string();
                return Err(self.fail(format!("{}; stderr: {last}", exit_reason(out.status))));
            }
            let text = match std::fs::read_to_string(&out_path) {
                Ok(t) if !t.trim().is_empty() => t,
                _ => String::from_utf8_lossy(&out.stdout).into_owned(),
            };
            self.parse_answer(&text, want_gradient)
        })();
        let _ = std::fs::remove_file(&in_path);
        let _ = std::fs::remove_file(&out_path);
        result
    }
}

/// What an unsuccessful exit status means, in words: the shell's 127 and 126 (POSIX
/// `sh`, section 2.8.2: command not found, found but not executable), a signal, or the code.
fn exit_reason(status: std::process::ExitStatus) -> String {
    use std::os::unix::process::ExitStatusExt;
    match (status.code(), status.signal()) {
        (Some(127), _) => "command not found (exit status 127 from sh)".into(),
        (Some(126), _) => "command found but not executable (exit status 126 from sh)".into(),
        (Some(c), _) => format!("exit status {c}"),
        (None, Some(sig)) => format!("killed by signal {sig}"),
        (None, None) => "no exit status".into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dist::Distribution;

    fn inputs() -> Vec<Input> {
        ["a", "b"]
            .iter()
            .map(|n| Input {
                name: n.to_string(),
                distribution: Distribution::Uniform {
                    lower: 0.0,
                    upper: 1.0,
                },
                unit: None,
            })
            .collect()
    }

    #[test]
    fn stdout_protocol_round_trip() {
        // A shell "simulator" that answers a constant: checks parsing and QoI mapping.
        let m = CommandModel::new(
            r#"cat > /dev/null; echo '{"values": {"q": 2.5}, "gradients": {"q": [1, 2]}}'"#,
            inputs(),
            vec!["q".into()],
            true,
        );
        let e = m.evaluate(&[0.1, 0.2], true).unwrap();
        assert_eq!(e.values, vec![2.5]);
        assert_eq!(e.gradients.unwrap(), vec![vec![1.0, 2.0]]);
    }

    #[test]
    fn failing_command_is_a_typed_error() {
        let m = CommandModel::new("echo boom >&2; exit 3", inputs(), vec!["q".into()], false);
        match m.evaluate(&[0.1, 0.2], false) {
            Err(ModelError::Command { reason, .. }) => assert!(reason.contains("boom"), "{reason}"),
            other => panic!("expected a command error, got {other:?}"),
        }
        assert!(matches!(
            m.evaluate(&[0.1, 0.2], true),
            Err(ModelError::NoGradients { .. })
        ));
    }

    /// A command that does not exist says so, once: no "exit status exit status".
    #[test]
    fn missing_command_says_command_not_found() {
        let m = CommandModel::new("/nonexistent/sim", inputs(), vec!["q".into()], false);
        let e = m.evaluate(&[0.1, 0.2], false).unwrap_err().to_string();
        assert!(
            e.contains("command not found (exit status 127 from sh)"),
            "{e}"
        );
        assert!(!e.contains("exit status exit status"), "{e}");
        assert!(e.contains("/nonexistent/sim"), "{e}");
    }
}
