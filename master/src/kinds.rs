//! The master's four value kinds (Real, Integer, Boolean, String; FMI 2.0.2 section 2.2.7):
//! their names, their index among the per-kind buffers of the exchange and of the FMI 3.0
//! scalar view, and the conversion of a parameter value to a variable's kind. Beneath both
//! the system (which checks connections and parameters) and the FMI 3.0 view (which folds
//! the 15 types of FMI 3.0 onto these four).

use crate::ssp::Value;
use model_description::{ScalarVariable, ValueKind};

/// The name of a base type.
pub fn kind_name(k: ValueKind) -> &'static str {
    match k {
        ValueKind::Real => "Real",
        ValueKind::Integer => "Integer",
        ValueKind::Boolean => "Boolean",
        ValueKind::String => "String",
    }
}

/// The index of a base type among the four (Real, Integer, Boolean, String), for the
/// per-type buffers of the exchange and of the FMI 3.0 scalar view.
pub fn kind_index(k: ValueKind) -> usize {
    match k {
        ValueKind::Real => 0,
        ValueKind::Integer => 1,
        ValueKind::Boolean => 2,
        ValueKind::String => 3,
    }
}

/// Converts `value` to the type of `var`, or says why it cannot.
pub fn typed_value(var: &ScalarVariable, value: &Value) -> Result<Value, String> {
    let k = var.value_kind();
    Ok(match (k, value) {
        (ValueKind::Real, Value::Real(x)) => Value::Real(*x),
        (ValueKind::Real, Value::Integer(x)) => Value::Real(*x as f64),
        (ValueKind::Integer, Value::Integer(x)) => Value::Integer(*x),
        (ValueKind::Boolean, Value::Boolean(x)) => Value::Boolean(*x),
        (ValueKind::String, Value::String(x)) => Value::String(x.clone()),
        (_, Value::String(text)) => parse_value(k, text)?,
        (k, v) => {
            return Err(format!(
                "the variable is {} but the value {v} is not",
                kind_name(k)
            ))
        }
    })
}

/// Parses `text` as a value of base type `kind` (Booleans: `true`/`false`/`1`/`0`).
pub fn parse_value(kind: ValueKind, text: &str) -> Result<Value, String> {
    let t = text.trim();
    match kind {
        ValueKind::Real => t
            .parse::<f64>()
            .map(Value::Real)
            .map_err(|_| format!("{text:?} is not a Real number")),
        ValueKind::Integer => t
            .parse::<i32>()
            .map(Value::Integer)
            .map_err(|_| format!("{text:?} is not a 32-bit Integer")),
        ValueKind::Boolean => match t {
            "true" | "1" => Ok(Value::Boolean(true)),
            "false" | "0" => Ok(Value::Boolean(false)),
            _ => Err(format!("{text:?} is not a Boolean (true, false, 1, 0)")),
        },
        ValueKind::String => Ok(Value::String(text.to_string())),
    }
}
