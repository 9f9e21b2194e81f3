//! Process isolation of model runs (docs/design.md section 11: nothing may bring a study down).
//!
//! A model that loads third-party native code (an FMU) can segfault, abort or loop
//! forever, and in-process that kills or stalls the whole study. [`IsolatedModel`] runs
//! each evaluation in a worker process instead: `gust-uq worker --model SPEC` builds the
//! model once ([`crate::models::model_from_spec`]) and then answers one JSON request per line on stdin with
//! one JSON reply per line on stdout ([`serve`]). The parent keeps a pool of up to N
//! workers for N engine threads. A worker that
//!
//! * dies (segfault, abort, any signal or exit): the run fails with the signal named,
//! * does not answer within the run time limit: it is killed (`SIGKILL`) and the run
//!   fails as a timeout,
//! * answers garbage (not JSON, wrong id, overlong line): it is killed and the run fails,
//!
//! costs only that run; the next run starts a fresh worker. The failure is an ordinary
//! [`ModelError`](crate::ModelError), so the [`crate::engine::Engine`] records it in the
//! results file with its reason and counts it, and the study carries on.
//!
//! # Protocol (one JSON document per line)
//! * worker → parent, once at start: [`Hello`] `{"gust_uq_worker":1,"inputs":[..],"qois":[..],"gradients":b}`
//! * parent → worker: [`Request`] `{"id":n,"x":[..],"want_gradient":b}`
//! * worker → parent: [`Reply`] `{"id":n,"values":[..],"gradients":..}` or `{"id":n,"error":".."}`
//!
//! Floats are written with `serde_json`'s `float_roundtrip`, so values cross the pipe bit
//! for bit. The worker moves its own standard output to standard error before building
//! the model, so a unit that prints cannot corrupt the protocol.
//!
//! The worker side and the messages are in [`protocol`], the parent's pool of workers in
//! [`pool`].

pub mod pool;
pub mod protocol;

pub use pool::{exit_description, signal_name, IsolatedModel, IsolationCounts, WorkerCommand};
pub use protocol::{serve, worker_main, Hello, Reply, Request, HELLO_TIMEOUT_S, MAX_REPLY_BYTES};
