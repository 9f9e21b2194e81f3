//! The exchange of every base type along connections: two all-types fixtures, a -> b, with
//! a's Real, Integer, Boolean and String outputs connected to b's inputs. With the fixture's
//! parameters (p_real 2, p_int 3, p_bool false, p_str "p") and a's own inputs at their
//! start values (0.5, 1, true, "u"), after k steps at t_k = k/4 (tests/units/alltypes):
//!
//! * a: y_real = 1 + sin t_k, y_int = 3 + k, y_bool = true xor (k odd), y_str = "p/u/k";
//! * b, which sees a's outputs of the same instant (Gauss-Seidel):
//!   y_real = 2 a.y_real + sin t_k, y_int = 3 a.y_int + k, y_bool = a.y_bool xor (k odd),
//!   y_str = "p/" + a.y_str + "/k".
//!
//! Every value is checked exactly (the Real ones are the same floating-point operations).

use crate::common;

use common::*;
use master::{RunOptions, System};

#[test]
fn every_base_type_is_exchanged_along_its_connection() {
    let (_dir, ssd) = system_dir("alltypes_pair.ssd", &["alltypes"]);
    let system = System::load(&ssd).unwrap();
    let names: Vec<&str> = system
        .schedule
        .order()
        .iter()
        .map(|&k| system.components[k].name.as_str())
        .collect();
    assert_eq!(names, ["a", "b"]);
    let t = system.run(&RunOptions::default()).unwrap();
    assert_eq!(t.time, [0.0, 0.25, 0.5, 0.75, 1.0]);
    let (ar, ai, ab, as_) = (
        t.real("a.y_real").unwrap(),
        t.integer("a.y_int").unwrap(),
        t.boolean("a.y_bool").unwrap(),
        t.string("a.y_str").unwrap(),
    );
    let (br, bi, bb, bs) = (
        t.real("b.y_real").unwrap(),
        t.integer("b.y_int").unwrap(),
        t.boolean("b.y_bool").unwrap(),
        t.string("b.y_str").unwrap(),
    );
    for (k, &tk) in t.time.iter().enumerate() {
        let odd = k % 2 == 1;
        assert_eq!(ar[k], 2.0 * 0.5 + tk.sin(), "a.y_real at {tk}");
        assert_eq!(ai[k], 3 + k as i32, "a.y_int at {tk}");
        assert_eq!(ab[k], !odd, "a.y_bool at {tk}");
        assert_eq!(as_[k], format!("p/u/{k}"), "a.y_str at {tk}");
        assert_eq!(br[k], 2.0 * ar[k] + tk.sin(), "b.y_real at {tk}");
        assert_eq!(bi[k], 3 * ai[k] + k as i32, "b.y_int at {tk}");
        assert_eq!(bb[k], ab[k] ^ odd, "b.y_bool at {tk}");
        assert_eq!(bs[k], format!("p/{}/{k}", as_[k]), "b.y_str at {tk}");
    }
}
