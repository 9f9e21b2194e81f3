//! The FMI 3.0 layer's binary contract, called through the C symbols of the built
//! libraries: every `fmi3` function is exported; a panic in `fmi3DoStep` is a logged
//! `fmi3Error` and the host carries on; null pointers, unknown value references, wrong array
//! lengths and a wrong instantiation token are refused with a logged reason; a unit's end of
//! simulation is `terminateSimulation` with `fmi3OK`, a discarded step `fmi3Discard`; an FMU
//! state saved, serialized and restored replays the same outputs.

use fmi_export::fmi3::abi::{
    Fmi3Instance, Fmi3LogMessageCallback, FUNCTIONS, MODEL_DESCRIPTION_SYMBOL,
};
use gust_uq_tests::release_library;
use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::sync::Mutex;

const OK: c_int = 0;
const DISCARD: c_int = 2;
const ERROR: c_int = 3;

/// Messages the libraries logged: (environment tag, status, message).
static LOG: Mutex<Vec<(usize, c_int, String)>> = Mutex::new(Vec::new());

unsafe extern "C" fn log_message(
    env: *mut c_void,
    status: c_int,
    _cat: *const c_char,
    msg: *const c_char,
) {
    // SAFETY: the FMU passes a NUL-terminated message valid during the call.
    let text = unsafe { CStr::from_ptr(msg) }
        .to_string_lossy()
        .into_owned();
    LOG.lock().unwrap().push((env as usize, status, text));
}

/// The messages logged under environment tag `env`.
fn logged(env: usize) -> String {
    let log = LOG.lock().unwrap();
    log.iter()
        .filter(|m| m.0 == env)
        .map(|m| m.2.clone())
        .collect::<Vec<_>>()
        .join("\n")
}

type Instantiate = unsafe extern "C" fn(
    *const c_char,
    *const c_char,
    *const c_char,
    u8,
    u8,
    u8,
    u8,
    *const u32,
    usize,
    *mut c_void,
    Option<Fmi3LogMessageCallback>,
    *const c_void,
) -> Fmi3Instance;
type EnterInit = unsafe extern "C" fn(Fmi3Instance, u8, f64, f64, u8, f64) -> c_int;
type Plain = unsafe extern "C" fn(Fmi3Instance) -> c_int;
type GetF64 = unsafe extern "C" fn(Fmi3Instance, *const u32, usize, *mut f64, usize) -> c_int;
type SetF64 = unsafe extern "C" fn(Fmi3Instance, *const u32, usize, *const f64, usize) -> c_int;
type SetBool = unsafe extern "C" fn(Fmi3Instance, *const u32, usize, *const u8, usize) -> c_int;
type DoStep =
    unsafe extern "C" fn(Fmi3Instance, f64, f64, u8, *mut u8, *mut u8, *mut u8, *mut f64) -> c_int;
type GetState = unsafe extern "C" fn(Fmi3Instance, *mut *mut c_void) -> c_int;
type SetState = unsafe extern "C" fn(Fmi3Instance, *mut c_void) -> c_int;
type StateSize = unsafe extern "C" fn(Fmi3Instance, *mut c_void, *mut usize) -> c_int;
type Serialize = unsafe extern "C" fn(Fmi3Instance, *mut c_void, *mut u8, usize) -> c_int;
type Deserialize = unsafe extern "C" fn(Fmi3Instance, *const u8, usize, *mut *mut c_void) -> c_int;
type Free = unsafe extern "C" fn(Fmi3Instance);

/// One unit library, its 3.0 description and symbols.
struct Lib {
    lib: libloading::Library,
    xml: String,
}

/// The outcome of one `fmi3DoStep`: status, terminateSimulation, earlyReturn,
/// lastSuccessfulTime.
#[derive(Debug, PartialEq)]
struct Step(c_int, bool, bool, f64);

impl Lib {
    fn open(name: &str) -> Lib {
        let path = release_library(name);
        let xml = pack::embedded_description_fmi3(&path).unwrap();
        // SAFETY: loading the workspace's own unit library.
        let lib = unsafe { libloading::Library::new(&path) }.unwrap();
        Lib { lib, xml }
    }

    fn sym<T: Copy>(&self, name: &str) -> T {
        // SAFETY: each caller names the type of the symbol's C signature (fmi3FunctionTypes.h).
        unsafe { *self.lib.get::<T>(name.as_bytes()).unwrap() }
    }

    /// The value reference of the 3.0 variable `name`, read from the description.
    fn vr(&self, name: &str) -> u32 {
        let key = format!("name=\"{name}\" valueReference=\"");
        let rest =
            &self.xml[self.xml.find(&key).unwrap_or_else(|| panic!("no {name}")) + key.len()..];
        rest[..rest.find('"').unwrap()].parse().unwrap()
    }

    fn token(&self) -> String {
        let rest = self.xml.split("instantiationToken=\"").nth(1).unwrap();
        rest[..rest.find('"').unwrap()].to_string()
    }

    fn instantiate_with(&self, token: &str, env: usize, early_return: bool) -> Fmi3Instance {
        let f: Instantiate = self.sym("fmi3InstantiateCoSimulation");
        let name = CString::new("t").unwrap();
        let token = CString::new(token).unwrap();
        // SAFETY: the arguments are valid for the call; the logger stays callable.
        unsafe {
            f(
                name.as_ptr(),
                token.as_ptr(),
                std::ptr::null(),
                0,
                0,
                0,
                early_return as u8,
                std::ptr::null(),
                0,
                env as *mut c_void,
                Some(log_message),
                std::ptr::null(),
            )
        }
    }

    /// An instance in Step Mode at t = 0 after `setup` in initialisation mode.
    fn started(&self, env: usize, setup: impl Fn(&Lib, Fmi3Instance)) -> Fmi3Instance {
        let c = self.instantiate_with(&self.token(), env, false);
        assert!(!c.is_null(), "{}", logged(env));
        let enter: EnterInit = self.sym("fmi3EnterInitializationMode");
        let exit: Plain = self.sym("fmi3ExitInitializationMode");
        // SAFETY: `c` is a live instance of this library.
        assert_eq!(unsafe { enter(c, 0, 0.0, 0.0, 0, 0.0) }, OK);
        setup(self, c);
        // SAFETY: as above.
        assert_eq!(unsafe { exit(c) }, OK, "{}", logged(env));
        c
    }

    fn set_f64(&self, c: Fmi3Instance, vr: &[u32], v: &[f64]) -> c_int {
        let f: SetF64 = self.sym("fmi3SetFloat64");
        // SAFETY: the slices hold the lengths passed.
        unsafe { f(c, vr.as_ptr(), vr.len(), v.as_ptr(), v.len()) }
    }

    fn get_f64(&self, c: Fmi3Instance, vr: &[u32], n: usize) -> (c_int, Vec<f64>) {
        let f: GetF64 = self.sym("fmi3GetFloat64");
        let mut v = vec![f64::NAN; n];
        // SAFETY: the slices hold the lengths passed.
        let s = unsafe { f(c, vr.as_ptr(), vr.len(), v.as_mut_ptr(), n) };
        (s, v)
    }

    fn step(&self, c: Fmi3Instance, t: f64, h: f64) -> Step {
        let f: DoStep = self.sym("fmi3DoStep");
        let (mut event, mut term, mut early, mut last) = (9u8, 9u8, 9u8, f64::NAN);
        // SAFETY: the out-arguments point to locals.
        let s = unsafe { f(c, t, h, 0, &mut event, &mut term, &mut early, &mut last) };
        assert_eq!(event, 0, "eventHandlingNeeded");
        Step(s, term == 1, early == 1, last)
    }

    fn free(&self, c: Fmi3Instance) {
        let f: Free = self.sym("fmi3FreeInstance");
        // SAFETY: `c` is a live instance, freed once.
        unsafe { f(c) }
    }
}

#[test]
fn every_unit_library_exports_all_75_fmi3_functions() {
    for name in ["dahlquist", "gust_aero", "gust_struct", "gust_beam"] {
        let lib = Lib::open(name);
        let missing: Vec<_> = FUNCTIONS
            .iter()
            .filter(|f| lib.lib.get_sym_missing(f))
            .collect();
        assert!(missing.is_empty(), "{name} does not export {missing:?}");
        assert!(!lib.lib.get_sym_missing(MODEL_DESCRIPTION_SYMBOL));
        assert!(lib.lib.get_sym_missing("fmi3NoSuchFunction"));
    }
}

trait Missing {
    fn get_sym_missing(&self, name: &str) -> bool;
}

impl Missing for libloading::Library {
    fn get_sym_missing(&self, name: &str) -> bool {
        // SAFETY: only the address is looked up; nothing is called.
        unsafe { self.get::<*const ()>(name.as_bytes()).is_err() }
    }
}

#[test]
fn a_wrong_token_is_refused_with_the_reason_logged() {
    let lib = Lib::open("dahlquist");
    let c = lib.instantiate_with("{00000000-0000-0000-0000-000000000000}", 101, false);
    assert!(c.is_null());
    assert!(
        logged(101).contains("instantiationToken"),
        "{}",
        logged(101)
    );
}

#[test]
fn a_panic_in_do_step_is_a_logged_error_and_the_host_carries_on() {
    let lib = Lib::open("dahlquist");
    let panic_vr = lib.vr("fail.panic_in_step");
    let c = lib.started(102, |lib, c| {
        let f: SetBool = lib.sym("fmi3SetBoolean");
        // SAFETY: one value reference, one value.
        assert_eq!(unsafe { f(c, &panic_vr, 1, &1u8, 1) }, OK);
    });
    assert_eq!(lib.step(c, 0.0, 0.1).0, ERROR);
    assert!(logged(102).contains("panic caught"), "{}", logged(102));
    lib.free(c);
    // The library still works after the panic.
    let d = lib.started(103, |_, _| {});
    assert_eq!(lib.step(d, 0.0, 0.1), Step(OK, false, false, 0.1));
    lib.free(d);
}

#[test]
fn null_pointers_and_unknown_references_are_refused() {
    let lib = Lib::open("dahlquist");
    let x = lib.vr("x");
    let c = lib.started(104, |_, _| {});
    let get: GetF64 = lib.sym("fmi3GetFloat64");
    let mut v = [0.0];
    // SAFETY: the null pointers are what is tested; the layer must not read them.
    unsafe {
        assert_eq!(get(c, std::ptr::null(), 1, v.as_mut_ptr(), 1), ERROR);
        assert_eq!(get(c, &x, 1, std::ptr::null_mut(), 1), ERROR);
        assert_eq!(get(std::ptr::null_mut(), &x, 1, v.as_mut_ptr(), 1), ERROR);
    }
    let step: DoStep = lib.sym("fmi3DoStep");
    let (mut a, mut b) = (0u8, 0u8);
    // SAFETY: as above: a null `lastSuccessfulTime`.
    let s = unsafe { step(c, 0.0, 0.1, 0, &mut a, &mut b, &mut a, std::ptr::null_mut()) };
    assert_eq!(s, ERROR);
    assert_eq!(lib.get_f64(c, &[9999], 1).0, ERROR);
    // A Boolean variable is not a Float64 one.
    assert_eq!(lib.get_f64(c, &[lib.vr("fail.panic_in_step")], 1).0, ERROR);
    let text = logged(104);
    assert!(text.contains("null pointer"), "{text}");
    assert!(text.contains("unknown value reference 9999"), "{text}");
    assert!(text.contains("a Boolean variable"), "{text}");
    // After all that the instance still steps, and `time` reads the communication point.
    assert_eq!(lib.step(c, 0.0, 0.25), Step(OK, false, false, 0.25));
    assert_eq!(
        lib.get_f64(c, &[0, x], 2),
        (OK, vec![0.25, (-0.25f64).exp()])
    );
    lib.free(c);
}

#[test]
fn array_get_and_set_check_the_number_of_values() {
    let lib = Lib::open("gust_struct");
    let (fz, uz, tip) = (lib.vr("Fz"), lib.vr("uz"), lib.vr("tip_dz"));
    let c = lib.instantiate_with(&lib.token(), 105, false);
    assert!(!c.is_null(), "{}", logged(105));
    assert_eq!(lib.set_f64(c, &[fz], &[1.0; 143]), ERROR);
    assert_eq!(lib.set_f64(c, &[fz], &[1.0; 145]), ERROR);
    assert!(logged(105).contains("nValues = 143"), "{}", logged(105));
    // A refused set changes nothing: the loads are still their start values 0.
    assert_eq!(lib.get_f64(c, &[fz], 144), (OK, vec![0.0; 144]));
    let loads: Vec<f64> = (0..144).map(|k| k as f64).collect();
    assert_eq!(lib.set_f64(c, &[fz], &loads), OK);
    assert_eq!(lib.get_f64(c, &[fz], 144), (OK, loads));
    assert_eq!(lib.get_f64(c, &[uz, tip], 144).0, ERROR);
    let (s, v) = lib.get_f64(c, &[uz, tip], 145);
    assert_eq!(s, OK, "{}", logged(105));
    assert_eq!(v.len(), 145);
    lib.free(c);
}

#[test]
fn the_end_of_the_simulation_and_a_discarded_step_follow_fmi3() {
    let lib = Lib::open("dahlquist");
    let (term, discard) = (lib.vr("terminate_at"), lib.vr("fail.discard_at"));
    let c = lib.started(106, |lib, c| {
        assert_eq!(lib.set_f64(c, &[term], &[0.5]), OK)
    });
    for n in 0..5 {
        assert_eq!(lib.step(c, n as f64 * 0.1, 0.1).0, OK);
    }
    let t = 5.0 * 0.1;
    // The step that would pass 0.5 s is not taken: fmi3OK, terminateSimulation, and the
    // FMU still at t (no early return: the importer did not allow it).
    let last = lib.get_f64(c, &[0], 1).1[0];
    assert_eq!(lib.step(c, last, 0.1), Step(OK, true, false, last));
    assert!((last - t).abs() < 1e-12);
    let terminate: Plain = lib.sym("fmi3Terminate");
    // SAFETY: `c` is live.
    assert_eq!(unsafe { terminate(c) }, OK);
    lib.free(c);

    let d = lib.started(107, |lib, c| {
        assert_eq!(lib.set_f64(c, &[discard], &[0.15]), OK)
    });
    assert_eq!(lib.step(d, 0.0, 0.1).0, OK);
    assert_eq!(lib.step(d, 0.1, 0.1), Step(DISCARD, false, false, 0.1));
    assert!(logged(107).contains("discarded"), "{}", logged(107));
    lib.free(d);
}

#[test]
fn a_state_saved_serialized_and_restored_replays_the_outputs() {
    let lib = Lib::open("dahlquist");
    let x = lib.vr("x");
    let get_state: GetState = lib.sym("fmi3GetFMUState");
    let set_state: SetState = lib.sym("fmi3SetFMUState");
    let size: StateSize = lib.sym("fmi3SerializedFMUStateSize");
    let serialize: Serialize = lib.sym("fmi3SerializeFMUState");
    let deserialize: Deserialize = lib.sym("fmi3DeserializeFMUState");
    let run = |c: Fmi3Instance, from: usize| -> Vec<f64> {
        (from..from + 10)
            .map(|n| {
                assert_eq!(lib.step(c, n as f64 * 0.1, 0.1).0, OK);
                lib.get_f64(c, &[x], 1).1[0]
            })
            .collect()
    };
    let a = lib.started(108, |_, _| {});
    run(a, 0);
    let mut state = std::ptr::null_mut();
    // SAFETY: `a` is live; `state` is an out-argument.
    assert_eq!(unsafe { get_state(a, &mut state) }, OK);
    let mut n = 0usize;
    // SAFETY: `state` is a live state of this library.
    assert_eq!(unsafe { size(a, state, &mut n) }, OK);
    let mut bytes = vec![0u8; n];
    // SAFETY: the buffer holds `n` bytes.
    assert_eq!(unsafe { serialize(a, state, bytes.as_mut_ptr(), n) }, OK);
    // SAFETY: the buffer holds more than the `n - 1` bytes passed; too small a size is
    // refused, not overrun.
    let short = unsafe { serialize(a, state, bytes.as_mut_ptr(), n - 1) };
    assert_eq!(short, ERROR);
    let first = run(a, 10);
    // SAFETY: `state` is live.
    assert_eq!(unsafe { set_state(a, state) }, OK);
    assert_eq!(run(a, 10), first);
    assert!(first[0] != first[9]);

    let b = lib.instantiate_with(&lib.token(), 109, false);
    let mut restored = std::ptr::null_mut();
    // SAFETY: the `n` bytes are a serialized state of this FMU.
    let read = unsafe { deserialize(b, bytes.as_ptr(), n, &mut restored) };
    assert_eq!(read, OK);
    // SAFETY: `restored` is live.
    assert_eq!(unsafe { set_state(b, restored) }, OK);
    assert_eq!(run(b, 10), first);
    lib.free(a);
    lib.free(b);
}
