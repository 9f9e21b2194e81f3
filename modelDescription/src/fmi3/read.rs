//! Reading an FMI 3.0 `modelDescription.xml` (FMI 3.0.2 section 2.4, schema
//! `fmi3ModelDescription.xsd` and the files it includes) with the pull parser shared with
//! the FMI 2.0 reader: one pass, linear in the input, the same limits and error positions.
//!
//! The schema's value types are checked here: every numeric `start`, `min` and `max` must be
//! a value of its variable's type (an `Int8` start of 300 is refused), Binary starts must be
//! hexadecimal, a `<Dimension>` has exactly one of `start` and `valueReference`.
//! `<Annotations>` (anywhere), `<Alias>` and `Terminals`-style unknown root children are
//! skipped; the standard's further rules are checked by [`ModelDescription3::validate`].

use super::model::*;
use crate::error::{ParseError, ParseErrorKind};
use crate::xml::pull::{document, unexpected, Dialect, Element, Parser, MAX_VARIABLES};
use crate::xml::text::*;

/// Reads a complete FMI 3.0 model description.
pub(crate) fn read(source: &str) -> Result<ModelDescription3, ParseError> {
    let dialect = Dialect {
        variable_tag: None,
        annotations_anywhere: true,
    };
    document(source, dialect, |p, e, empty| p.root3(e, empty))
}

/// The range of an integer type and the words for an error about it.
fn integer_range(ty: Type3) -> (i128, i128, &'static str) {
    match ty {
        Type3::Int8 => (
            i8::MIN.into(),
            i8::MAX.into(),
            "an 8-bit integer (xs:byte, -128 to 127)",
        ),
        Type3::UInt8 => (
            0,
            u8::MAX.into(),
            "an unsigned 8-bit integer (xs:unsignedByte, 0 to 255)",
        ),
        Type3::Int16 => (
            i16::MIN.into(),
            i16::MAX.into(),
            "a 16-bit integer (xs:short, -32768 to 32767)",
        ),
        Type3::UInt16 => (
            0,
            u16::MAX.into(),
            "an unsigned 16-bit integer (xs:unsignedShort, 0 to 65535)",
        ),
        Type3::Int32 => (
            i32::MIN.into(),
            i32::MAX.into(),
            "a 32-bit integer (xs:int)",
        ),
        Type3::UInt32 => (
            0,
            u32::MAX.into(),
            "an unsigned 32-bit integer (xs:unsignedInt)",
        ),
        Type3::UInt64 => (
            0,
            u64::MAX.into(),
            "an unsigned 64-bit integer (xs:unsignedLong)",
        ),
        // Int64 and Enumeration (xs:long).
        _ => (
            i64::MIN.into(),
            i64::MAX.into(),
            "a 64-bit integer (xs:long)",
        ),
    }
}

/// A float of `ty` (Float32: finite values within the range of `f32`, xs:float).
fn parse_float(ty: Type3, s: &str) -> Option<f64> {
    let x = parse_double(s)?;
    (ty != Type3::Float32 || !x.is_finite() || x.abs() <= f64::from(f32::MAX)).then_some(x)
}

fn float_expected(ty: Type3) -> &'static str {
    if ty == Type3::Float32 {
        "a 32-bit float (xs:float)"
    } else {
        "a real number (xs:double)"
    }
}

/// An integer of `ty` (one of the eight integer types or Enumeration).
fn parse_int(ty: Type3, s: &str) -> Option<i128> {
    let (lo, hi, _) = integer_range(ty);
    parse_integer(s).filter(|v| (lo..=hi).contains(v))
}

impl<'a> Element<'a> {
    /// A space-separated list attribute (`xs:list`); an item that `parse` refuses is the
    /// error's value.
    fn list<T>(
        &self,
        key: &str,
        expected: &'static str,
        parse: impl Fn(&str) -> Option<T>,
    ) -> Result<Option<Vec<T>>, ParseError> {
        let Some(v) = self.get(key) else {
            return Ok(None);
        };
        v.split_ascii_whitespace()
            .map(|item| {
                parse(item).ok_or_else(|| {
                    self.error(ParseErrorKind::InvalidValue {
                        value: item.to_string(),
                        expected,
                    })
                    .in_attribute(key)
                })
            })
            .collect::<Result<Vec<T>, _>>()
            .map(Some)
    }

    /// `min` or `max` of a variable or type of `ty`, checked against the type, kept as
    /// written (None for the types without them).
    fn bound(&self, key: &str, ty: Type3) -> Result<Option<String>, ParseError> {
        if ty.is_float() {
            self.typed(key, float_expected(ty), |s| parse_float(ty, s))?;
        } else if ty.is_integer() || ty == Type3::Enumeration {
            self.typed(key, integer_range(ty).2, |s| parse_int(ty, s))?;
        } else {
            return Ok(None);
        }
        Ok(self.opt_string(key))
    }

    /// The `start` attribute of a variable of `ty`, each value checked against the type.
    fn start3(&self, ty: Type3) -> Result<Option<Start3>, ParseError> {
        Ok(match ty {
            t if t.is_float() => self
                .list("start", float_expected(t), |s| parse_float(t, s))?
                .map(Start3::Float),
            t if t.is_integer() || t == Type3::Enumeration => self
                .list("start", integer_range(t).2, |s| parse_int(t, s))?
                .map(Start3::Integer),
            Type3::Boolean => self
                .list("start", "a boolean (true, false, 1 or 0)", parse_bool)?
                .map(Start3::Boolean),
            Type3::Binary => self
                .list("start", "hexadecimal bytes (xs:hexBinary)", parse_hex)?
                .map(Start3::Binary),
            // String starts are `<Start>` children; Clocks have none.
            _ => None,
        })
    }

    /// The attributes every interface element has (section 2.4.2).
    fn interface(&self) -> Result<Interface3, ParseError> {
        Ok(Interface3 {
            model_identifier: self.req_string("modelIdentifier")?,
            needs_execution_tool: self.flag("needsExecutionTool")?,
            can_be_instantiated_only_once_per_process: self
                .flag("canBeInstantiatedOnlyOncePerProcess")?,
            can_get_and_set_fmu_state: self.flag("canGetAndSetFMUState")?,
            can_serialize_fmu_state: self.flag("canSerializeFMUState")?,
            provides_directional_derivatives: self.flag("providesDirectionalDerivatives")?,
            provides_adjoint_derivatives: self.flag("providesAdjointDerivatives")?,
            provides_per_element_dependencies: self.flag("providesPerElementDependencies")?,
        })
    }
}

/// The variable type of a `ModelVariables` child element, e.g. `Float64`.
fn variable_type(name: &str) -> Option<Type3> {
    Type3::ALL.into_iter().find(|t| t.element_name() == name)
}

/// The base type of a `TypeDefinitions` child element, e.g. `Float64Type`.
fn definition_type(name: &str) -> Option<Type3> {
    variable_type(name.strip_suffix("Type")?)
}

impl<'a> Parser<'a> {
    fn root3(&mut self, e: Element<'a>, empty: bool) -> Result<ModelDescription3, ParseError> {
        let mut md = ModelDescription3 {
            fmi_version: e.req_string("fmiVersion")?,
            model_name: e.req_string("modelName")?,
            instantiation_token: e.req_string("instantiationToken")?,
            description: e.opt_string("description"),
            author: e.opt_string("author"),
            version: e.opt_string("version"),
            copyright: e.opt_string("copyright"),
            license: e.opt_string("license"),
            generation_tool: e.opt_string("generationTool"),
            generation_date_and_time: e.opt_string("generationDateAndTime"),
            variable_naming_convention: e
                .opt_enum("variableNamingConvention", "\"flat\" or \"structured\"")?,
            ..ModelDescription3::default()
        };
        self.root_children(&e, empty, |p, c, empty| {
            match c.name.as_str() {
                "ModelExchange" => {
                    md.model_exchange = Some(c.interface()?);
                    p.leaf(&c, empty)?;
                }
                "ScheduledExecution" => {
                    md.scheduled_execution = Some(c.interface()?);
                    p.leaf(&c, empty)?;
                }
                "CoSimulation" => {
                    md.co_simulation = Some(co_simulation(&c)?);
                    p.leaf(&c, empty)?;
                }
                "UnitDefinitions" => md.unit_definitions = p.unit_definitions(&c, empty)?,
                "TypeDefinitions" => md.type_definitions = p.type_definitions3(&c, empty)?,
                "LogCategories" => md.log_categories = p.log_categories(&c, empty)?,
                "DefaultExperiment" => {
                    md.default_experiment = Some(p.default_experiment(&c, empty)?)
                }
                "ModelVariables" => md.model_variables = p.model_variables3(&c, empty)?,
                "ModelStructure" => md.model_structure = p.model_structure3(&c, empty)?,
                // Terminals and icons live in their own files (section 2.4.9); an element
                // of a later minor version is skipped as well.
                _ => p.skip(&c, empty)?,
            }
            Ok(())
        })?;
        Ok(md)
    }

    fn type_definitions3(
        &mut self,
        e: &Element<'a>,
        empty: bool,
    ) -> Result<Vec<TypeDefinition3>, ParseError> {
        let mut types = Vec::new();
        self.children(e, empty, |p, t, empty| {
            let Some(ty) = definition_type(&t.name) else {
                return Err(unexpected(t));
            };
            let float = ty.is_float();
            let mut def = TypeDefinition3 {
                name: t.req_string("name")?,
                ty,
                description: t.opt_string("description"),
                quantity: t.opt_string("quantity"),
                unit: t.opt_string("unit").filter(|_| float),
                display_unit: t.opt_string("displayUnit").filter(|_| float),
                min: t.bound("min", ty)?,
                max: t.bound("max", ty)?,
                nominal: if float { t.opt_f64("nominal")? } else { None },
                items: Vec::new(),
            };
            if ty == Type3::Enumeration {
                p.children(&t, empty, |p, i, empty| {
                    if i.name != "Item" {
                        return Err(unexpected(i));
                    }
                    let value = i
                        .typed("value", integer_range(Type3::Int64).2, |s| {
                            parse_integer(s).and_then(|v| i64::try_from(v).ok())
                        })?
                        .ok_or_else(|| {
                            i.error(ParseErrorKind::MissingAttribute)
                                .in_attribute("value")
                        })?;
                    def.items
                        .push((i.req_string("name")?, value, i.opt_string("description")));
                    p.leaf(&i, empty)
                })?;
                if def.items.is_empty() {
                    return Err(t.error(ParseErrorKind::MissingElement { child: "Item" }));
                }
            } else {
                p.leaf(&t, empty)?;
            }
            types.push(def);
            Ok(())
        })?;
        Ok(types)
    }

    fn model_variables3(
        &mut self,
        e: &Element<'a>,
        empty: bool,
    ) -> Result<Vec<Variable3>, ParseError> {
        let mut vars = Vec::new();
        self.children(e, empty, |p, v, empty| {
            let Some(ty) = variable_type(&v.name) else {
                return Err(unexpected(v));
            };
            if vars.len() == MAX_VARIABLES {
                return Err(v.error(ParseErrorKind::Xml(format!(
                    "more than {MAX_VARIABLES} variables, this reader's limit"
                ))));
            }
            vars.push(p.variable3(v, empty, ty)?);
            Ok(())
        })?;
        Ok(vars)
    }

    fn variable3(
        &mut self,
        v: Element<'a>,
        empty: bool,
        ty: Type3,
    ) -> Result<Variable3, ParseError> {
        let name = v.req_string("name")?;
        // Errors inside the variable name it (built only on the error path).
        let named = |mut err: ParseError| {
            let context = format!("{} name=\"{name}\"", v.name);
            err.element = Some(match err.element.take() {
                Some(e) if e != v.name => format!("{context}/{e}"),
                _ => context,
            });
            err
        };
        let mut var = self
            .variable_attributes(&v, name.clone(), ty)
            .map_err(named)?;
        let mut starts: Option<Start3> = None;
        self.children(&v, empty, |p, c, empty| {
            match c.name.as_str() {
                "Dimension" => var.dimensions.push(dimension(&c)?),
                "Alias" => return p.skip(&c, empty),
                "Start" if ty == Type3::String => {
                    let value = c.req_string("value")?;
                    match starts.get_or_insert(Start3::String(Vec::new())) {
                        Start3::String(list) => list.push(value),
                        _ => unreachable!("String starts are strings"),
                    }
                }
                "Start" if ty == Type3::Binary => {
                    let value = c
                        .typed("value", "hexadecimal bytes (xs:hexBinary)", parse_hex)?
                        .ok_or_else(|| {
                            c.error(ParseErrorKind::MissingAttribute)
                                .in_attribute("value")
                        })?;
                    match starts.get_or_insert(Start3::Binary(Vec::new())) {
                        Start3::Binary(list) => list.push(value),
                        _ => unreachable!("Binary starts are bytes"),
                    }
                }
                _ => return Err(unexpected(c)),
            }
            p.leaf(&c, empty)
        })
        .map_err(named)?;
        if let Some(children) = starts {
            if var.start.is_some() {
                return Err(named(v.error(ParseErrorKind::Constraint(
                    "the start value is given twice: as the `start` attribute and as <Start> children"
                        .into(),
                ))));
            }
            var.start = Some(children);
        }
        Ok(var)
    }

    /// The attributes of a variable element of type `ty` (only those its type has).
    fn variable_attributes(
        &self,
        v: &Element<'a>,
        name: String,
        ty: Type3,
    ) -> Result<Variable3, ParseError> {
        let float = ty.is_float();
        let clock = ty == Type3::Clock;
        let mut var = Variable3::new(name, v.req_u32("valueReference")?, ty);
        var.description = v.opt_string("description");
        var.causality = v
            .opt_enum(
                "causality",
                "parameter, calculatedParameter, structuralParameter, input, output, local or independent",
            )?
            .unwrap_or_default();
        var.variability = v.opt_enum(
            "variability",
            "constant, fixed, tunable, discrete or continuous",
        )?;
        var.can_handle_multiple_set_per_time_instant =
            v.opt_bool("canHandleMultipleSetPerTimeInstant")?;
        var.clocks = v
            .typed(
                "clocks",
                "a space-separated list of value references",
                parse_u32_list,
            )?
            .unwrap_or_default();
        var.declared_type = v.opt_string("declaredType");
        if ty == Type3::Enumeration && var.declared_type.is_none() {
            return Err(v
                .error(ParseErrorKind::MissingAttribute)
                .in_attribute("declaredType"));
        }
        if !clock {
            var.initial = v.opt_enum("initial", "exact, approx or calculated")?;
            var.intermediate_update = v.flag("intermediateUpdate")?;
            var.previous = v.opt_u32("previous")?;
        }
        if float || ty.is_integer() || ty == Type3::Enumeration {
            var.quantity = v.opt_string("quantity");
            var.min = v.bound("min", ty)?;
            var.max = v.bound("max", ty)?;
        }
        if float {
            var.unit = v.opt_string("unit");
            var.display_unit = v.opt_string("displayUnit");
            var.nominal = v.typed("nominal", float_expected(ty), |s| parse_float(ty, s))?;
            var.derivative = v.opt_u32("derivative")?;
            var.reinit = v.flag("reinit")?;
        }
        if ty == Type3::Binary {
            var.mime_type = v.opt_string("mimeType");
            var.max_size = v.typed(
                "maxSize",
                "a non-negative integer (the largest size in bytes)",
                |s| parse_integer(s).and_then(|n| u64::try_from(n).ok()),
            )?;
        }
        var.start = v.start3(ty)?;
        Ok(var)
    }

    fn model_structure3(
        &mut self,
        e: &Element<'a>,
        empty: bool,
    ) -> Result<ModelStructure3, ParseError> {
        let mut ms = ModelStructure3::default();
        self.children(e, empty, |p, u, empty| {
            let target = match u.name.as_str() {
                "Output" => &mut ms.outputs,
                "ContinuousStateDerivative" => &mut ms.continuous_state_derivatives,
                "ClockedState" => &mut ms.clocked_states,
                "InitialUnknown" => &mut ms.initial_unknowns,
                "EventIndicator" => &mut ms.event_indicators,
                _ => return Err(unexpected(u)),
            };
            target.push(Unknown3 {
                value_reference: u.req_u32("valueReference")?,
                dependencies: u.typed(
                    "dependencies",
                    "a space-separated list of value references",
                    parse_u32_list,
                )?,
                dependencies_kind: u.list(
                    "dependenciesKind",
                    "one of dependent, constant, fixed, tunable, discrete",
                    |s| {
                        matches!(
                            s,
                            "dependent" | "constant" | "fixed" | "tunable" | "discrete"
                        )
                        .then(|| s.to_string())
                    },
                )?,
            });
            p.leaf(&u, empty)
        })?;
        Ok(ms)
    }
}

fn co_simulation(c: &Element<'_>) -> Result<CoSimulation3, ParseError> {
    Ok(CoSimulation3 {
        common: c.interface()?,
        can_handle_variable_communication_step_size: c
            .flag("canHandleVariableCommunicationStepSize")?,
        fixed_internal_step_size: c.opt_f64("fixedInternalStepSize")?,
        max_output_derivative_order: c.opt_u32("maxOutputDerivativeOrder")?.unwrap_or(0),
        recommended_intermediate_input_smoothness: c
            .opt_i32("recommendedIntermediateInputSmoothness")?
            .unwrap_or(0),
        provides_intermediate_update: c.flag("providesIntermediateUpdate")?,
        might_return_early_from_do_step: c.flag("mightReturnEarlyFromDoStep")?,
        can_return_early_after_intermediate_update: c
            .flag("canReturnEarlyAfterIntermediateUpdate")?,
        has_event_mode: c.flag("hasEventMode")?,
        provides_evaluate_discrete_states: c.flag("providesEvaluateDiscreteStates")?,
    })
}

/// One `<Dimension>`: exactly one of `start` (a fixed, non-negative size) and
/// `valueReference` (section 2.4.7.3).
fn dimension(c: &Element<'_>) -> Result<Dimension, ParseError> {
    let start = c.typed(
        "start",
        "a non-negative integer (the size of an array dimension)",
        |s| parse_integer(s).and_then(|n| u64::try_from(n).ok()),
    )?;
    let vr = c.typed(
        "valueReference",
        "a non-negative 32-bit integer (the value reference of the variable holding the size)",
        parse_u32,
    )?;
    match (start, vr) {
        (Some(n), None) => Ok(Dimension::Start(n)),
        (None, Some(vr)) => Ok(Dimension::ValueReference(vr)),
        (Some(_), Some(_)) => Err(c.error(ParseErrorKind::Constraint(
            "a <Dimension> has both `start` and `valueReference`; it needs exactly one: the \
             fixed size, or the value reference of the variable holding the size"
                .into(),
        ))),
        (None, None) => Err(c.error(ParseErrorKind::Constraint(
            "a <Dimension> has neither `start` nor `valueReference`; it needs exactly one: \
             the fixed size, or the value reference of the variable holding the size"
                .into(),
        ))),
    }
}
