//! Build-time side of the FMI layer.
//!
//! The FMI 3.0 `modelDescription.xml` at the top of an FMU package is the one source of truth. This
//! crate reads it (serde + quick-xml), refuses it when it is inconsistent or asks for something the
//! standard forbids, and derives from it:
//! - the Rust variable table, value references, start values and the instantiation token that the
//!   runtime (`fmu-shell`) is bound to ([`rust_tables`]);
//! - the FMI 2.0 `modelDescription.xml` ([`fmi2_description`]): arrays become scalars `name[1]` ...,
//!   units move from the declared type onto each `Real`, enumerations become `SimpleType`s.
//!
//! The instantiation token is a 128-bit FNV-1a hash of the XML text with the token's own value left
//! empty (and carriage returns dropped, so a Windows checkout hashes the same), shown as a GUID.
//! The XML must carry the token that matches its content; [`parse`] says which one when it does not.

use std::collections::{BTreeMap, BTreeSet};
use std::fmt;

mod raw;

/// The log categories the runtime (`fmu-shell`) logs under; every description must declare them.
pub const RUNTIME_LOG_CATEGORIES: [&str; 4] = [
    "logStatusWarning",
    "logStatusDiscard",
    "logStatusError",
    "logCalls",
];

/// Why a model description was refused. The message names the variable or element at fault.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Error(pub String);

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "modelDescription.xml: {}", self.0)
    }
}

impl std::error::Error for Error {}

fn err<T>(msg: impl Into<String>) -> Result<T, Error> {
    Err(Error(msg.into()))
}

/// Scalar type of a variable (the subset the runtime supports).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VarType {
    Float64,
    Int32,
    Enumeration,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
    Independent,
}

impl Causality {
    fn parse(s: Option<&str>, var: &str) -> Result<Self, Error> {
        Ok(match s.unwrap_or("local") {
            "parameter" => Self::Parameter,
            "calculatedParameter" => Self::CalculatedParameter,
            "input" => Self::Input,
            "output" => Self::Output,
            "local" => Self::Local,
            "independent" => Self::Independent,
            other => return err(format!("variable {var}: unsupported causality \"{other}\"")),
        })
    }
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Parameter => "parameter",
            Self::CalculatedParameter => "calculatedParameter",
            Self::Input => "input",
            Self::Output => "output",
            Self::Local => "local",
            Self::Independent => "independent",
        }
    }
    fn rust(self) -> &'static str {
        match self {
            Self::Parameter => "Parameter",
            Self::CalculatedParameter => "CalculatedParameter",
            Self::Input => "Input",
            Self::Output => "Output",
            Self::Local => "Local",
            Self::Independent => "Independent",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

impl Variability {
    fn parse(s: Option<&str>, ty: VarType, var: &str) -> Result<Self, Error> {
        let default = if ty == VarType::Float64 {
            "continuous"
        } else {
            "discrete"
        };
        Ok(match s.unwrap_or(default) {
            "constant" => Self::Constant,
            "fixed" => Self::Fixed,
            "tunable" => Self::Tunable,
            "discrete" => Self::Discrete,
            "continuous" => Self::Continuous,
            other => return err(format!("variable {var}: unknown variability \"{other}\"")),
        })
    }
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Constant => "constant",
            Self::Fixed => "fixed",
            Self::Tunable => "tunable",
            Self::Discrete => "discrete",
            Self::Continuous => "continuous",
        }
    }
    fn rust(self) -> &'static str {
        match self {
            Self::Constant => "Constant",
            Self::Fixed => "Fixed",
            Self::Tunable => "Tunable",
            Self::Discrete => "Discrete",
            Self::Continuous => "Continuous",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
    /// The independent variable has no `initial`.
    None,
}

impl Initial {
    fn rust(self) -> &'static str {
        match self {
            Self::Exact => "Exact",
            Self::Approx => "Approx",
            Self::Calculated => "Calculated",
            Self::None => "None",
        }
    }
}

/// A start value, one entry per array element.
#[derive(Debug, Clone, PartialEq)]
pub enum Start {
    Float(Vec<f64>),
    Int(Vec<i64>),
}

#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    pub name: String,
    pub value_reference: u32,
    pub description: Option<String>,
    pub ty: VarType,
    pub causality: Causality,
    pub variability: Variability,
    pub initial: Initial,
    /// Whether `initial` was written in the XML (FMI 2.0 gets it only then: the defaults agree).
    pub initial_explicit: bool,
    pub declared_type: Option<String>,
    /// Number of elements; 1 for a scalar. Only one-dimensional arrays of fixed size.
    pub len: usize,
    pub is_array: bool,
    pub start: Option<Start>,
    pub min: Option<String>,
    pub max: Option<String>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct DisplayUnit {
    pub name: String,
    pub factor: Option<String>,
    pub offset: Option<String>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Unit {
    pub name: String,
    pub base: Vec<(String, String)>,
    pub display_units: Vec<DisplayUnit>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct FloatType {
    pub name: String,
    pub quantity: Option<String>,
    pub unit: Option<String>,
    pub display_unit: Option<String>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct EnumItem {
    pub name: String,
    pub value: i64,
    pub description: Option<String>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct EnumType {
    pub name: String,
    pub quantity: Option<String>,
    pub items: Vec<EnumItem>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Unknown {
    pub value_reference: u32,
    /// `None`: the attribute is absent (depends on everything); `Some(vec![])`: depends on nothing.
    pub dependencies: Option<Vec<u32>>,
}

/// A checked FMI 3.0 co-simulation model description.
#[derive(Debug, Clone, PartialEq)]
pub struct Description {
    pub model_name: String,
    pub instantiation_token: String,
    /// Root attributes copied to the FMI 2.0 description, in order.
    pub info: Vec<(&'static str, String)>,
    pub model_identifier: String,
    pub can_handle_variable_step: bool,
    pub can_get_and_set_state: bool,
    pub can_serialize_state: bool,
    pub once_per_process: bool,
    pub max_output_derivative_order: u32,
    pub fmi2_can_interpolate_inputs: bool,
    pub units: Vec<Unit>,
    pub float_types: Vec<FloatType>,
    pub enum_types: Vec<EnumType>,
    pub log_categories: Vec<(String, Option<String>)>,
    pub default_experiment: Vec<(&'static str, String)>,
    pub variables: Vec<Variable>,
    pub outputs: Vec<Unknown>,
    pub initial_unknowns: Vec<Unknown>,
}

impl Description {
    pub fn variable(&self, vr: u32) -> Option<&Variable> {
        self.variables.iter().find(|v| v.value_reference == vr)
    }
    fn float_type(&self, name: &str) -> Option<&FloatType> {
        self.float_types.iter().find(|t| t.name == name)
    }
}

/// The whole build script of an FMU package: reads the package's FMI 3.0
/// `modelDescription.xml` (the one source of truth), refuses it when it is inconsistent, and
/// writes to `$OUT_DIR` the Rust tables (`model_description.rs`: variable table, value
/// references, start values, instantiation token) and both versions' descriptions
/// (`fmi3/modelDescription.xml` as is, `fmi2/modelDescription.xml` derived) for whoever packages
/// the FMU. A problem fails the build through `cargo::error`, with the message shown as the error.
pub fn build_script() {
    if let Err(e) = write_build_outputs() {
        println!("cargo::error={e}");
    }
}

fn write_build_outputs() -> Result<(), String> {
    println!("cargo::rerun-if-changed=modelDescription.xml");
    println!("cargo::rerun-if-changed=build.rs");
    let xml = std::fs::read_to_string("modelDescription.xml")
        .map_err(|e| format!("cannot read modelDescription.xml: {e}"))?;
    let tables = rust_tables(&xml).map_err(|e| e.to_string())?;
    let fmi2 = fmi2_description(&xml).map_err(|e| e.to_string())?;
    let out =
        std::path::PathBuf::from(std::env::var("OUT_DIR").map_err(|e| format!("OUT_DIR: {e}"))?);
    let write = |rel: &str, text: &str| -> Result<(), String> {
        let path = out.join(rel);
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        }
        std::fs::write(&path, text).map_err(|e| format!("{}: {e}", path.display()))
    };
    write("model_description.rs", &tables)?;
    write("fmi3/modelDescription.xml", &xml)?;
    write("fmi2/modelDescription.xml", &fmi2)?;
    Ok(())
}

/// The instantiation token of an FMI 3.0 description: a hash of its content, formatted as a GUID.
pub fn instantiation_token(xml: &str) -> String {
    let normalized = blank_token(xml);
    let h = fnv1a_128(normalized.as_bytes());
    let hex = format!("{h:032x}");
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &hex[0..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..32]
    )
}

/// The text with the value of the first `instantiationToken="..."` emptied and `\r` removed.
fn blank_token(xml: &str) -> String {
    let text: String = xml.chars().filter(|&c| c != '\r').collect();
    const KEY: &str = "instantiationToken=\"";
    match text.find(KEY) {
        Some(i) => {
            let value_start = i + KEY.len();
            match text[value_start..].find('"') {
                Some(len) => format!("{}{}", &text[..value_start], &text[value_start + len..]),
                None => text,
            }
        }
        None => text,
    }
}

fn fnv1a_128(bytes: &[u8]) -> u128 {
    const OFFSET: u128 = 0x6c62_272e_07bb_0142_62b8_2175_6295_c58d;
    const PRIME: u128 = 0x0000_0000_0100_0000_0000_0000_0000_013b;
    bytes
        .iter()
        .fold(OFFSET, |h, &b| (h ^ u128::from(b)).wrapping_mul(PRIME))
}

/// XML forbids `--` inside a comment; quick-xml reads it anyway, strict readers (libxml2 in fmpy,
/// the fmi crate) refuse the whole file.
fn check_comments(xml: &str) -> Result<(), Error> {
    let mut rest = xml;
    while let Some(start) = rest.find("<!--") {
        let body = &rest[start + 4..];
        let Some(end) = body.find("-->") else {
            return err("an XML comment is not closed");
        };
        if body[..end].contains("--") || body[..end].ends_with('-') {
            let line = xml[..xml.len() - body.len()].lines().count();
            return err(format!(
                "the XML comment starting on line {line} contains \"--\", which XML forbids"
            ));
        }
        rest = &body[end + 3..];
    }
    Ok(())
}

fn parse_bool(s: &Option<String>, what: &str) -> Result<bool, Error> {
    match s.as_deref() {
        None | Some("false") => Ok(false),
        Some("true") => Ok(true),
        Some(other) => err(format!("{what}: \"{other}\" is not a boolean")),
    }
}

fn parse_f64(s: &str, what: &str) -> Result<f64, Error> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => err(format!("{what}: \"{s}\" is not a finite number")),
    }
}

fn parse_i64(s: &str, what: &str) -> Result<i64, Error> {
    s.trim()
        .parse::<i64>()
        .map_err(|_| Error(format!("{what}: \"{s}\" is not an integer")))
}

fn parse_vr_list(s: &str, what: &str) -> Result<Vec<u32>, Error> {
    s.split_whitespace()
        .map(|t| {
            t.parse::<u32>()
                .map_err(|_| Error(format!("{what}: \"{t}\" is not a value reference")))
        })
        .collect()
}

fn is_c_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// Reads and checks an FMI 3.0 co-simulation description.
pub fn parse(xml: &str) -> Result<Description, Error> {
    check_comments(xml)?;
    let root: raw::Root =
        quick_xml::de::from_str(xml).map_err(|e| Error(format!("cannot parse XML: {e}")))?;
    if root.fmi_version.as_deref() != Some("3.0") {
        return err(format!(
            "fmiVersion must be \"3.0\" (the FMI 2.0 description is generated), got {:?}",
            root.fmi_version
        ));
    }
    let model_name = root
        .model_name
        .clone()
        .filter(|s| !s.trim().is_empty())
        .ok_or_else(|| Error("modelName is missing".into()))?;
    let token = root
        .instantiation_token
        .clone()
        .ok_or_else(|| Error("instantiationToken is missing".into()))?;
    let expected = instantiation_token(xml);
    if token != expected {
        return err(format!(
            "instantiationToken is \"{token}\" but the content hashes to \"{expected}\": put \
             instantiationToken=\"{expected}\" in modelDescription.xml"
        ));
    }
    if root.model_exchange.is_some() || root.scheduled_execution.is_some() {
        return err(
            "only the CoSimulation interface is supported: remove ModelExchange/ScheduledExecution",
        );
    }
    let cs = root
        .co_simulation
        .as_ref()
        .ok_or_else(|| Error("the CoSimulation element is missing".into()))?;
    let model_identifier = cs
        .model_identifier
        .clone()
        .ok_or_else(|| Error("CoSimulation/@modelIdentifier is missing".into()))?;
    if !is_c_identifier(&model_identifier) {
        return err(format!(
            "modelIdentifier \"{model_identifier}\" is not a valid C identifier"
        ));
    }
    if parse_bool(&cs.has_event_mode, "CoSimulation/@hasEventMode")? {
        return err("hasEventMode=\"true\" is not supported by fmu-shell");
    }
    if parse_bool(
        &cs.provides_intermediate_update,
        "CoSimulation/@providesIntermediateUpdate",
    )? {
        return err("providesIntermediateUpdate=\"true\" is not supported by fmu-shell");
    }
    let max_output_derivative_order = match cs.max_output_derivative_order.as_deref() {
        None => 0,
        Some(s) => {
            let v = parse_i64(s, "CoSimulation/@maxOutputDerivativeOrder")?;
            if !(0..=1).contains(&v) {
                return err("maxOutputDerivativeOrder must be 0 or 1 (fmu-shell provides first derivatives)");
            }
            v as u32
        }
    };
    // Settings for the derived FMI 2.0 description, as `key=value` words in the text of
    // `<Annotation type="fmu-build">` (text, not elements: strict FMI 3.0 readers accept only text).
    let mut fmi2_can_interpolate_inputs = false;
    if let Some(a) = root.annotations.as_ref().and_then(|a| {
        a.annotations
            .iter()
            .find(|t| t.kind.as_deref() == Some("fmu-build"))
    }) {
        for word in a.text.as_deref().unwrap_or("").split_whitespace() {
            match word.split_once('=') {
                Some(("fmi2.canInterpolateInputs", v)) => {
                    fmi2_can_interpolate_inputs = parse_bool(
                        &Some(v.to_string()),
                        "Annotation fmu-build: fmi2.canInterpolateInputs",
                    )?
                }
                _ => {
                    return err(format!(
                        "Annotation fmu-build: unknown setting \"{word}\" (known: fmi2.canInterpolateInputs=true|false)"
                    ))
                }
            }
        }
    }

    let mut info = Vec::new();
    for (key, value) in [
        ("description", &root.description),
        ("author", &root.author),
        ("version", &root.version),
        ("copyright", &root.copyright),
        ("license", &root.license),
        ("generationTool", &root.generation_tool),
        ("generationDateAndTime", &root.generation_date_and_time),
        ("variableNamingConvention", &root.variable_naming_convention),
    ] {
        if let Some(v) = value {
            info.push((key, v.clone()));
        }
    }

    // Units and types.
    let mut units = Vec::new();
    if let Some(ud) = &root.unit_definitions {
        for u in &ud.units {
            let name = u
                .name
                .clone()
                .ok_or_else(|| Error("a Unit has no name".into()))?;
            if units.iter().any(|x: &Unit| x.name == name) {
                return err(format!("unit \"{name}\" is defined twice"));
            }
            let mut base = Vec::new();
            if let Some(b) = &u.base_unit {
                for (k, v) in b.exponents() {
                    if let Some(v) = v {
                        base.push((k.to_string(), v.clone()));
                    }
                }
            }
            let mut display_units: Vec<DisplayUnit> = Vec::new();
            for d in &u.display_units {
                let dname = d
                    .name
                    .clone()
                    .ok_or_else(|| Error(format!("a DisplayUnit of {name} has no name")))?;
                if display_units.iter().any(|x| x.name == dname) {
                    return err(format!(
                        "display unit \"{dname}\" of {name} is defined twice"
                    ));
                }
                if let Some(f) = &d.factor {
                    parse_f64(f, &format!("DisplayUnit {dname}/@factor"))?;
                }
                if let Some(o) = &d.offset {
                    parse_f64(o, &format!("DisplayUnit {dname}/@offset"))?;
                }
                display_units.push(DisplayUnit {
                    name: dname,
                    factor: d.factor.clone(),
                    offset: d.offset.clone(),
                });
            }
            units.push(Unit {
                name,
                base,
                display_units,
            });
        }
    }
    let mut float_types: Vec<FloatType> = Vec::new();
    let mut enum_types: Vec<EnumType> = Vec::new();
    if let Some(td) = &root.type_definitions {
        for t in &td.types {
            match t {
                raw::TypeDef::Float64Type(f) => {
                    let name = f
                        .name
                        .clone()
                        .ok_or_else(|| Error("a Float64Type has no name".into()))?;
                    if let Some(unit) = &f.unit {
                        let Some(u) = units.iter().find(|u| &u.name == unit) else {
                            return err(format!(
                                "type {name}: unit \"{unit}\" is not in UnitDefinitions"
                            ));
                        };
                        if let Some(du) = &f.display_unit {
                            if !u.display_units.iter().any(|d| &d.name == du) {
                                return err(format!(
                                    "type {name}: display unit \"{du}\" is not defined for unit {unit}"
                                ));
                            }
                        }
                    } else if f.display_unit.is_some() {
                        return err(format!("type {name}: displayUnit without unit"));
                    }
                    float_types.push(FloatType {
                        name,
                        quantity: f.quantity.clone(),
                        unit: f.unit.clone(),
                        display_unit: f.display_unit.clone(),
                    });
                }
                raw::TypeDef::EnumerationType(e) => {
                    let name = e
                        .name
                        .clone()
                        .ok_or_else(|| Error("an EnumerationType has no name".into()))?;
                    let mut items: Vec<EnumItem> = Vec::new();
                    for it in &e.items {
                        let iname = it
                            .name
                            .clone()
                            .ok_or_else(|| Error(format!("an Item of {name} has no name")))?;
                        let value = parse_i64(
                            it.value.as_deref().unwrap_or(""),
                            &format!("Item {name}.{iname}/@value"),
                        )?;
                        if items.iter().any(|x| x.name == iname || x.value == value) {
                            return err(format!(
                                "enumeration {name}: item {iname} = {value} repeats a name or value"
                            ));
                        }
                        items.push(EnumItem {
                            name: iname,
                            value,
                            description: it.description.clone(),
                        });
                    }
                    if items.is_empty() {
                        return err(format!("enumeration {name} has no items"));
                    }
                    enum_types.push(EnumType {
                        name,
                        quantity: e.quantity.clone(),
                        items,
                    });
                }
                raw::TypeDef::Other => {
                    return err(
                        "only Float64Type and EnumerationType are supported in TypeDefinitions",
                    )
                }
            }
        }
    }
    let mut type_names = BTreeSet::new();
    for n in float_types
        .iter()
        .map(|t| &t.name)
        .chain(enum_types.iter().map(|t| &t.name))
    {
        if !type_names.insert(n.clone()) {
            return err(format!("type \"{n}\" is defined twice"));
        }
    }

    let mut log_categories: Vec<(String, Option<String>)> = Vec::new();
    if let Some(lc) = &root.log_categories {
        for c in &lc.categories {
            let name = c
                .name
                .clone()
                .ok_or_else(|| Error("a log Category has no name".into()))?;
            if log_categories.iter().any(|(n, _)| n == &name) {
                return err(format!("log category \"{name}\" is defined twice"));
            }
            log_categories.push((name, c.description.clone()));
        }
    }

    for required in RUNTIME_LOG_CATEGORIES {
        if !log_categories.iter().any(|(n, _)| n == required) {
            return err(format!(
                "LogCategories must declare \"{required}\": fmu-shell logs under {}",
                RUNTIME_LOG_CATEGORIES.join(", ")
            ));
        }
    }

    let mut default_experiment = Vec::new();
    if let Some(de) = &root.default_experiment {
        for (key, value) in [
            ("startTime", &de.start_time),
            ("stopTime", &de.stop_time),
            ("tolerance", &de.tolerance),
            ("stepSize", &de.step_size),
        ] {
            if let Some(v) = value {
                parse_f64(v, &format!("DefaultExperiment/@{key}"))?;
                default_experiment.push((key, v.clone()));
            }
        }
    }

    // Variables.
    let raw_vars = root
        .model_variables
        .as_ref()
        .map(|mv| mv.variables.as_slice())
        .unwrap_or(&[]);
    let mut variables: Vec<Variable> = Vec::new();
    for rv in raw_vars {
        let (ty, a) = match rv {
            raw::Var::Float64(a) => (VarType::Float64, a),
            raw::Var::Int32(a) => (VarType::Int32, a),
            raw::Var::Enumeration(a) => (VarType::Enumeration, a),
            raw::Var::Other => {
                return err("only Float64, Int32 and Enumeration variables are supported")
            }
        };
        variables.push(check_variable(ty, a, &float_types, &enum_types)?);
    }
    if variables.is_empty() {
        return err("ModelVariables is empty");
    }
    let mut names = BTreeSet::new();
    let mut vrs = BTreeMap::new();
    for v in &variables {
        if !names.insert(v.name.clone()) {
            return err(format!("variable name \"{}\" is used twice", v.name));
        }
        if let Some(other) = vrs.insert(v.value_reference, v.name.clone()) {
            return err(format!(
                "value reference {} is used by both {other} and {}",
                v.value_reference, v.name
            ));
        }
    }
    let independents: Vec<_> = variables
        .iter()
        .filter(|v| v.causality == Causality::Independent)
        .collect();
    if independents.len() != 1 {
        return err("exactly one variable must have causality=\"independent\" (time)");
    }
    // FMI 2.0 spreads an array over consecutive value references and names `name[i]`.
    let mut fmi2_vrs: BTreeMap<u32, String> = BTreeMap::new();
    let mut fmi2_names = BTreeSet::new();
    for v in variables
        .iter()
        .filter(|v| v.causality != Causality::Independent)
    {
        for (vr, name) in fmi2_scalars(v) {
            if let Some(other) = fmi2_vrs.insert(vr, name.clone()) {
                return err(format!(
                    "in the FMI 2.0 description, value reference {vr} would be used by both {other} and {name}"
                ));
            }
            if !fmi2_names.insert(name.clone()) {
                return err(format!(
                    "in the FMI 2.0 description, name {name} would be used twice"
                ));
            }
        }
    }

    // Model structure.
    let ms = root
        .model_structure
        .as_ref()
        .ok_or_else(|| Error("ModelStructure is missing".into()))?;
    let convert = |list: &[raw::UnknownRaw], what: &str| -> Result<Vec<Unknown>, Error> {
        list.iter()
            .map(|u| {
                let vr_text = u.value_reference.clone().unwrap_or_default();
                let vr = parse_i64(&vr_text, &format!("ModelStructure/{what}/@valueReference"))?;
                let vr = u32::try_from(vr).map_err(|_| {
                    Error(format!("ModelStructure/{what}: bad value reference {vr}"))
                })?;
                let dependencies = match &u.dependencies {
                    None => None,
                    Some(d) => Some(parse_vr_list(d, &format!("ModelStructure/{what} {vr}"))?),
                };
                Ok(Unknown {
                    value_reference: vr,
                    dependencies,
                })
            })
            .collect()
    };
    let outputs = convert(&ms.outputs, "Output")?;
    let initial_unknowns = convert(&ms.initial_unknowns, "InitialUnknown")?;
    if !ms.others.is_empty() {
        return err("ModelStructure may only hold Output and InitialUnknown elements here (no states, clocks or event indicators)");
    }
    let expected_outputs: Vec<u32> = variables
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .map(|v| v.value_reference)
        .collect();
    let listed: Vec<u32> = outputs.iter().map(|u| u.value_reference).collect();
    if listed != expected_outputs {
        return err(format!(
            "ModelStructure/Output must list every output once, in the order of ModelVariables: expected {expected_outputs:?}, got {listed:?}"
        ));
    }
    let mut expected_initial: Vec<u32> = variables
        .iter()
        .filter(|v| {
            (v.causality == Causality::Output
                && matches!(v.initial, Initial::Approx | Initial::Calculated))
                || v.causality == Causality::CalculatedParameter
        })
        .map(|v| v.value_reference)
        .collect();
    let mut listed_initial: Vec<u32> = initial_unknowns.iter().map(|u| u.value_reference).collect();
    expected_initial.sort_unstable();
    listed_initial.sort_unstable();
    if listed_initial != expected_initial {
        return err(format!(
            "ModelStructure/InitialUnknown must list exactly the outputs with initial approx/calculated and the calculated parameters: expected {expected_initial:?}, got {listed_initial:?}"
        ));
    }
    for u in outputs.iter().chain(initial_unknowns.iter()) {
        for d in u.dependencies.iter().flatten() {
            match variables.iter().find(|v| v.value_reference == *d) {
                None => {
                    return err(format!(
                        "ModelStructure: {} depends on unknown value reference {d}",
                        u.value_reference
                    ))
                }
                Some(v) if v.causality == Causality::Output => {
                    return err(format!(
                        "ModelStructure: {} may not depend on output {}",
                        u.value_reference, v.name
                    ))
                }
                Some(_) => {}
            }
        }
    }

    let d = Description {
        model_name,
        instantiation_token: token,
        info,
        model_identifier,
        can_handle_variable_step: parse_bool(
            &cs.can_handle_variable_communication_step_size,
            "CoSimulation/@canHandleVariableCommunicationStepSize",
        )?,
        can_get_and_set_state: parse_bool(
            &cs.can_get_and_set_fmu_state,
            "CoSimulation/@canGetAndSetFMUState",
        )?,
        can_serialize_state: parse_bool(
            &cs.can_serialize_fmu_state,
            "CoSimulation/@canSerializeFMUState",
        )?,
        once_per_process: parse_bool(
            &cs.can_be_instantiated_only_once_per_process,
            "CoSimulation/@canBeInstantiatedOnlyOncePerProcess",
        )?,
        max_output_derivative_order,
        fmi2_can_interpolate_inputs,
        units,
        float_types,
        enum_types,
        log_categories,
        default_experiment,
        variables,
        outputs,
        initial_unknowns,
    };
    if d.can_serialize_state && !d.can_get_and_set_state {
        return err("canSerializeFMUState requires canGetAndSetFMUState");
    }
    Ok(d)
}

fn check_variable(
    ty: VarType,
    a: &raw::VarAttrs,
    float_types: &[FloatType],
    enum_types: &[EnumType],
) -> Result<Variable, Error> {
    let name = a
        .name
        .clone()
        .filter(|n| !n.trim().is_empty())
        .ok_or_else(|| Error("a variable has no name".into()))?;
    let vr_text = a
        .value_reference
        .clone()
        .ok_or_else(|| Error(format!("variable {name} has no valueReference")))?;
    let vr = vr_text.trim().parse::<u32>().map_err(|_| {
        Error(format!(
            "variable {name}: valueReference \"{vr_text}\" is not a u32"
        ))
    })?;
    let causality = Causality::parse(a.causality.as_deref(), &name)?;
    let variability = Variability::parse(a.variability.as_deref(), ty, &name)?;
    if ty == VarType::Float64
        && (a.unit.is_some() || a.display_unit.is_some() || a.nominal.is_some())
    {
        return err(format!(
            "variable {name}: give unit, displayUnit and nominal through a Float64Type in TypeDefinitions and declaredType, not on the variable"
        ));
    }
    if let Some(dt) = &a.declared_type {
        let ok = match ty {
            VarType::Float64 => float_types.iter().any(|t| &t.name == dt),
            VarType::Enumeration => enum_types.iter().any(|t| &t.name == dt),
            VarType::Int32 => false,
        };
        if !ok {
            return err(format!(
                "variable {name}: declaredType \"{dt}\" is not defined in TypeDefinitions as a type for this variable"
            ));
        }
    } else if ty == VarType::Enumeration {
        return err(format!("enumeration variable {name} needs a declaredType"));
    }

    // Causality and variability combinations the standard allows.
    use Causality as C;
    use Variability as V;
    let combo_ok = match (causality, variability) {
        (C::Parameter | C::CalculatedParameter, V::Fixed | V::Tunable) => true,
        (C::Parameter | C::CalculatedParameter, _) => false,
        (C::Input, V::Discrete) => true,
        (C::Input | C::Output | C::Local, V::Continuous) => ty == VarType::Float64,
        (C::Input, _) => false,
        (C::Output, V::Constant | V::Discrete) => true,
        (C::Output, _) => false,
        (C::Local, _) => true,
        (C::Independent, V::Continuous) => ty == VarType::Float64,
        (C::Independent, _) => false,
    };
    if !combo_ok {
        return err(format!(
            "variable {name}: causality=\"{}\" with variability=\"{}\" is not allowed for this type by the standard",
            causality.as_str(),
            variability.as_str()
        ));
    }

    // initial: which values are allowed, and the default.
    let initial_explicit = a.initial.is_some();
    let allowed: &[Initial] = match (causality, variability) {
        (C::Independent, _) => &[Initial::None],
        (C::Parameter, _) => &[Initial::Exact],
        (C::CalculatedParameter, _) => &[Initial::Calculated, Initial::Approx],
        (C::Input, _) => &[Initial::Exact],
        (_, V::Constant) => &[Initial::Exact],
        (C::Output | C::Local, _) => &[Initial::Calculated, Initial::Exact, Initial::Approx],
    };
    let initial = match a.initial.as_deref() {
        None => allowed[0],
        Some(s) => {
            let i = match s {
                "exact" => Initial::Exact,
                "approx" => Initial::Approx,
                "calculated" => Initial::Calculated,
                other => return err(format!("variable {name}: unknown initial \"{other}\"")),
            };
            if !allowed.contains(&i) || causality == C::Input {
                return err(format!(
                    "variable {name}: initial=\"{s}\" is not allowed with causality=\"{}\" and variability=\"{}\"",
                    causality.as_str(),
                    variability.as_str()
                ));
            }
            i
        }
    };

    // Dimensions.
    let (len, is_array) = match a.dimensions.len() {
        0 => (1, false),
        1 => {
            let d = &a.dimensions[0];
            if d.value_reference.is_some() {
                return err(format!(
                    "variable {name}: only fixed-size arrays (Dimension/@start) are supported"
                ));
            }
            let n = parse_i64(
                d.start.as_deref().unwrap_or(""),
                &format!("variable {name}: Dimension/@start"),
            )?;
            if n < 1 {
                return err(format!("variable {name}: array size must be at least 1"));
            }
            (n as usize, true)
        }
        _ => {
            return err(format!(
                "variable {name}: only one-dimensional arrays are supported"
            ))
        }
    };
    if is_array && causality == C::Independent {
        return err(format!(
            "variable {name}: the independent variable must be a scalar"
        ));
    }

    // Start values: required for exact, forbidden for calculated and the independent variable.
    let start = match &a.start {
        None => None,
        Some(s) => {
            let tokens: Vec<&str> = s.split_whitespace().collect();
            if tokens.len() != len {
                return err(format!(
                    "variable {name}: start has {} values, expected {len}",
                    tokens.len()
                ));
            }
            Some(match ty {
                VarType::Float64 => Start::Float(
                    tokens
                        .iter()
                        .map(|t| parse_f64(t, &format!("variable {name}: start")))
                        .collect::<Result<_, _>>()?,
                ),
                VarType::Int32 | VarType::Enumeration => Start::Int(
                    tokens
                        .iter()
                        .map(|t| parse_i64(t, &format!("variable {name}: start")))
                        .collect::<Result<_, _>>()?,
                ),
            })
        }
    };
    match (initial, &start) {
        (Initial::Exact | Initial::Approx, None) => {
            return err(format!("variable {name}: a start value is required"))
        }
        (Initial::Calculated | Initial::None, Some(_)) => {
            return err(format!(
            "variable {name}: a start value is not allowed (causality=\"{}\", initial calculated)",
            causality.as_str()
        ))
        }
        _ => {}
    }
    let min = a.min.clone();
    let max = a.max.clone();
    if let Some(Start::Int(values)) = &start {
        let lo = min
            .as_deref()
            .map(|m| parse_i64(m, &format!("variable {name}: min")))
            .transpose()?;
        let hi = max
            .as_deref()
            .map(|m| parse_i64(m, &format!("variable {name}: max")))
            .transpose()?;
        for &v in values {
            if ty == VarType::Int32 && i32::try_from(v).is_err() {
                return err(format!("variable {name}: start {v} does not fit Int32"));
            }
            if lo.is_some_and(|lo| v < lo) || hi.is_some_and(|hi| v > hi) {
                return err(format!("variable {name}: start {v} is outside [min, max]"));
            }
            if ty == VarType::Enumeration {
                let t = a.declared_type.as_deref().unwrap_or("");
                let items = enum_types
                    .iter()
                    .find(|e| e.name == t)
                    .map(|e| e.items.as_slice())
                    .unwrap_or(&[]);
                if !items.iter().any(|i| i.value == v) {
                    return err(format!("variable {name}: start {v} is not an item of {t}"));
                }
            }
        }
    }
    if let Some(Start::Float(values)) = &start {
        let lo = min
            .as_deref()
            .map(|m| parse_f64(m, &format!("variable {name}: min")))
            .transpose()?;
        let hi = max
            .as_deref()
            .map(|m| parse_f64(m, &format!("variable {name}: max")))
            .transpose()?;
        for &v in values {
            if lo.is_some_and(|lo| v < lo) || hi.is_some_and(|hi| v > hi) {
                return err(format!("variable {name}: start {v} is outside [min, max]"));
            }
        }
    }
    Ok(Variable {
        name,
        value_reference: vr,
        description: a.description.clone(),
        ty,
        causality,
        variability,
        initial,
        initial_explicit,
        declared_type: a.declared_type.clone(),
        len,
        is_array,
        start,
        min,
        max,
    })
}

/// FMI 2.0 value references and names of a variable: `vr + i` and `name[i + 1]` for an array.
pub fn fmi2_scalars(v: &Variable) -> Vec<(u32, String)> {
    if v.is_array {
        (0..v.len)
            .map(|i| {
                (
                    v.value_reference.wrapping_add(i as u32),
                    format!("{}[{}]", v.name, i + 1),
                )
            })
            .collect()
    } else {
        vec![(v.value_reference, v.name.clone())]
    }
}

fn esc(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            '\n' => out.push_str("&#10;"),
            c => out.push(c),
        }
    }
    out
}

fn attr(out: &mut String, key: &str, value: &str) {
    out.push_str(&format!(" {key}=\"{}\"", esc(value)));
}

/// Derives the FMI 2.0 co-simulation description from the FMI 3.0 one.
pub fn fmi2_description(fmi3_xml: &str) -> Result<String, Error> {
    let d = parse(fmi3_xml)?;
    let mut o = String::new();
    o.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    o.push_str(
        "<!-- Generated by fmu-build from the FMI 3.0 modelDescription.xml. Do not edit. -->\n",
    );
    o.push_str("<fmiModelDescription");
    attr(&mut o, "fmiVersion", "2.0");
    attr(&mut o, "modelName", &d.model_name);
    attr(&mut o, "guid", &d.instantiation_token);
    for (k, v) in &d.info {
        attr(&mut o, k, v);
    }
    attr(&mut o, "numberOfEventIndicators", "0");
    o.push_str(">\n  <CoSimulation");
    attr(&mut o, "modelIdentifier", &d.model_identifier);
    let b = |x: bool| if x { "true" } else { "false" };
    attr(&mut o, "needsExecutionTool", "false");
    attr(
        &mut o,
        "canHandleVariableCommunicationStepSize",
        b(d.can_handle_variable_step),
    );
    attr(
        &mut o,
        "canInterpolateInputs",
        b(d.fmi2_can_interpolate_inputs),
    );
    attr(
        &mut o,
        "maxOutputDerivativeOrder",
        &d.max_output_derivative_order.to_string(),
    );
    attr(&mut o, "canRunAsynchronuously", "false");
    attr(
        &mut o,
        "canBeInstantiatedOnlyOncePerProcess",
        b(d.once_per_process),
    );
    attr(&mut o, "canNotUseMemoryManagementFunctions", "true");
    attr(&mut o, "canGetAndSetFMUstate", b(d.can_get_and_set_state));
    attr(&mut o, "canSerializeFMUstate", b(d.can_serialize_state));
    attr(&mut o, "providesDirectionalDerivative", "false");
    o.push_str("/>\n");

    if !d.units.is_empty() {
        o.push_str("  <UnitDefinitions>\n");
        for u in &d.units {
            o.push_str("    <Unit");
            attr(&mut o, "name", &u.name);
            o.push_str(">\n");
            if !u.base.is_empty() {
                o.push_str("      <BaseUnit");
                for (k, v) in &u.base {
                    attr(&mut o, k, v);
                }
                o.push_str("/>\n");
            }
            for du in &u.display_units {
                o.push_str("      <DisplayUnit");
                attr(&mut o, "name", &du.name);
                if let Some(f) = &du.factor {
                    attr(&mut o, "factor", f);
                }
                if let Some(f) = &du.offset {
                    attr(&mut o, "offset", f);
                }
                o.push_str("/>\n");
            }
            o.push_str("    </Unit>\n");
        }
        o.push_str("  </UnitDefinitions>\n");
    }
    if !d.enum_types.is_empty() {
        o.push_str("  <TypeDefinitions>\n");
        for e in &d.enum_types {
            o.push_str("    <SimpleType");
            attr(&mut o, "name", &e.name);
            o.push_str(">\n      <Enumeration");
            if let Some(q) = &e.quantity {
                attr(&mut o, "quantity", q);
            }
            o.push_str(">\n");
            for it in &e.items {
                o.push_str("        <Item");
                attr(&mut o, "name", &it.name);
                attr(&mut o, "value", &it.value.to_string());
                if let Some(desc) = &it.description {
                    attr(&mut o, "description", desc);
                }
                o.push_str("/>\n");
            }
            o.push_str("      </Enumeration>\n    </SimpleType>\n");
        }
        o.push_str("  </TypeDefinitions>\n");
    }
    if !d.log_categories.is_empty() {
        o.push_str("  <LogCategories>\n");
        for (n, desc) in &d.log_categories {
            o.push_str("    <Category");
            attr(&mut o, "name", n);
            if let Some(desc) = desc {
                attr(&mut o, "description", desc);
            }
            o.push_str("/>\n");
        }
        o.push_str("  </LogCategories>\n");
    }
    if !d.default_experiment.is_empty() {
        o.push_str("  <DefaultExperiment");
        for (k, v) in &d.default_experiment {
            attr(&mut o, k, v);
        }
        o.push_str("/>\n");
    }

    // Variables, and the FMI 2.0 index (1-based) of every FMI 3.0 value reference's elements.
    o.push_str("  <ModelVariables>\n");
    let mut index: BTreeMap<u32, Vec<usize>> = BTreeMap::new();
    let mut next = 1usize;
    for v in d
        .variables
        .iter()
        .filter(|v| v.causality != Causality::Independent)
    {
        let ft = v.declared_type.as_deref().and_then(|t| d.float_type(t));
        for (i, (vr, name)) in fmi2_scalars(v).into_iter().enumerate() {
            index.entry(v.value_reference).or_default().push(next);
            next += 1;
            o.push_str("    <ScalarVariable");
            attr(&mut o, "name", &name);
            attr(&mut o, "valueReference", &vr.to_string());
            match (&v.description, v.is_array) {
                (Some(desc), true) => attr(
                    &mut o,
                    "description",
                    &format!("{desc} (element {} of {})", i + 1, v.len),
                ),
                (Some(desc), false) => attr(&mut o, "description", desc),
                (None, _) => {}
            }
            attr(&mut o, "causality", v.causality.as_str());
            attr(&mut o, "variability", v.variability.as_str());
            if v.initial_explicit {
                let s = match v.initial {
                    Initial::Exact => "exact",
                    Initial::Approx => "approx",
                    Initial::Calculated | Initial::None => "calculated",
                };
                attr(&mut o, "initial", s);
            }
            o.push_str(">\n      <");
            match v.ty {
                VarType::Float64 => {
                    o.push_str("Real");
                    if let Some(t) = ft {
                        if let Some(q) = &t.quantity {
                            attr(&mut o, "quantity", q);
                        }
                        if let Some(u) = &t.unit {
                            attr(&mut o, "unit", u);
                        }
                        if let Some(du) = &t.display_unit {
                            attr(&mut o, "displayUnit", du);
                        }
                    }
                }
                VarType::Int32 => o.push_str("Integer"),
                VarType::Enumeration => {
                    o.push_str("Enumeration");
                    if let Some(t) = &v.declared_type {
                        attr(&mut o, "declaredType", t);
                    }
                }
            }
            if let Some(m) = &v.min {
                attr(&mut o, "min", m);
            }
            if let Some(m) = &v.max {
                attr(&mut o, "max", m);
            }
            match &v.start {
                Some(Start::Float(s)) => attr(&mut o, "start", &fmt_f64(s[i])),
                Some(Start::Int(s)) => attr(&mut o, "start", &s[i].to_string()),
                None => {}
            }
            o.push_str("/>\n    </ScalarVariable>\n");
        }
    }
    o.push_str("  </ModelVariables>\n");

    let map_deps = |deps: &Option<Vec<u32>>| -> Option<String> {
        deps.as_ref().map(|list| {
            let mut idx: Vec<usize> = list
                .iter()
                .flat_map(|vr| index.get(vr).cloned().unwrap_or_default())
                .collect();
            idx.sort_unstable();
            idx.iter()
                .map(|i| i.to_string())
                .collect::<Vec<_>>()
                .join(" ")
        })
    };
    o.push_str("  <ModelStructure>\n");
    if !d.outputs.is_empty() {
        o.push_str("    <Outputs>\n");
        for u in &d.outputs {
            let deps = map_deps(&u.dependencies);
            for i in index.get(&u.value_reference).cloned().unwrap_or_default() {
                o.push_str("      <Unknown");
                attr(&mut o, "index", &i.to_string());
                if let Some(dl) = &deps {
                    attr(&mut o, "dependencies", dl);
                }
                o.push_str("/>\n");
            }
        }
        o.push_str("    </Outputs>\n");
    }
    if !d.initial_unknowns.is_empty() {
        let mut rows: Vec<(usize, Option<String>)> = Vec::new();
        for u in &d.initial_unknowns {
            let deps = map_deps(&u.dependencies);
            for i in index.get(&u.value_reference).cloned().unwrap_or_default() {
                rows.push((i, deps.clone()));
            }
        }
        rows.sort_by_key(|r| r.0);
        o.push_str("    <InitialUnknowns>\n");
        for (i, deps) in rows {
            o.push_str("      <Unknown");
            attr(&mut o, "index", &i.to_string());
            if let Some(dl) = &deps {
                attr(&mut o, "dependencies", dl);
            }
            o.push_str("/>\n");
        }
        o.push_str("    </InitialUnknowns>\n");
    }
    o.push_str("  </ModelStructure>\n</fmiModelDescription>\n");
    Ok(o)
}

/// Shortest text that reads back as the same f64.
fn fmt_f64(v: f64) -> String {
    let s = format!("{v:?}");
    s.strip_suffix(".0").map(str::to_string).unwrap_or(s)
}

fn rust_f64(v: f64) -> String {
    let s = format!("{v:?}");
    if s.contains('.') || s.contains('e') || s.contains("inf") || s.contains("NaN") {
        s
    } else {
        format!("{s}.0")
    }
}

/// `baseAcceleration` -> `BASE_ACCELERATION`.
fn screaming(name: &str) -> String {
    let mut out = String::new();
    let mut prev_lower = false;
    for c in name.chars() {
        if c.is_ascii_uppercase() {
            if prev_lower {
                out.push('_');
            }
            out.push(c);
            prev_lower = false;
        } else if c.is_ascii_alphanumeric() {
            out.push(c.to_ascii_uppercase());
            prev_lower = true;
        } else {
            out.push('_');
            prev_lower = false;
        }
    }
    if out.starts_with(|c: char| c.is_ascii_digit()) {
        out.insert(0, '_');
    }
    out
}

fn snake(name: &str) -> String {
    screaming(name).to_ascii_lowercase()
}

fn rust_str(s: &str) -> String {
    format!("{s:?}")
}

/// Rust source for the runtime: `MODEL` (an `fmu_shell::ModelInfo`), and modules `vr`, `start`
/// and one module per enumeration type with its item values. Meant for `include!`.
pub fn rust_tables(fmi3_xml: &str) -> Result<String, Error> {
    let d = parse(fmi3_xml)?;
    let mut o = String::new();
    o.push_str("// Generated by fmu-build from modelDescription.xml. Do not edit.\n");
    o.push_str(&format!(
        "pub const MODEL_IDENTIFIER: &str = {};\n",
        rust_str(&d.model_identifier)
    ));
    o.push_str(&format!(
        "pub const INSTANTIATION_TOKEN: &str = {};\n",
        rust_str(&d.instantiation_token)
    ));
    o.push_str("pub const VARIABLES: &[::fmu_shell::VarInfo] = &[\n");
    for v in &d.variables {
        let ty = match v.ty {
            VarType::Float64 => "Float64",
            VarType::Int32 => "Int32",
            VarType::Enumeration => "Enumeration",
        };
        o.push_str(&format!(
            "    ::fmu_shell::VarInfo {{ value_reference: {}, name: {}, ty: ::fmu_shell::VarType::{ty}, causality: ::fmu_shell::Causality::{}, variability: ::fmu_shell::Variability::{}, initial: ::fmu_shell::Initial::{}, len: {}, is_array: {} }},\n",
            v.value_reference,
            rust_str(&v.name),
            v.causality.rust(),
            v.variability.rust(),
            v.initial.rust(),
            v.len,
            v.is_array
        ));
    }
    o.push_str("];\n");
    o.push_str("pub const LOG_CATEGORIES: &[&str] = &[");
    for (n, _) in &d.log_categories {
        o.push_str(&format!("{}, ", rust_str(n)));
    }
    o.push_str("];\n");
    o.push_str(&format!(
        "pub const MODEL: ::fmu_shell::ModelInfo = ::fmu_shell::ModelInfo {{ model_identifier: MODEL_IDENTIFIER, instantiation_token: INSTANTIATION_TOKEN, variables: VARIABLES, log_categories: LOG_CATEGORIES, max_output_derivative_order: {}, fmi2_can_interpolate_inputs: {}, can_get_and_set_state: {}, can_serialize_state: {} }};\n",
        d.max_output_derivative_order,
        d.fmi2_can_interpolate_inputs,
        d.can_get_and_set_state,
        d.can_serialize_state
    ));
    o.push_str("/// Value references.\n#[allow(dead_code)]\npub mod vr {\n");
    for v in &d.variables {
        o.push_str(&format!(
            "    pub const {}: u32 = {};\n",
            screaming(&v.name),
            v.value_reference
        ));
    }
    o.push_str("}\n/// Start values (arrays as arrays).\n#[allow(dead_code)]\npub mod start {\n");
    for v in &d.variables {
        match &v.start {
            Some(Start::Float(s)) if !v.is_array => o.push_str(&format!(
                "    pub const {}: f64 = {};\n",
                screaming(&v.name),
                rust_f64(s[0])
            )),
            Some(Start::Int(s)) if !v.is_array => o.push_str(&format!(
                "    pub const {}: i64 = {};\n",
                screaming(&v.name),
                s[0]
            )),
            Some(Start::Float(s)) => o.push_str(&format!(
                "    pub const {}: [f64; {}] = [{}];\n",
                screaming(&v.name),
                s.len(),
                s.iter()
                    .map(|x| rust_f64(*x))
                    .collect::<Vec<_>>()
                    .join(", ")
            )),
            Some(Start::Int(s)) => o.push_str(&format!(
                "    pub const {}: [i64; {}] = [{}];\n",
                screaming(&v.name),
                s.len(),
                s.iter()
                    .map(|x| x.to_string())
                    .collect::<Vec<_>>()
                    .join(", ")
            )),
            None => {}
        }
    }
    o.push_str("}\n");
    for e in &d.enum_types {
        o.push_str(&format!(
            "/// Item values of enumeration type {}.\n#[allow(dead_code)]\npub mod {} {{\n",
            e.name,
            snake(&e.name)
        ));
        for it in &e.items {
            o.push_str(&format!(
                "    pub const {}: i64 = {};\n",
                screaming(&it.name),
                it.value
            ));
        }
        o.push_str("}\n");
    }
    Ok(o)
}

#[cfg(test)]
mod tests;
