//! Values of FMI 3.0 variables as the importer holds them: one typed vector per variable
//! ([`Held`]), converted to and from the master's four value kinds as the table of
//! [`super::view`] says, with every narrowing checked.

use crate::hex::{hex, unhex};
use model_description::fmi3::{Start3, Type3};
use std::ffi::CString;

/// The values of one variable (all its elements), in its FMI 3.0 type.
#[derive(Debug, Clone, PartialEq)]
pub enum Held {
    /// Float32.
    F32(Vec<f32>),
    /// Float64.
    F64(Vec<f64>),
    /// Int8.
    I8(Vec<i8>),
    /// UInt8.
    U8(Vec<u8>),
    /// Int16.
    I16(Vec<i16>),
    /// UInt16.
    U16(Vec<u16>),
    /// Int32.
    I32(Vec<i32>),
    /// UInt32.
    U32(Vec<u32>),
    /// Int64, and Enumeration (read and written as Int64, FMI 3.0 section 2.4.7.3).
    I64(Vec<i64>),
    /// UInt64.
    U64(Vec<u64>),
    /// Boolean, one byte each (0 false).
    Bool(Vec<u8>),
    /// String.
    Str(Vec<CString>),
    /// Binary.
    Bin(Vec<Vec<u8>>),
}

fn range<T: TryFrom<i128>>(x: i128, ty: &str) -> Result<T, String> {
    T::try_from(x).map_err(|_| format!("{x} is out of the range of {ty}"))
}

impl Held {
    /// `n` zero values (false, empty texts, empty binaries) of type `ty`.
    pub fn zeros(ty: Type3, n: usize) -> Held {
        match ty {
            Type3::Float32 => Held::F32(vec![0.0; n]),
            Type3::Float64 => Held::F64(vec![0.0; n]),
            Type3::Int8 => Held::I8(vec![0; n]),
            Type3::UInt8 => Held::U8(vec![0; n]),
            Type3::Int16 => Held::I16(vec![0; n]),
            Type3::UInt16 => Held::U16(vec![0; n]),
            Type3::Int32 => Held::I32(vec![0; n]),
            Type3::UInt32 => Held::U32(vec![0; n]),
            Type3::Int64 | Type3::Enumeration => Held::I64(vec![0; n]),
            Type3::UInt64 => Held::U64(vec![0; n]),
            Type3::Boolean | Type3::Clock => Held::Bool(vec![0; n]),
            Type3::String => Held::Str(vec![CString::default(); n]),
            Type3::Binary => Held::Bin(vec![Vec::new(); n]),
        }
    }

    /// The start values of a variable of type `ty` with `n` elements: the list as given
    /// (one value is repeated for every element), zeros without a start.
    pub fn from_start(ty: Type3, start: Option<&Start3>, n: usize) -> Result<Held, String> {
        let mut h = Held::zeros(ty, n);
        let Some(s) = start else { return Ok(h) };
        let m = s.len();
        if m != 1 && m != n {
            return Err(format!("{m} start values for {n} elements"));
        }
        let pick = |k: usize| if m == 1 { 0 } else { k };
        for k in 0..n {
            match (s, &mut h) {
                (Start3::Float(v), Held::F32(o)) => o[k] = v[pick(k)] as f32,
                (Start3::Float(v), Held::F64(o)) => o[k] = v[pick(k)],
                (Start3::Integer(v), Held::I8(o)) => o[k] = range(v[pick(k)], "Int8")?,
                (Start3::Integer(v), Held::U8(o)) => o[k] = range(v[pick(k)], "UInt8")?,
                (Start3::Integer(v), Held::I16(o)) => o[k] = range(v[pick(k)], "Int16")?,
                (Start3::Integer(v), Held::U16(o)) => o[k] = range(v[pick(k)], "UInt16")?,
                (Start3::Integer(v), Held::I32(o)) => o[k] = range(v[pick(k)], "Int32")?,
                (Start3::Integer(v), Held::U32(o)) => o[k] = range(v[pick(k)], "UInt32")?,
                (Start3::Integer(v), Held::I64(o)) => o[k] = range(v[pick(k)], "Int64")?,
                (Start3::Integer(v), Held::U64(o)) => o[k] = range(v[pick(k)], "UInt64")?,
                (Start3::Boolean(v), Held::Bool(o)) => o[k] = v[pick(k)] as u8,
                (Start3::String(v), Held::Str(o)) => {
                    o[k] = CString::new(v[pick(k)].as_str())
                        .map_err(|_| "a String start value contains a NUL byte".to_string())?
                }
                (Start3::Binary(v), Held::Bin(o)) => o[k] = v[pick(k)].clone(),
                _ => {
                    return Err(format!(
                        "start values of the wrong type for {}",
                        ty.element_name()
                    ))
                }
            }
        }
        Ok(h)
    }

    /// Number of values.
    pub fn len(&self) -> usize {
        match self {
            Held::F32(v) => v.len(),
            Held::F64(v) => v.len(),
            Held::I8(v) => v.len(),
            Held::U8(v) | Held::Bool(v) => v.len(),
            Held::I16(v) => v.len(),
            Held::U16(v) => v.len(),
            Held::I32(v) => v.len(),
            Held::U32(v) => v.len(),
            Held::I64(v) => v.len(),
            Held::U64(v) => v.len(),
            Held::Str(v) => v.len(),
            Held::Bin(v) => v.len(),
        }
    }

    /// True when there are no values.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Appends the values of `other` (of the same type; a different type is an error).
    pub fn extend_from(&mut self, other: &Held) -> Result<(), String> {
        match (self, other) {
            (Held::F32(a), Held::F32(b)) => a.extend_from_slice(b),
            (Held::F64(a), Held::F64(b)) => a.extend_from_slice(b),
            (Held::I8(a), Held::I8(b)) => a.extend_from_slice(b),
            (Held::U8(a), Held::U8(b)) => a.extend_from_slice(b),
            (Held::I16(a), Held::I16(b)) => a.extend_from_slice(b),
            (Held::U16(a), Held::U16(b)) => a.extend_from_slice(b),
            (Held::I32(a), Held::I32(b)) => a.extend_from_slice(b),
            (Held::U32(a), Held::U32(b)) => a.extend_from_slice(b),
            (Held::I64(a), Held::I64(b)) => a.extend_from_slice(b),
            (Held::U64(a), Held::U64(b)) => a.extend_from_slice(b),
            (Held::Bool(a), Held::Bool(b)) => a.extend_from_slice(b),
            (Held::Str(a), Held::Str(b)) => a.extend_from_slice(b),
            (Held::Bin(a), Held::Bin(b)) => a.extend_from_slice(b),
            _ => return Err("values of two types in one call".into()),
        }
        Ok(())
    }

    /// Value `k` as a Real.
    pub fn real(&self, k: usize) -> Result<f64, String> {
        match self {
            Held::F64(v) => Ok(v[k]),
            Held::F32(v) => Ok(v[k] as f64),
            _ => Err("not a float variable".into()),
        }
    }

    /// Sets value `k` from a Real (a Float32 is rounded to the nearest f32).
    pub fn set_real(&mut self, k: usize, x: f64) -> Result<(), String> {
        match self {
            Held::F64(v) => v[k] = x,
            Held::F32(v) => v[k] = x as f32,
            _ => return Err("not a float variable".into()),
        }
        Ok(())
    }

    /// Value `k` as an Integer (Enumeration values beyond 32 bits are an error).
    pub fn integer(&self, k: usize) -> Result<i32, String> {
        Ok(match self {
            Held::I8(v) => v[k] as i32,
            Held::U8(v) => v[k] as i32,
            Held::I16(v) => v[k] as i32,
            Held::U16(v) => v[k] as i32,
            Held::I32(v) => v[k],
            Held::I64(v) => range(v[k] as i128, "the master's 32-bit Integer")?,
            _ => return Err("not an integer variable carried as Integer".into()),
        })
    }

    /// Sets value `k` from an Integer, refusing values out of the type's range.
    pub fn set_integer(&mut self, k: usize, x: i32) -> Result<(), String> {
        let x = x as i128;
        match self {
            Held::I8(v) => v[k] = range(x, "Int8")?,
            Held::U8(v) => v[k] = range(x, "UInt8")?,
            Held::I16(v) => v[k] = range(x, "Int16")?,
            Held::U16(v) => v[k] = range(x, "UInt16")?,
            Held::I32(v) => v[k] = range(x, "Int32")?,
            Held::I64(v) => v[k] = range(x, "Int64")?,
            _ => return Err("not an integer variable carried as Integer".into()),
        }
        Ok(())
    }

    /// Value `k` as a Boolean.
    pub fn boolean(&self, k: usize) -> Result<bool, String> {
        match self {
            Held::Bool(v) => Ok(v[k] != 0),
            _ => Err("not a Boolean variable".into()),
        }
    }

    /// Sets value `k` from a Boolean.
    pub fn set_boolean(&mut self, k: usize, x: bool) -> Result<(), String> {
        match self {
            Held::Bool(v) => v[k] = x as u8,
            _ => return Err("not a Boolean variable".into()),
        }
        Ok(())
    }

    /// Value `k` as text: a String as is, UInt32/Int64/UInt64 in decimal, Binary in hex.
    pub fn text(&self, k: usize, out: &mut String) -> Result<(), String> {
        out.clear();
        match self {
            Held::Str(v) => out.push_str(&v[k].to_string_lossy()),
            Held::U32(v) => out.push_str(&v[k].to_string()),
            Held::I64(v) => out.push_str(&v[k].to_string()),
            Held::U64(v) => out.push_str(&v[k].to_string()),
            Held::Bin(v) => out.push_str(&hex(&v[k])),
            _ => return Err("not a variable carried as text".into()),
        }
        Ok(())
    }

    /// Sets value `k` from text (decimal integers, hexadecimal binaries), refusing text
    /// that is not a value of the type.
    pub fn set_text(&mut self, k: usize, x: &str) -> Result<(), String> {
        let int = |ty: &str| {
            x.trim()
                .parse::<i128>()
                .map_err(|_| format!("{x:?} is not an integer ({ty})"))
        };
        match self {
            Held::Str(v) => {
                v[k] = CString::new(x).map_err(|_| format!("{x:?} contains a NUL byte"))?
            }
            Held::U32(v) => v[k] = range(int("UInt32")?, "UInt32")?,
            Held::I64(v) => v[k] = range(int("Int64")?, "Int64")?,
            Held::U64(v) => v[k] = range(int("UInt64")?, "UInt64")?,
            Held::Bin(v) => v[k] = unhex(x)?,
            _ => return Err("not a variable carried as text".into()),
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn narrowing_is_checked_and_widening_is_exact() {
        let mut h = Held::zeros(Type3::Int8, 2);
        assert!(h.set_integer(0, 127).is_ok());
        assert!(h.set_integer(1, 128).unwrap_err().contains("Int8"));
        assert_eq!(h.integer(0), Ok(127));
        let mut f = Held::zeros(Type3::Float32, 1);
        f.set_real(0, 0.1).unwrap();
        assert_eq!(f.real(0).unwrap(), 0.1f32 as f64);
        let mut u = Held::zeros(Type3::UInt64, 1);
        u.set_text(0, "18446744073709551615").unwrap();
        let mut s = String::new();
        u.text(0, &mut s).unwrap();
        assert_eq!(s, "18446744073709551615");
        assert!(u.set_text(0, "-1").is_err());
        let mut e = Held::zeros(Type3::Enumeration, 1);
        if let Held::I64(v) = &mut e {
            v[0] = 1 << 40;
        }
        assert!(e.integer(0).is_err());
    }

    #[test]
    fn start_values_repeat_a_single_value_and_refuse_a_wrong_count() {
        let h = Held::from_start(Type3::Float64, Some(&Start3::Float(vec![2.5])), 3).unwrap();
        assert_eq!(h, Held::F64(vec![2.5; 3]));
        assert!(Held::from_start(Type3::Float64, Some(&Start3::Float(vec![1.0, 2.0])), 3).is_err());
        let b =
            Held::from_start(Type3::Binary, Some(&Start3::Binary(vec![vec![1, 2]])), 1).unwrap();
        let mut s = String::new();
        b.text(0, &mut s).unwrap();
        assert_eq!(s, "0102");
    }
}
