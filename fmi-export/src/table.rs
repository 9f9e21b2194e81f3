//! The variable table: the one source of truth from which a unit's value store, its
//! `modelDescription.xml` and its GUID are all derived (docs/design.md section 2).

use model_description as md;
use model_description::{Causality, Initial, ScalarVariable, Variability, VariableKind};
use std::collections::BTreeMap;

/// Handle of a Real variable: its value reference, which is its index in [`Values::real`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct RealRef(pub u32);
/// Handle of an Integer variable (index in [`Values::integer`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct IntegerRef(pub u32);
/// Handle of a Boolean variable (index in [`Values::boolean`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct BooleanRef(pub u32);
/// Handle of a String variable (index in [`Values::string`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct StringRef(pub u32);

/// A handle of any base type, for declaring dependencies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Handle {
    /// A Real variable.
    Real(RealRef),
    /// An Integer variable.
    Integer(IntegerRef),
    /// A Boolean variable.
    Boolean(BooleanRef),
    /// A String variable.
    String(StringRef),
}

impl Handle {
    /// (base-type slot, value reference) of the handle in the value store.
    pub(crate) fn slot_vr(self) -> (usize, u32) {
        match self {
            Handle::Real(r) => (0, r.0),
            Handle::Integer(r) => (1, r.0),
            Handle::Boolean(r) => (2, r.0),
            Handle::String(r) => (3, r.0),
        }
    }
}

impl From<RealRef> for Handle {
    fn from(r: RealRef) -> Self {
        Handle::Real(r)
    }
}
impl From<IntegerRef> for Handle {
    fn from(r: IntegerRef) -> Self {
        Handle::Integer(r)
    }
}
impl From<BooleanRef> for Handle {
    fn from(r: BooleanRef) -> Self {
        Handle::Boolean(r)
    }
}
impl From<StringRef> for Handle {
    fn from(r: StringRef) -> Self {
        Handle::String(r)
    }
}

/// Everything about a unit that its model description states besides the variables.
#[derive(Debug, Clone, PartialEq)]
pub struct UnitInfo {
    /// `modelName`.
    pub model_name: String,
    /// `CoSimulation/@modelIdentifier`, also the name of the shared library.
    pub model_identifier: String,
    /// `description`.
    pub description: String,
    /// `version`.
    pub version: String,
    /// `author`.
    pub author: String,
    /// DefaultExperiment: start, stop, step \[s\].
    pub default_experiment: Option<(f64, f64, f64)>,
    /// Whether the unit steps only with its own fixed communication step (declared as
    /// `canHandleVariableCommunicationStepSize="false"`).
    pub fixed_step: bool,
    /// Whether the unit implements [`Unit::save_state`](crate::Unit::save_state) and
    /// [`Unit::restore_state`](crate::Unit::restore_state) (declared as
    /// `canGetAndSetFMUstate` and `canSerializeFMUstate`).
    pub can_save_state: bool,
}

/// Builds the variable table. Value references are assigned densely per base type in
/// declaration order, so a handle is also the index into the value store.
#[derive(Debug, Default)]
pub struct TableBuilder {
    vars: Vec<ScalarVariable>,
    counts: [u32; 4],
    units: Vec<String>,
    arrays: Vec<ArrayGroup>,
    /// Per base type: value reference -> position in `vars`.
    index: [Vec<usize>; 4],
    /// Initial unknown (position) -> the inputs (positions) its initialisation reads
    /// ([`TableBuilder::depends_at_init`]).
    init_inputs: BTreeMap<usize, Vec<usize>>,
}

/// Real variables declared one after another that form one array: a scalar each in the
/// FMI 2.0 description (`Fz[1,1]`, `Fz[1,2]`, ...), one `Float64` with `<Dimension>`s in the
/// FMI 3.0 one (docs/design.md section 2).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ArrayGroup {
    /// The array's name, e.g. `Fz` or `tangent[1].Fx`.
    pub name: String,
    /// What the array holds, as the 3.0 variable's `description`.
    pub description: String,
    /// Its dimensions, outermost first; the elements are stored row-major (last index
    /// fastest).
    pub dims: Vec<usize>,
    /// Value reference (store index) of the first element; the others follow in order.
    pub first: u32,
}

impl ArrayGroup {
    /// Number of elements (the product of the dimensions).
    pub fn len(&self) -> usize {
        self.dims.iter().product()
    }

    /// Whether the array has no elements.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// Attributes common to every `add_*` call.
#[derive(Debug, Clone, Copy)]
pub struct Kind {
    /// `causality` (FMI 2.0.2 section 2.2.7): parameter, input, output, ...
    pub causality: Causality,
    /// `variability` (FMI 2.0.2 section 2.2.7): fixed, tunable, discrete, continuous.
    pub variability: Variability,
    /// `initial` (FMI 2.0.2 section 2.2.7): how the start value is determined; `None`
    /// where the standard forbids the attribute (inputs).
    pub initial: Option<Initial>,
}

impl Kind {
    /// A fixed parameter (set before initialisation, constant during the run).
    pub const PARAMETER: Kind = Kind {
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        initial: Some(Initial::Exact),
    };
    /// A tunable parameter (may change between steps).
    pub const TUNABLE: Kind = Kind {
        causality: Causality::Parameter,
        variability: Variability::Tunable,
        initial: Some(Initial::Exact),
    };
    /// A Real input the importer may set before each step (no `initial`; needs a start value).
    pub const INPUT: Kind = Kind {
        causality: Causality::Input,
        variability: Variability::Continuous,
        initial: None,
    };
    /// A continuous output computed by the unit (no start value).
    pub const OUTPUT: Kind = Kind {
        causality: Causality::Output,
        variability: Variability::Continuous,
        initial: Some(Initial::Calculated),
    };
    /// A discrete output (Integer/Boolean/String outputs cannot be continuous).
    pub const DISCRETE_OUTPUT: Kind = Kind {
        causality: Causality::Output,
        variability: Variability::Discrete,
        initial: Some(Initial::Calculated),
    };
    /// An input whose value changes only at communication points: the kind for Integer,
    /// Boolean and String inputs, which cannot be continuous (no `initial`; needs a start).
    pub const DISCRETE_INPUT: Kind = Kind {
        causality: Causality::Input,
        variability: Variability::Discrete,
        initial: None,
    };
}

impl TableBuilder {
    /// An empty table: no variables, value references start at 0 for every base type.
    pub fn new() -> Self {
        Self::default()
    }

    fn push(
        &mut self,
        slot: usize,
        name: &str,
        kind: Kind,
        description: &str,
        var: VariableKind,
    ) -> u32 {
        let vr = self.counts[slot];
        self.counts[slot] += 1;
        self.index[slot].push(self.vars.len());
        self.vars.push(ScalarVariable {
            name: name.to_string(),
            value_reference: vr,
            description: (!description.is_empty()).then(|| description.to_string()),
            causality: kind.causality,
            variability: kind.variability,
            initial: kind.initial,
            can_handle_multiple_set_per_time_instant: None,
            kind: var,
        });
        vr
    }

    /// Adds a Real variable with SI `unit` (declared in UnitDefinitions automatically).
    /// `start` must be given for parameters and inputs and omitted for calculated outputs.
    pub fn real(
        &mut self,
        name: &str,
        kind: Kind,
        start: Option<f64>,
        unit: &str,
        description: &str,
    ) -> RealRef {
        if !self.units.iter().any(|u| u == unit) {
            self.units.push(unit.to_string());
        }
        let attrs = md::RealAttributes {
            unit: Some(unit.to_string()),
            start,
            ..Default::default()
        };
        RealRef(self.push(0, name, kind, description, VariableKind::Real(attrs)))
    }

    /// Adds an Integer variable.
    pub fn integer(
        &mut self,
        name: &str,
        kind: Kind,
        start: Option<i32>,
        description: &str,
    ) -> IntegerRef {
        let attrs = md::IntegerAttributes {
            start,
            ..Default::default()
        };
        IntegerRef(self.push(1, name, kind, description, VariableKind::Integer(attrs)))
    }

    /// Adds a Boolean variable.
    pub fn boolean(
        &mut self,
        name: &str,
        kind: Kind,
        start: Option<bool>,
        description: &str,
    ) -> BooleanRef {
        BooleanRef(self.push(
            2,
            name,
            kind,
            description,
            VariableKind::Boolean {
                declared_type: None,
                start,
            },
        ))
    }

    /// Adds a String variable.
    pub fn string(
        &mut self,
        name: &str,
        kind: Kind,
        start: Option<&str>,
        description: &str,
    ) -> StringRef {
        let start = start.map(str::to_string);
        StringRef(self.push(
            3,
            name,
            kind,
            description,
            VariableKind::String {
                declared_type: None,
                start,
            },
        ))
    }

    /// Declares the Real variables `elements` (declared just before, in row-major order of
    /// `dims`) as one array `name`. Panics unless they are consecutive Real variables whose
    /// number is the product of `dims`: that is a mistake in the unit's declaration.
    pub fn array(&mut self, name: &str, description: &str, dims: &[usize], elements: &[RealRef]) {
        let len: usize = dims.iter().product();
        let first = elements.first().map_or(0, |r| r.0);
        assert!(
            len > 0
                && elements.len() == len
                && elements
                    .iter()
                    .enumerate()
                    .all(|(k, r)| r.0 == first + k as u32),
            "array `{name}`: {} elements are not {len} consecutive Real variables",
            elements.len()
        );
        assert!(
            self.arrays
                .iter()
                .all(|a| first >= a.first + a.len() as u32 || first + len as u32 <= a.first),
            "array `{name}` overlaps another array"
        );
        self.arrays.push(ArrayGroup {
            name: name.to_string(),
            description: description.to_string(),
            dims: dims.to_vec(),
            first,
        });
    }

    /// The variables declared so far, in declaration order.
    pub fn variables(&self) -> &[ScalarVariable] {
        &self.vars
    }

    /// Position in [`TableBuilder::variables`] of a declared handle; panics for a handle of
    /// another table (a mistake in the unit's declaration).
    pub(crate) fn position_of(&self, h: Handle) -> usize {
        let (slot, vr) = h.slot_vr();
        *self.index[slot]
            .get(vr as usize)
            .unwrap_or_else(|| panic!("{h:?} is not a variable of this table"))
    }

    /// The inputs recorded for the initial unknown at position `p`.
    pub(crate) fn init_inputs(&mut self, p: usize) -> &mut Vec<usize> {
        self.init_inputs.entry(p).or_default()
    }

    /// Freezes the table.
    pub fn finish(self) -> VariableTable {
        let mut init_inputs = self.init_inputs;
        for inputs in init_inputs.values_mut() {
            inputs.sort_unstable();
            inputs.dedup();
        }
        VariableTable {
            vars: self.vars,
            counts: self.counts,
            units: self.units,
            index: self.index,
            arrays: self.arrays,
            init_inputs,
        }
    }
}

/// A finished variable table.
#[derive(Debug, Clone, PartialEq)]
pub struct VariableTable {
    vars: Vec<ScalarVariable>,
    counts: [u32; 4],
    units: Vec<String>,
    /// Per base type: value reference -> position in `vars`.
    index: [Vec<usize>; 4],
    arrays: Vec<ArrayGroup>,
    /// Initial unknown (position) -> the inputs (positions, ascending) its initialisation
    /// reads.
    init_inputs: BTreeMap<usize, Vec<usize>>,
}

/// Value store of one instance, indexed by value reference per base type.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct Values {
    /// Real values (in the variables' SI units), indexed by value reference.
    pub real: Vec<f64>,
    /// Integer values, indexed by value reference.
    pub integer: Vec<i32>,
    /// Boolean values, indexed by value reference.
    pub boolean: Vec<bool>,
    /// String values, indexed by value reference.
    pub string: Vec<String>,
}

impl Values {
    /// The value of the Real variable `r`. Panics if `r` is not from this store's table.
    pub fn get(&self, r: RealRef) -> f64 {
        self.real[r.0 as usize]
    }
    /// Sets the Real variable `r` to `v`. Panics if `r` is not from this store's table.
    pub fn set(&mut self, r: RealRef, v: f64) {
        self.real[r.0 as usize] = v;
    }
    /// The value of the Integer variable `r`. Panics if `r` is not from this store's table.
    pub fn get_int(&self, r: IntegerRef) -> i32 {
        self.integer[r.0 as usize]
    }
    /// Sets the Integer variable `r` to `v`. Panics if `r` is not from this store's table.
    pub fn set_int(&mut self, r: IntegerRef, v: i32) {
        self.integer[r.0 as usize] = v;
    }
    /// The value of the Boolean variable `r`. Panics if `r` is not from this store's table.
    pub fn get_bool(&self, r: BooleanRef) -> bool {
        self.boolean[r.0 as usize]
    }
    /// Sets the Boolean variable `r` to `v`. Panics if `r` is not from this store's table.
    pub fn set_bool(&mut self, r: BooleanRef, v: bool) {
        self.boolean[r.0 as usize] = v;
    }
    /// The value of the String variable `r`. Panics if `r` is not from this store's table.
    pub fn get_str(&self, r: StringRef) -> &str {
        &self.string[r.0 as usize]
    }
    /// Sets the String variable `r` to a copy of `v`. Panics if `r` is not from this
    /// store's table.
    pub fn set_str(&mut self, r: StringRef, v: &str) {
        self.string[r.0 as usize] = v.to_string();
    }
}

/// Index of a base type in the per-type tables: Real, Integer, Boolean, String.
pub(crate) fn slot(kind: &VariableKind) -> usize {
    match kind {
        VariableKind::Real(_) => 0,
        VariableKind::Integer(_) | VariableKind::Enumeration(_) => 1,
        VariableKind::Boolean { .. } => 2,
        VariableKind::String { .. } => 3,
    }
}

impl VariableTable {
    /// The variables in declaration order.
    pub fn variables(&self) -> &[ScalarVariable] {
        &self.vars
    }

    /// The Real arrays, in declaration order ([`TableBuilder::array`]).
    pub fn arrays(&self) -> &[ArrayGroup] {
        &self.arrays
    }

    /// What the initial unknown at position `p` depends on (positions, ascending): the inputs
    /// its unit declared ([`TableBuilder::depends_at_init`]) and every variable with
    /// `initial="exact"`. In a table without inputs that is every initial unknown's whole
    /// list of knowns, declared or not. None when the table has inputs and the unit declared
    /// nothing for `p` (it may depend on all knowns). See [`crate::dependencies`].
    pub fn initial_dependencies(&self, p: usize) -> Option<Vec<usize>> {
        let no_inputs = || !self.vars.iter().any(|v| v.causality == Causality::Input);
        match self.init_inputs.get(&p) {
            Some(inputs) => Some(initial_knowns(&self.vars, inputs)),
            None if no_inputs() => Some(initial_knowns(&self.vars, &[])),
            None => None,
        }
    }

    /// The units used by the Real variables, in order of first use.
    pub fn units(&self) -> &[String] {
        &self.units
    }

    /// Position in [`VariableTable::variables`] of the variable of base type `slot` with
    /// value reference `vr`.
    pub fn position(&self, slot: usize, vr: u32) -> Option<usize> {
        self.index.get(slot)?.get(vr as usize).copied()
    }

    /// Number of variables of base type `slot` (0 Real, 1 Integer, 2 Boolean, 3 String).
    pub fn count(&self, slot: usize) -> u32 {
        self.counts[slot]
    }

    /// The variable of base type `slot` with value reference `vr`.
    pub fn lookup(&self, slot: usize, vr: u32) -> Option<&ScalarVariable> {
        self.index
            .get(slot)?
            .get(vr as usize)
            .map(|&k| &self.vars[k])
    }

    /// A value store holding every start value (zero, false or "" where there is none).
    pub fn start_values(&self) -> Values {
        let mut v = Values::default();
        for var in &self.vars {
            match &var.kind {
                VariableKind::Real(a) => v.real.push(a.start.unwrap_or(0.0)),
                VariableKind::Integer(a) => v.integer.push(a.start.unwrap_or(0)),
                VariableKind::Enumeration(a) => v.integer.push(a.start.unwrap_or(1)),
                VariableKind::Boolean { start, .. } => v.boolean.push(start.unwrap_or(false)),
                VariableKind::String { start, .. } => {
                    v.string.push(start.clone().unwrap_or_default())
                }
            }
        }
        v
    }

    /// The model description of a unit with this table: Co-Simulation only, structured
    /// names, every unit declared, ModelStructure derived, and the GUID a hash of the rest.
    pub fn model_description(&self, info: &UnitInfo) -> md::ModelDescription {
        let mut d = md::ModelDescription {
            fmi_version: "2.0".into(),
            model_name: info.model_name.clone(),
            guid: String::new(),
            description: Some(info.description.clone()),
            author: Some(info.author.clone()),
            version: Some(info.version.clone()),
            copyright: None,
            license: Some("MIT OR Apache-2.0".into()),
            generation_tool: Some(format!("gust-uq fmi-export {}", env!("CARGO_PKG_VERSION"))),
            generation_date_and_time: None,
            variable_naming_convention: Some(md::NamingConvention::Structured),
            number_of_event_indicators: Some(0),
            model_exchange: None,
            co_simulation: Some(md::CoSimulation {
                model_identifier: info.model_identifier.clone(),
                can_handle_variable_communication_step_size: !info.fixed_step,
                can_be_instantiated_only_once_per_process: false,
                can_not_use_memory_management_functions: true,
                can_get_and_set_fmu_state: info.can_save_state,
                can_serialize_fmu_state: info.can_save_state,
                ..Default::default()
            }),
            unit_definitions: self.units.iter().map(|u| unit_definition(u)).collect(),
            type_definitions: Vec::new(),
            log_categories: crate::logging::CATEGORIES
                .iter()
                .map(|(name, description)| md::Category {
                    name: name.to_string(),
                    description: Some(description.to_string()),
                })
                .collect(),
            default_experiment: info.default_experiment.map(|(start, stop, step)| {
                md::DefaultExperiment {
                    start_time: Some(start),
                    stop_time: Some(stop),
                    tolerance: None,
                    step_size: Some(step),
                }
            }),
            model_variables: self.vars.clone(),
            model_structure: self.model_structure(),
        };
        d.guid = guid_of(&d.to_xml());
        d
    }
}

impl VariableTable {
    /// `ModelStructure` derived from the table ([`md::ModelStructure::derive`]) with the
    /// dependencies of [`crate::dependencies`]: every output `dependencies=""`, each initial
    /// unknown its declared knowns (1-based indices).
    fn model_structure(&self) -> md::ModelStructure {
        let mut ms = md::ModelStructure::derive(&self.vars);
        for u in &mut ms.outputs {
            u.dependencies = Some(Vec::new());
        }
        for u in &mut ms.initial_unknowns {
            if let Some(knowns) = self.initial_dependencies(u.index as usize - 1) {
                u.dependencies = Some(knowns.iter().map(|&p| p as u32 + 1).collect());
            }
        }
        ms
    }
}

/// SI base-unit exponents of the units this project uses (FMI 2.0.2 section 2.2.2).
pub(crate) fn unit_definition(name: &str) -> md::UnitDefinition {
    let b = |kg, m, s, rad| {
        Some(md::BaseUnit {
            kg,
            m,
            s,
            rad,
            ..Default::default()
        })
    };
    let base_unit = match name {
        "m" => b(0, 1, 0, 0),
        "s" => b(0, 0, 1, 0),
        "1/s" => b(0, 0, -1, 0),
        "m/s" => b(0, 1, -1, 0),
        "m/s2" => b(0, 1, -2, 0),
        "kg" => b(1, 0, 0, 0),
        "kg/m3" => b(1, -3, 0, 0),
        "N" => b(1, 1, -2, 0),
        "N.m" | "J" => b(1, 2, -2, 0),
        "Pa" => b(1, -1, -2, 0),
        "rad" => b(0, 0, 0, 1),
        "deg" => Some(md::BaseUnit {
            rad: 1,
            factor: std::f64::consts::PI / 180.0,
            ..Default::default()
        }),
        "1" => Some(md::BaseUnit::default()),
        _ => None,
    };
    md::UnitDefinition {
        name: name.to_string(),
        base_unit,
        display_units: Vec::new(),
    }
}

/// A GUID derived from the description text (FNV-1a, 128 bits as two 64-bit lanes), so the
/// same table always gives the same GUID and any change to it gives another.
pub fn guid_of(text: &str) -> String {
    let mut h = [0xcbf2_9ce4_8422_2325u64, 0x6c62_272e_07bb_0142u64];
    for (lane, hash) in h.iter_mut().enumerate() {
        for b in text.bytes().chain(std::iter::once(lane as u8)) {
            *hash ^= b as u64;
            *hash = hash.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    let x = ((h[0] as u128) << 64) | h[1] as u128;
    let s = format!("{x:032x}");
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &s[0..8],
        &s[8..12],
        &s[12..16],
        &s[16..20],
        &s[20..32]
    )
}

/// The knowns an initial unknown depends on (the rule of [`crate::dependencies`]), as positions in the table (ascending): its
/// declared inputs `inputs` and every variable with `initial="exact"`.
pub(crate) fn initial_knowns(vars: &[ScalarVariable], inputs: &[usize]) -> Vec<usize> {
    let mut out: Vec<usize> = vars
        .iter()
        .enumerate()
        .filter(|(_, v)| v.effective_initial() == Some(Initial::Exact))
        .map(|(p, _)| p)
        .chain(inputs.iter().copied())
        .collect();
    out.sort_unstable();
    out.dedup();
    out
}
