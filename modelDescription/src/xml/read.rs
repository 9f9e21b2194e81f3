//! Reading an FMI 2.0 `modelDescription.xml` with the shared pull parser ([`super::pull`]),
//! one pass, linear in the input. Element and attribute names are those of the FMI 2.0
//! schema (`fmi2ModelDescription.xsd` and the files it includes); `VendorAnnotations` and
//! `ScalarVariable/Annotations` are skipped.

use crate::error::{ParseError, ParseErrorKind};
use crate::model::*;
use crate::structure::{DependencyKind, ModelStructure, Unknown};
use crate::variable::*;
use crate::xml::pull::{document, enum_value, unexpected, Dialect, Element, Parser, MAX_VARIABLES};
use crate::xml::text::*;

/// Reads a complete model description.
pub(crate) fn read(source: &str) -> Result<ModelDescription, ParseError> {
    let dialect = Dialect {
        variable_tag: Some("<ScalarVariable"),
        annotations_anywhere: false,
    };
    document(source, dialect, |p, e, empty| p.root(e, empty))
}

impl<'a> Parser<'a> {
    fn root(&mut self, e: Element<'a>, empty: bool) -> Result<ModelDescription, ParseError> {
        let mut md = ModelDescription {
            fmi_version: e.req_string("fmiVersion")?,
            model_name: e.req_string("modelName")?,
            guid: e.req_string("guid")?,
            description: e.opt_string("description"),
            author: e.opt_string("author"),
            version: e.opt_string("version"),
            copyright: e.opt_string("copyright"),
            license: e.opt_string("license"),
            generation_tool: e.opt_string("generationTool"),
            generation_date_and_time: e.opt_string("generationDateAndTime"),
            variable_naming_convention: e
                .opt_enum("variableNamingConvention", "\"flat\" or \"structured\"")?,
            number_of_event_indicators: e.opt_u32("numberOfEventIndicators")?,
            ..ModelDescription::default()
        };
        self.root_children(&e, empty, |p, c, empty| {
            match c.name.as_str() {
                "ModelExchange" => md.model_exchange = Some(p.model_exchange(&c, empty)?),
                "CoSimulation" => md.co_simulation = Some(p.co_simulation(&c, empty)?),
                "UnitDefinitions" => md.unit_definitions = p.unit_definitions(&c, empty)?,
                "TypeDefinitions" => md.type_definitions = p.type_definitions(&c, empty)?,
                "LogCategories" => md.log_categories = p.log_categories(&c, empty)?,
                "DefaultExperiment" => {
                    md.default_experiment = Some(p.default_experiment(&c, empty)?)
                }
                "VendorAnnotations" => p.skip(&c, empty)?,
                "ModelVariables" => md.model_variables = p.model_variables(&c, empty)?,
                "ModelStructure" => md.model_structure = p.model_structure(&c, empty)?,
                _ => return Err(unexpected(c)),
            }
            Ok(())
        })?;
        Ok(md)
    }

    fn source_files(
        &mut self,
        e: &Element<'a>,
        empty: bool,
        files: &mut Vec<String>,
    ) -> Result<(), ParseError> {
        let mut seen = false;
        self.children(e, empty, |p, c, empty| {
            if c.name != "SourceFiles" {
                return Err(unexpected(c));
            }
            if std::mem::replace(&mut seen, true) {
                return Err(c.error(ParseErrorKind::DuplicateElement {
                    child: c.name.clone(),
                }));
            }
            p.children(&c, empty, |p, f, empty| {
                if f.name != "File" {
                    return Err(unexpected(f));
                }
                files.push(f.req_string("name")?);
                p.leaf(&f, empty)
            })
        })
    }

    fn co_simulation(&mut self, e: &Element<'a>, empty: bool) -> Result<CoSimulation, ParseError> {
        let mut cs = CoSimulation {
            model_identifier: e.req_string("modelIdentifier")?,
            needs_execution_tool: e.flag("needsExecutionTool")?,
            can_handle_variable_communication_step_size: e
                .flag("canHandleVariableCommunicationStepSize")?,
            can_interpolate_inputs: e.flag("canInterpolateInputs")?,
            max_output_derivative_order: e.opt_u32("maxOutputDerivativeOrder")?.unwrap_or(0),
            can_run_asynchronuously: e.flag("canRunAsynchronuously")?,
            can_be_instantiated_only_once_per_process: e
                .flag("canBeInstantiatedOnlyOncePerProcess")?,
            can_not_use_memory_management_functions: e
                .flag("canNotUseMemoryManagementFunctions")?,
            can_get_and_set_fmu_state: e.flag("canGetAndSetFMUstate")?,
            can_serialize_fmu_state: e.flag("canSerializeFMUstate")?,
            provides_directional_derivative: e.flag("providesDirectionalDerivative")?,
            source_files: Vec::new(),
        };
        self.source_files(e, empty, &mut cs.source_files)?;
        Ok(cs)
    }

    fn model_exchange(
        &mut self,
        e: &Element<'a>,
        empty: bool,
    ) -> Result<ModelExchange, ParseError> {
        let mut me = ModelExchange {
            model_identifier: e.req_string("modelIdentifier")?,
            needs_execution_tool: e.flag("needsExecutionTool")?,
            completed_integrator_step_not_needed: e.flag("completedIntegratorStepNotNeeded")?,
            can_be_instantiated_only_once_per_process: e
                .flag("canBeInstantiatedOnlyOncePerProcess")?,
            can_not_use_memory_management_functions: e
                .flag("canNotUseMemoryManagementFunctions")?,
            can_get_and_set_fmu_state: e.flag("canGetAndSetFMUstate")?,
            can_serialize_fmu_state: e.flag("canSerializeFMUstate")?,
            provides_directional_derivative: e.flag("providesDirectionalDerivative")?,
            source_files: Vec::new(),
        };
        self.source_files(e, empty, &mut me.source_files)?;
        Ok(me)
    }

    fn type_definitions(
        &mut self,
        e: &Element<'a>,
        empty: bool,
    ) -> Result<Vec<SimpleType>, ParseError> {
        let mut types = Vec::new();
        self.children(e, empty, |p, t, empty| {
            if t.name != "SimpleType" {
                return Err(unexpected(t));
            }
            let mut kind = None;
            p.children(&t, empty, |p, c, empty| {
                if kind.is_some() {
                    return Err(unexpected(c));
                }
                kind = Some(p.simple_type_kind(c, empty)?);
                Ok(())
            })?;
            let kind = kind.ok_or_else(|| {
                t.error(ParseErrorKind::MissingElement {
                    child: "Real|Integer|Boolean|String|Enumeration",
                })
            })?;
            types.push(SimpleType {
                name: t.req_string("name")?,
                description: t.opt_string("description"),
                kind,
            });
            Ok(())
        })?;
        Ok(types)
    }

    fn simple_type_kind(
        &mut self,
        c: Element<'a>,
        empty: bool,
    ) -> Result<SimpleTypeKind, ParseError> {
        let kind = match c.name.as_str() {
            "Real" => SimpleTypeKind::Real {
                quantity: c.opt_string("quantity"),
                unit: c.opt_string("unit"),
                display_unit: c.opt_string("displayUnit"),
                relative_quantity: c.flag("relativeQuantity")?,
                min: c.opt_f64("min")?,
                max: c.opt_f64("max")?,
                nominal: c.opt_f64("nominal")?,
                unbounded: c.flag("unbounded")?,
            },
            "Integer" => SimpleTypeKind::Integer {
                quantity: c.opt_string("quantity"),
                min: c.opt_i32("min")?,
                max: c.opt_i32("max")?,
            },
            "Boolean" => SimpleTypeKind::Boolean,
            "String" => SimpleTypeKind::String,
            "Enumeration" => {
                let mut items = Vec::new();
                self.children(&c, empty, |p, i, empty| {
                    if i.name != "Item" {
                        return Err(unexpected(i));
                    }
                    let value = i.opt_i32("value")?.ok_or_else(|| {
                        i.error(ParseErrorKind::MissingAttribute)
                            .in_attribute("value")
                    })?;
                    items.push(EnumItem {
                        name: i.req_string("name")?,
                        value,
                        description: i.opt_string("description"),
                    });
                    p.leaf(&i, empty)
                })?;
                if items.is_empty() {
                    return Err(c.error(ParseErrorKind::MissingElement { child: "Item" }));
                }
                return Ok(SimpleTypeKind::Enumeration {
                    quantity: c.opt_string("quantity"),
                    items,
                });
            }
            _ => return Err(unexpected(c)),
        };
        self.leaf(&c, empty)?;
        Ok(kind)
    }

    fn model_variables(
        &mut self,
        e: &Element<'a>,
        empty: bool,
    ) -> Result<Vec<ScalarVariable>, ParseError> {
        let mut vars = Vec::new();
        self.children(e, empty, |p, v, empty| {
            if v.name != "ScalarVariable" {
                return Err(unexpected(v));
            }
            if vars.len() == MAX_VARIABLES {
                return Err(v.error(ParseErrorKind::Xml(format!(
                    "more than {MAX_VARIABLES} ScalarVariable elements, this reader's limit"
                ))));
            }
            vars.push(p.scalar_variable(v, empty)?);
            Ok(())
        })?;
        Ok(vars)
    }

    fn scalar_variable(
        &mut self,
        v: Element<'a>,
        empty: bool,
    ) -> Result<ScalarVariable, ParseError> {
        let name = v.req_string("name")?;
        // Errors inside the variable name it (built only on the error path).
        let named = |mut err: ParseError| {
            let context = format!("ScalarVariable name=\"{name}\"");
            err.element = Some(match err.element.take() {
                Some(e) if e != "ScalarVariable" => format!("{context}/{e}"),
                _ => context,
            });
            err
        };
        let value_reference = v.req_u32("valueReference").map_err(named)?;
        let causality = v
            .opt_enum(
                "causality",
                "parameter, calculatedParameter, input, output, local or independent",
            )
            .map_err(named)?
            .unwrap_or_default();
        let variability = v
            .opt_enum(
                "variability",
                "constant, fixed, tunable, discrete or continuous",
            )
            .map_err(named)?
            .unwrap_or_default();
        let initial = v
            .opt_enum("initial", "exact, approx or calculated")
            .map_err(named)?;
        let multiple_set = v
            .opt_bool("canHandleMultipleSetPerTimeInstant")
            .map_err(named)?;
        let mut kind = None;
        let mut annotations = false;
        self.children(&v, empty, |p, c, empty| {
            if c.name == "Annotations" && !annotations {
                annotations = true;
                return p.skip(&c, empty);
            }
            if kind.is_some() {
                return Err(unexpected(c));
            }
            kind = Some(p.variable_kind(c, empty)?);
            Ok(())
        })
        .map_err(named)?;
        let kind = kind.ok_or_else(|| {
            named(v.error(ParseErrorKind::MissingElement {
                child: "Real|Integer|Boolean|String|Enumeration",
            }))
        })?;
        Ok(ScalarVariable {
            name,
            value_reference,
            description: v.opt_string("description"),
            causality,
            variability,
            initial,
            can_handle_multiple_set_per_time_instant: multiple_set,
            kind,
        })
    }

    fn variable_kind(&mut self, c: Element<'a>, empty: bool) -> Result<VariableKind, ParseError> {
        let kind = match c.name.as_str() {
            "Real" => VariableKind::Real(RealAttributes {
                declared_type: c.opt_string("declaredType"),
                quantity: c.opt_string("quantity"),
                unit: c.opt_string("unit"),
                display_unit: c.opt_string("displayUnit"),
                relative_quantity: c.flag("relativeQuantity")?,
                min: c.opt_f64("min")?,
                max: c.opt_f64("max")?,
                nominal: c.opt_f64("nominal")?,
                unbounded: c.flag("unbounded")?,
                start: c.opt_f64("start")?,
                derivative: c.opt_u32("derivative")?,
                reinit: c.flag("reinit")?,
            }),
            "Integer" => VariableKind::Integer(IntegerAttributes {
                declared_type: c.opt_string("declaredType"),
                quantity: c.opt_string("quantity"),
                min: c.opt_i32("min")?,
                max: c.opt_i32("max")?,
                start: c.opt_i32("start")?,
            }),
            "Boolean" => VariableKind::Boolean {
                declared_type: c.opt_string("declaredType"),
                start: c.opt_bool("start")?,
            },
            "String" => VariableKind::String {
                declared_type: c.opt_string("declaredType"),
                start: c.opt_string("start"),
            },
            "Enumeration" => VariableKind::Enumeration(EnumerationAttributes {
                declared_type: c.req_string("declaredType")?,
                quantity: c.opt_string("quantity"),
                min: c.opt_i32("min")?,
                max: c.opt_i32("max")?,
                start: c.opt_i32("start")?,
            }),
            _ => return Err(unexpected(c)),
        };
        self.leaf(&c, empty)?;
        Ok(kind)
    }

    fn model_structure(
        &mut self,
        e: &Element<'a>,
        empty: bool,
    ) -> Result<ModelStructure, ParseError> {
        let mut ms = ModelStructure::default();
        let mut seen: Vec<String> = Vec::new();
        self.children(e, empty, |p, list, empty| {
            if seen.contains(&list.name) {
                return Err(list.error(ParseErrorKind::DuplicateElement {
                    child: list.name.clone(),
                }));
            }
            seen.push(list.name.clone());
            let target = match list.name.as_str() {
                "Outputs" => &mut ms.outputs,
                "Derivatives" => &mut ms.derivatives,
                "InitialUnknowns" => &mut ms.initial_unknowns,
                _ => return Err(unexpected(list)),
            };
            p.children(&list, empty, |p, u, empty| {
                if u.name != "Unknown" {
                    return Err(unexpected(u));
                }
                target.push(Unknown {
                    index: u.req_u32("index")?,
                    dependencies: u.typed(
                        "dependencies",
                        "a space-separated list of variable indices",
                        parse_u32_list,
                    )?,
                    dependencies_kind: u.typed(
                        "dependenciesKind",
                        "a space-separated list of dependent, constant, fixed, tunable, discrete",
                        |s| {
                            s.split_ascii_whitespace()
                                .map(enum_value::<DependencyKind>)
                                .collect()
                        },
                    )?,
                });
                p.leaf(&u, empty)
            })
        })?;
        Ok(ms)
    }
}
