//! From the serde structs of [`crate::raw`] to the typed model of [`crate::model`]: every
//! attribute parsed, each element's own rules applied as it is read (the rules that relate
//! elements to each other are in [`crate::checks`]).

use crate::checks;
use crate::model::*;
use crate::raw;
use crate::{err, Causality, Error, Initial, VarType, Variability};

pub(crate) fn parse_bool(s: &Option<String>, what: &str) -> Result<bool, Error> {
    match s.as_deref() {
        None | Some("false") => Ok(false),
        Some("true") => Ok(true),
        Some(other) => err(format!("{what}: \"{other}\" is not a boolean")),
    }
}

pub(crate) fn parse_f64(s: &str, what: &str) -> Result<f64, Error> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => err(format!("{what}: \"{s}\" is not a finite number")),
    }
}

pub(crate) fn parse_i64(s: &str, what: &str) -> Result<i64, Error> {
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

fn required(value: &Option<String>, missing: &str) -> Result<String, Error> {
    value.clone().ok_or_else(|| Error(missing.into()))
}

/// The whole description, section by section, the rules in a fixed order (so that a description
/// with several faults is always refused for the same one: the first in this order).
pub(crate) fn description(root: &raw::Root, xml: &str) -> Result<Description, Error> {
    checks::fmi_version_is_3_0(root.fmi_version.as_deref())?;
    let model_name = root
        .model_name
        .clone()
        .filter(|s| !s.trim().is_empty())
        .ok_or_else(|| Error("modelName is missing".into()))?;
    let token = required(&root.instantiation_token, "instantiationToken is missing")?;
    checks::token_matches_content(&token, xml)?;
    checks::co_simulation_only(root)?;
    let cs = root
        .co_simulation
        .as_ref()
        .ok_or_else(|| Error("the CoSimulation element is missing".into()))?;
    let model_identifier = required(
        &cs.model_identifier,
        "CoSimulation/@modelIdentifier is missing",
    )?;
    checks::model_identifier_is_a_c_identifier(&model_identifier)?;
    checks::no_event_mode_or_intermediate_update(cs)?;
    let max_output_derivative_order = output_derivative_order(cs)?;
    let fmi2_can_interpolate_inputs = fmu_build_settings(root)?;
    let units = units(root)?;
    let (float_types, enum_types) = types(root, &units)?;
    let log_categories = log_categories(root)?;
    let default_experiment = default_experiment(root)?;
    let variables = variables(root, &float_types, &enum_types)?;
    let (outputs, initial_unknowns) = model_structure(root)?;
    Ok(Description {
        model_name,
        instantiation_token: token,
        info: info(root),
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
    })
}

fn output_derivative_order(cs: &raw::CoSimulation) -> Result<u32, Error> {
    let Some(s) = cs.max_output_derivative_order.as_deref() else {
        return Ok(0);
    };
    let v = parse_i64(s, "CoSimulation/@maxOutputDerivativeOrder")?;
    if !(0..=1).contains(&v) {
        return err(
            "maxOutputDerivativeOrder must be 0 or 1 (fmu-shell provides first derivatives)",
        );
    }
    Ok(v as u32)
}

/// Settings for the derived FMI 2.0 description, as `key=value` words in the text of
/// `<Annotation type="fmu-build">` (text, not elements: strict FMI 3.0 readers accept only
/// text). The one setting is `fmi2.canInterpolateInputs`.
fn fmu_build_settings(root: &raw::Root) -> Result<bool, Error> {
    let mut can_interpolate = false;
    let annotation = root.annotations.as_ref().and_then(|a| {
        a.annotations
            .iter()
            .find(|t| t.kind.as_deref() == Some("fmu-build"))
    });
    let text = annotation.and_then(|a| a.text.as_deref()).unwrap_or("");
    for word in text.split_whitespace() {
        match word.split_once('=') {
            Some(("fmi2.canInterpolateInputs", v)) => {
                can_interpolate = parse_bool(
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
    Ok(can_interpolate)
}

fn info(root: &raw::Root) -> Vec<(&'static str, String)> {
    [
        ("description", &root.description),
        ("author", &root.author),
        ("version", &root.version),
        ("copyright", &root.copyright),
        ("license", &root.license),
        ("generationTool", &root.generation_tool),
        ("generationDateAndTime", &root.generation_date_and_time),
        ("variableNamingConvention", &root.variable_naming_convention),
    ]
    .into_iter()
    .filter_map(|(key, value)| value.clone().map(|v| (key, v)))
    .collect()
}

fn units(root: &raw::Root) -> Result<Vec<Unit>, Error> {
    let mut units: Vec<Unit> = Vec::new();
    for u in root.unit_definitions.iter().flat_map(|ud| &ud.units) {
        let name = required(&u.name, "a Unit has no name")?;
        checks::name_is_new(units.iter().map(|x| &x.name), &name, || {
            format!("unit \"{name}\" is defined twice")
        })?;
        let base = u
            .base_unit
            .iter()
            .flat_map(|b| b.exponents())
            .filter_map(|(k, v)| v.clone().map(|v| (k.to_string(), v)))
            .collect();
        let mut display_units: Vec<DisplayUnit> = Vec::new();
        for d in &u.display_units {
            display_units.push(display_unit(d, &name, &display_units)?);
        }
        units.push(Unit {
            name,
            base,
            display_units,
        });
    }
    Ok(units)
}

fn display_unit(
    d: &raw::DisplayUnitRaw,
    unit: &str,
    earlier: &[DisplayUnit],
) -> Result<DisplayUnit, Error> {
    let name = required(&d.name, &format!("a DisplayUnit of {unit} has no name"))?;
    checks::name_is_new(earlier.iter().map(|x| &x.name), &name, || {
        format!("display unit \"{name}\" of {unit} is defined twice")
    })?;
    if let Some(f) = &d.factor {
        parse_f64(f, &format!("DisplayUnit {name}/@factor"))?;
    }
    if let Some(o) = &d.offset {
        parse_f64(o, &format!("DisplayUnit {name}/@offset"))?;
    }
    Ok(DisplayUnit {
        name,
        factor: d.factor.clone(),
        offset: d.offset.clone(),
    })
}

fn types(root: &raw::Root, units: &[Unit]) -> Result<(Vec<FloatType>, Vec<EnumType>), Error> {
    let mut float_types = Vec::new();
    let mut enum_types = Vec::new();
    for t in root.type_definitions.iter().flat_map(|td| &td.types) {
        match t {
            raw::TypeDef::Float64Type(f) => float_types.push(float_type(f, units)?),
            raw::TypeDef::EnumerationType(e) => enum_types.push(enum_type(e)?),
            raw::TypeDef::Other => {
                return err("only Float64Type and EnumerationType are supported in TypeDefinitions")
            }
        }
    }
    checks::type_names_are_unique(&float_types, &enum_types)?;
    Ok((float_types, enum_types))
}

fn float_type(f: &raw::Float64TypeRaw, units: &[Unit]) -> Result<FloatType, Error> {
    let name = required(&f.name, "a Float64Type has no name")?;
    checks::type_units_are_defined(&name, f.unit.as_deref(), f.display_unit.as_deref(), units)?;
    Ok(FloatType {
        name,
        quantity: f.quantity.clone(),
        unit: f.unit.clone(),
        display_unit: f.display_unit.clone(),
    })
}

fn enum_type(e: &raw::EnumerationTypeRaw) -> Result<EnumType, Error> {
    let name = required(&e.name, "an EnumerationType has no name")?;
    let mut items: Vec<EnumItem> = Vec::new();
    for it in &e.items {
        let iname = required(&it.name, &format!("an Item of {name} has no name"))?;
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
    Ok(EnumType {
        name,
        quantity: e.quantity.clone(),
        items,
    })
}

fn log_categories(root: &raw::Root) -> Result<Vec<(String, Option<String>)>, Error> {
    let mut categories: Vec<(String, Option<String>)> = Vec::new();
    for c in root.log_categories.iter().flat_map(|lc| &lc.categories) {
        let name = required(&c.name, "a log Category has no name")?;
        checks::name_is_new(categories.iter().map(|(n, _)| n), &name, || {
            format!("log category \"{name}\" is defined twice")
        })?;
        categories.push((name, c.description.clone()));
    }
    checks::runtime_log_categories_are_declared(&categories)?;
    Ok(categories)
}

fn default_experiment(root: &raw::Root) -> Result<Vec<(&'static str, String)>, Error> {
    let mut out = Vec::new();
    if let Some(de) = &root.default_experiment {
        for (key, value) in [
            ("startTime", &de.start_time),
            ("stopTime", &de.stop_time),
            ("tolerance", &de.tolerance),
            ("stepSize", &de.step_size),
        ] {
            if let Some(v) = value {
                parse_f64(v, &format!("DefaultExperiment/@{key}"))?;
                out.push((key, v.clone()));
            }
        }
    }
    Ok(out)
}

fn variables(
    root: &raw::Root,
    float_types: &[FloatType],
    enum_types: &[EnumType],
) -> Result<Vec<Variable>, Error> {
    let raw_vars = root
        .model_variables
        .as_ref()
        .map(|mv| mv.variables.as_slice())
        .unwrap_or(&[]);
    let mut variables = Vec::new();
    for rv in raw_vars {
        let (ty, a) = match rv {
            raw::Var::Float64(a) => (VarType::Float64, a),
            raw::Var::Int32(a) => (VarType::Int32, a),
            raw::Var::Enumeration(a) => (VarType::Enumeration, a),
            raw::Var::Boolean(a) => (VarType::Boolean, a),
            raw::Var::Other => {
                return err("only Float64, Int32, Enumeration and Boolean variables are supported")
            }
        };
        variables.push(variable(ty, a, float_types, enum_types)?);
    }
    if variables.is_empty() {
        return err("ModelVariables is empty");
    }
    checks::names_and_value_references_are_unique(&variables)?;
    checks::exactly_one_independent_variable(&variables)?;
    checks::fmi2_scalars_are_unique(&variables)?;
    Ok(variables)
}

fn variable(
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
    let value_reference = value_reference(&name, a)?;
    let causality = causality(a.causality.as_deref(), &name)?;
    let variability = variability(a.variability.as_deref(), ty, &name)?;
    checks::units_only_through_declared_types(&name, ty, a)?;
    checks::declared_type_is_defined(
        &name,
        ty,
        a.declared_type.as_deref(),
        float_types,
        enum_types,
    )?;
    checks::causality_and_variability_are_allowed(&name, ty, causality, variability)?;
    let initial = initial(&name, a.initial.as_deref(), causality, variability)?;
    let (len, is_array) = dimensions(&name, a, causality)?;
    let start = start(&name, a.start.as_deref(), ty, len)?;
    checks::start_is_given_exactly_when_needed(&name, initial, causality, start.is_some())?;
    let items = enum_types
        .iter()
        .find(|e| Some(e.name.as_str()) == a.declared_type.as_deref());
    checks::start_is_within_bounds(&name, ty, &start, a, items)?;
    Ok(Variable {
        name,
        value_reference,
        description: a.description.clone(),
        ty,
        causality,
        variability,
        initial,
        initial_explicit: a.initial.is_some(),
        declared_type: a.declared_type.clone(),
        len,
        is_array,
        start,
        min: a.min.clone(),
        max: a.max.clone(),
    })
}

fn value_reference(name: &str, a: &raw::VarAttrs) -> Result<u32, Error> {
    let text = a
        .value_reference
        .clone()
        .ok_or_else(|| Error(format!("variable {name} has no valueReference")))?;
    text.trim().parse::<u32>().map_err(|_| {
        Error(format!(
            "variable {name}: valueReference \"{text}\" is not a u32"
        ))
    })
}

fn causality(s: Option<&str>, var: &str) -> Result<Causality, Error> {
    let text = s.unwrap_or("local");
    Causality::from_xml(text)
        .ok_or_else(|| Error(format!("variable {var}: unsupported causality \"{text}\"")))
}

fn variability(s: Option<&str>, ty: VarType, var: &str) -> Result<Variability, Error> {
    let default = if ty == VarType::Float64 {
        "continuous"
    } else {
        "discrete"
    };
    let text = s.unwrap_or(default);
    Variability::from_xml(text)
        .ok_or_else(|| Error(format!("variable {var}: unknown variability \"{text}\"")))
}

/// `initial` as written, or the standard's default for the causality and variability.
fn initial(
    name: &str,
    text: Option<&str>,
    causality: Causality,
    variability: Variability,
) -> Result<Initial, Error> {
    let allowed = checks::allowed_initials(causality, variability);
    let Some(s) = text else {
        return Ok(allowed[0]);
    };
    let i = match Initial::from_xml(s) {
        Some(i) if i != Initial::None => i,
        _ => return err(format!("variable {name}: unknown initial \"{s}\"")),
    };
    checks::initial_is_allowed(name, i, causality, variability)?;
    Ok(i)
}

/// The number of elements, and whether the variable is an array.
fn dimensions(name: &str, a: &raw::VarAttrs, causality: Causality) -> Result<(usize, bool), Error> {
    let d = match a.dimensions.as_slice() {
        [] => return Ok((1, false)),
        [d] => d,
        _ => {
            return err(format!(
                "variable {name}: only one-dimensional arrays are supported"
            ))
        }
    };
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
    if causality == Causality::Independent {
        return err(format!(
            "variable {name}: the independent variable must be a scalar"
        ));
    }
    Ok((n as usize, true))
}

fn start(name: &str, text: Option<&str>, ty: VarType, len: usize) -> Result<Option<Start>, Error> {
    let Some(s) = text else {
        return Ok(None);
    };
    let tokens: Vec<&str> = s.split_whitespace().collect();
    if tokens.len() != len {
        return err(format!(
            "variable {name}: start has {} values, expected {len}",
            tokens.len()
        ));
    }
    let what = format!("variable {name}: start");
    Ok(Some(match ty {
        VarType::Float64 => Start::Float(
            tokens
                .iter()
                .map(|t| parse_f64(t, &what))
                .collect::<Result<_, _>>()?,
        ),
        VarType::Int32 | VarType::Enumeration => Start::Int(
            tokens
                .iter()
                .map(|t| parse_i64(t, &what))
                .collect::<Result<_, _>>()?,
        ),
        VarType::Boolean => Start::Int(
            tokens
                .iter()
                .map(|t| parse_bool_start(t, &what))
                .collect::<Result<_, _>>()?,
        ),
    }))
}

/// A Boolean start value, `true` or `false` (FMI 3.0 also allows `1` and `0`), as 1 or 0.
fn parse_bool_start(text: &str, what: &str) -> Result<i64, Error> {
    match text {
        "true" | "1" => Ok(1),
        "false" | "0" => Ok(0),
        other => err(format!("{what}: {other:?} is not a Boolean")),
    }
}

fn unknowns(list: &[raw::UnknownRaw], what: &str) -> Result<Vec<Unknown>, Error> {
    list.iter()
        .map(|u| {
            let vr_text = u.value_reference.clone().unwrap_or_default();
            let vr = parse_i64(&vr_text, &format!("ModelStructure/{what}/@valueReference"))?;
            let vr = u32::try_from(vr)
                .map_err(|_| Error(format!("ModelStructure/{what}: bad value reference {vr}")))?;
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
}

fn model_structure(root: &raw::Root) -> Result<(Vec<Unknown>, Vec<Unknown>), Error> {
    let ms = root
        .model_structure
        .as_ref()
        .ok_or_else(|| Error("ModelStructure is missing".into()))?;
    let outputs = unknowns(&ms.outputs, "Output")?;
    let initial_unknowns = unknowns(&ms.initial_unknowns, "InitialUnknown")?;
    if !ms.others.is_empty() {
        return err("ModelStructure may only hold Output and InitialUnknown elements here (no states, clocks or event indicators)");
    }
    Ok((outputs, initial_unknowns))
}
