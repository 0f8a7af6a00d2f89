//! The rules a description must follow, one function per rule, each named after it. The
//! rules on one element run while [`crate::read`] reads it; [`description`] runs the rules that
//! relate the parts of a read description.

use std::collections::{BTreeMap, BTreeSet};

use crate::model::*;
use crate::raw;
use crate::read::{parse_f64, parse_i64};
use crate::{err, Causality, Error, Initial, VarType, Variability, RUNTIME_LOG_CATEGORIES};

/// The rules between parts: the model structure against the variables, the capabilities.
pub(crate) fn description(d: &Description) -> Result<(), Error> {
    outputs_are_listed_in_order(&d.variables, &d.outputs)?;
    initial_unknowns_are_listed(&d.variables, &d.initial_unknowns)?;
    dependencies_name_known_non_outputs(&d.variables, &d.outputs, &d.initial_unknowns)?;
    serializing_needs_get_and_set(d.can_serialize_state, d.can_get_and_set_state)
}

/// XML forbids `--` inside a comment; quick-xml reads it anyway, strict readers (libxml2 in fmpy,
/// the fmi crate) refuse the whole file.
pub(crate) fn comments_have_no_double_hyphen(xml: &str) -> Result<(), Error> {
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

pub(crate) fn fmi_version_is_3_0(version: Option<&str>) -> Result<(), Error> {
    if version == Some("3.0") {
        return Ok(());
    }
    err(format!(
        "fmiVersion must be \"3.0\" (the FMI 2.0 description is generated), got {:?}",
        version.map(str::to_string)
    ))
}

pub(crate) fn token_matches_content(token: &str, xml: &str) -> Result<(), Error> {
    let expected = crate::instantiation_token(xml);
    if token == expected {
        return Ok(());
    }
    err(format!(
        "instantiationToken is \"{token}\" but the content hashes to \"{expected}\": put \
         instantiationToken=\"{expected}\" in modelDescription.xml"
    ))
}

pub(crate) fn co_simulation_only(root: &raw::Root) -> Result<(), Error> {
    if root.model_exchange.is_some() || root.scheduled_execution.is_some() {
        return err(
            "only the CoSimulation interface is supported: remove ModelExchange/ScheduledExecution",
        );
    }
    Ok(())
}

pub(crate) fn is_c_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

pub(crate) fn model_identifier_is_a_c_identifier(id: &str) -> Result<(), Error> {
    if is_c_identifier(id) {
        return Ok(());
    }
    err(format!(
        "modelIdentifier \"{id}\" is not a valid C identifier"
    ))
}

pub(crate) fn no_event_mode_or_intermediate_update(cs: &raw::CoSimulation) -> Result<(), Error> {
    use crate::read::parse_bool;
    if parse_bool(&cs.has_event_mode, "CoSimulation/@hasEventMode")? {
        return err("hasEventMode=\"true\" is not supported by fmu-shell");
    }
    if parse_bool(
        &cs.provides_intermediate_update,
        "CoSimulation/@providesIntermediateUpdate",
    )? {
        return err("providesIntermediateUpdate=\"true\" is not supported by fmu-shell");
    }
    Ok(())
}

/// A name not among `earlier`; else the error `message` gives.
pub(crate) fn name_is_new<'a>(
    mut earlier: impl Iterator<Item = &'a String>,
    name: &str,
    message: impl FnOnce() -> String,
) -> Result<(), Error> {
    if earlier.any(|n| n == name) {
        return Err(Error(message()));
    }
    Ok(())
}

pub(crate) fn type_units_are_defined(
    name: &str,
    unit: Option<&str>,
    display_unit: Option<&str>,
    units: &[Unit],
) -> Result<(), Error> {
    let Some(unit) = unit else {
        if display_unit.is_some() {
            return err(format!("type {name}: displayUnit without unit"));
        }
        return Ok(());
    };
    let Some(u) = units.iter().find(|u| u.name == unit) else {
        return err(format!(
            "type {name}: unit \"{unit}\" is not in UnitDefinitions"
        ));
    };
    match display_unit {
        Some(du) if !u.display_units.iter().any(|d| d.name == du) => err(format!(
            "type {name}: display unit \"{du}\" is not defined for unit {unit}"
        )),
        _ => Ok(()),
    }
}

pub(crate) fn type_names_are_unique(floats: &[FloatType], enums: &[EnumType]) -> Result<(), Error> {
    let mut names = BTreeSet::new();
    for n in floats
        .iter()
        .map(|t| &t.name)
        .chain(enums.iter().map(|t| &t.name))
    {
        if !names.insert(n) {
            return err(format!("type \"{n}\" is defined twice"));
        }
    }
    Ok(())
}

pub(crate) fn runtime_log_categories_are_declared(
    categories: &[(String, Option<String>)],
) -> Result<(), Error> {
    for required in RUNTIME_LOG_CATEGORIES {
        if !categories.iter().any(|(n, _)| n == required) {
            return err(format!(
                "LogCategories must declare \"{required}\": fmu-shell logs under {}",
                RUNTIME_LOG_CATEGORIES.join(", ")
            ));
        }
    }
    Ok(())
}

pub(crate) fn units_only_through_declared_types(
    name: &str,
    ty: VarType,
    a: &raw::VarAttrs,
) -> Result<(), Error> {
    if ty == VarType::Float64
        && (a.unit.is_some() || a.display_unit.is_some() || a.nominal.is_some())
    {
        return err(format!(
            "variable {name}: give unit, displayUnit and nominal through a Float64Type in TypeDefinitions and declaredType, not on the variable"
        ));
    }
    Ok(())
}

pub(crate) fn declared_type_is_defined(
    name: &str,
    ty: VarType,
    declared: Option<&str>,
    floats: &[FloatType],
    enums: &[EnumType],
) -> Result<(), Error> {
    let Some(dt) = declared else {
        if ty == VarType::Enumeration {
            return err(format!("enumeration variable {name} needs a declaredType"));
        }
        return Ok(());
    };
    let defined = match ty {
        VarType::Float64 => floats.iter().any(|t| t.name == dt),
        VarType::Enumeration => enums.iter().any(|t| t.name == dt),
        VarType::Int32 | VarType::Boolean => false,
    };
    if defined {
        return Ok(());
    }
    err(format!(
        "variable {name}: declaredType \"{dt}\" is not defined in TypeDefinitions as a type for this variable"
    ))
}

/// The causality and variability combinations the standard allows for the type.
pub(crate) fn combination_is_allowed(ty: VarType, c: Causality, v: Variability) -> bool {
    use Causality as C;
    use Variability as V;
    match (c, v) {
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
    }
}

pub(crate) fn causality_and_variability_are_allowed(
    name: &str,
    ty: VarType,
    causality: Causality,
    variability: Variability,
) -> Result<(), Error> {
    if combination_is_allowed(ty, causality, variability) {
        return Ok(());
    }
    err(format!(
        "variable {name}: causality=\"{}\" with variability=\"{}\" is not allowed for this type by the standard",
        causality.xml_name(),
        variability.xml_name()
    ))
}

/// The `initial` values the standard allows; the first is the default.
pub(crate) fn allowed_initials(c: Causality, v: Variability) -> &'static [Initial] {
    use Causality as C;
    match (c, v) {
        (C::Independent, _) => &[Initial::None],
        (C::Parameter, _) => &[Initial::Exact],
        (C::CalculatedParameter, _) => &[Initial::Calculated, Initial::Approx],
        (C::Input, _) => &[Initial::Exact],
        (_, Variability::Constant) => &[Initial::Exact],
        (C::Output | C::Local, _) => &[Initial::Calculated, Initial::Exact, Initial::Approx],
    }
}

/// An explicit `initial` must be allowed; inputs take none (FMI 3.0 gives them no `initial`).
pub(crate) fn initial_is_allowed(
    name: &str,
    initial: Initial,
    causality: Causality,
    variability: Variability,
) -> Result<(), Error> {
    if allowed_initials(causality, variability).contains(&initial) && causality != Causality::Input
    {
        return Ok(());
    }
    err(format!(
        "variable {name}: initial=\"{}\" is not allowed with causality=\"{}\" and variability=\"{}\"",
        initial.xml_name(),
        causality.xml_name(),
        variability.xml_name()
    ))
}

/// Start values: required for exact and approx, forbidden for calculated and the independent
/// variable.
pub(crate) fn start_is_given_exactly_when_needed(
    name: &str,
    initial: Initial,
    causality: Causality,
    has_start: bool,
) -> Result<(), Error> {
    match (initial, has_start) {
        (Initial::Exact | Initial::Approx, false) => {
            err(format!("variable {name}: a start value is required"))
        }
        (Initial::Calculated | Initial::None, true) => err(format!(
            "variable {name}: a start value is not allowed (causality=\"{}\", initial calculated)",
            causality.xml_name()
        )),
        _ => Ok(()),
    }
}

/// Every start value within `[min, max]`; an Int32 start fits 32 bits, an enumeration start is
/// one of its type's items.
pub(crate) fn start_is_within_bounds(
    name: &str,
    ty: VarType,
    start: &Option<Start>,
    a: &raw::VarAttrs,
    enum_type: Option<&EnumType>,
) -> Result<(), Error> {
    match start {
        Some(Start::Int(values)) => int_start_is_within_bounds(name, ty, values, a, enum_type),
        Some(Start::Float(values)) => {
            let bound = |m: &Option<String>, what: &str| {
                m.as_deref()
                    .map(|m| parse_f64(m, &format!("variable {name}: {what}")))
                    .transpose()
            };
            let (lo, hi) = (bound(&a.min, "min")?, bound(&a.max, "max")?);
            match values
                .iter()
                .find(|&&v| lo.is_some_and(|lo| v < lo) || hi.is_some_and(|hi| v > hi))
            {
                Some(v) => err(format!("variable {name}: start {v} is outside [min, max]")),
                None => Ok(()),
            }
        }
        None => Ok(()),
    }
}

fn int_start_is_within_bounds(
    name: &str,
    ty: VarType,
    values: &[i64],
    a: &raw::VarAttrs,
    enum_type: Option<&EnumType>,
) -> Result<(), Error> {
    let bound = |m: &Option<String>, what: &str| {
        m.as_deref()
            .map(|m| parse_i64(m, &format!("variable {name}: {what}")))
            .transpose()
    };
    let (lo, hi) = (bound(&a.min, "min")?, bound(&a.max, "max")?);
    for &v in values {
        if ty == VarType::Int32 && i32::try_from(v).is_err() {
            return err(format!("variable {name}: start {v} does not fit Int32"));
        }
        if lo.is_some_and(|lo| v < lo) || hi.is_some_and(|hi| v > hi) {
            return err(format!("variable {name}: start {v} is outside [min, max]"));
        }
        if ty == VarType::Enumeration
            && !enum_type.is_some_and(|e| e.items.iter().any(|i| i.value == v))
        {
            let t = a.declared_type.as_deref().unwrap_or("");
            return err(format!("variable {name}: start {v} is not an item of {t}"));
        }
    }
    Ok(())
}

pub(crate) fn names_and_value_references_are_unique(variables: &[Variable]) -> Result<(), Error> {
    let mut names = BTreeSet::new();
    let mut vrs = BTreeMap::new();
    for v in variables {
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
    Ok(())
}

pub(crate) fn exactly_one_independent_variable(variables: &[Variable]) -> Result<(), Error> {
    let n = variables
        .iter()
        .filter(|v| v.causality == Causality::Independent)
        .count();
    if n != 1 {
        return err("exactly one variable must have causality=\"independent\" (time)");
    }
    Ok(())
}

/// FMI 2.0 spreads an array over consecutive value references and names `name[i]`: those must
/// not collide with each other or with other variables.
pub(crate) fn fmi2_scalars_are_unique(variables: &[Variable]) -> Result<(), Error> {
    let mut vrs: BTreeMap<u32, String> = BTreeMap::new();
    let mut names = BTreeSet::new();
    for v in variables
        .iter()
        .filter(|v| v.causality != Causality::Independent)
    {
        for (vr, name) in fmi2_scalars(v) {
            if let Some(other) = vrs.insert(vr, name.clone()) {
                return err(format!(
                    "in the FMI 2.0 description, value reference {vr} would be used by both {other} and {name}"
                ));
            }
            if !names.insert(name.clone()) {
                return err(format!(
                    "in the FMI 2.0 description, name {name} would be used twice"
                ));
            }
        }
    }
    Ok(())
}

pub(crate) fn outputs_are_listed_in_order(
    variables: &[Variable],
    outputs: &[Unknown],
) -> Result<(), Error> {
    let expected: Vec<u32> = variables
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .map(|v| v.value_reference)
        .collect();
    let listed: Vec<u32> = outputs.iter().map(|u| u.value_reference).collect();
    if listed != expected {
        return err(format!(
            "ModelStructure/Output must list every output once, in the order of ModelVariables: expected {expected:?}, got {listed:?}"
        ));
    }
    Ok(())
}

pub(crate) fn initial_unknowns_are_listed(
    variables: &[Variable],
    initial_unknowns: &[Unknown],
) -> Result<(), Error> {
    let mut expected: Vec<u32> = variables
        .iter()
        .filter(|v| {
            (v.causality == Causality::Output
                && matches!(v.initial, Initial::Approx | Initial::Calculated))
                || v.causality == Causality::CalculatedParameter
        })
        .map(|v| v.value_reference)
        .collect();
    let mut listed: Vec<u32> = initial_unknowns.iter().map(|u| u.value_reference).collect();
    expected.sort_unstable();
    listed.sort_unstable();
    if listed != expected {
        return err(format!(
            "ModelStructure/InitialUnknown must list exactly the outputs with initial approx/calculated and the calculated parameters: expected {expected:?}, got {listed:?}"
        ));
    }
    Ok(())
}

pub(crate) fn dependencies_name_known_non_outputs(
    variables: &[Variable],
    outputs: &[Unknown],
    initial_unknowns: &[Unknown],
) -> Result<(), Error> {
    for u in outputs.iter().chain(initial_unknowns) {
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
    Ok(())
}

pub(crate) fn serializing_needs_get_and_set(
    serialize: bool,
    get_and_set: bool,
) -> Result<(), Error> {
    if serialize && !get_and_set {
        return err("canSerializeFMUState requires canGetAndSetFMUState");
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn message<T>(r: Result<T, Error>) -> String {
        match r {
            Ok(_) => String::from("accepted"),
            Err(e) => e.0,
        }
    }

    fn root(xml: &str) -> raw::Root {
        quick_xml::de::from_str(xml).unwrap_or_else(|e| panic!("{e}"))
    }

    fn var(name: &str, vr: u32, causality: Causality) -> Variable {
        Variable {
            name: name.into(),
            value_reference: vr,
            description: None,
            ty: VarType::Float64,
            causality,
            variability: Variability::Continuous,
            initial: Initial::Calculated,
            initial_explicit: false,
            declared_type: None,
            len: 1,
            is_array: false,
            start: None,
            min: None,
            max: None,
        }
    }

    fn attrs(min: Option<&str>, max: Option<&str>) -> raw::VarAttrs {
        let mut xml = String::from("<Float64 name=\"x\"");
        for (k, v) in [("min", min), ("max", max)] {
            if let Some(v) = v {
                xml.push_str(&format!(" {k}=\"{v}\""));
            }
        }
        xml.push_str("/>");
        quick_xml::de::from_str(&xml).unwrap_or_else(|e| panic!("{e}"))
    }

    #[test]
    fn co_simulation_only_refuses_other_interfaces() {
        let me = root(r#"<fmiModelDescription><ModelExchange/></fmiModelDescription>"#);
        assert!(message(co_simulation_only(&me)).contains("only the CoSimulation interface"));
        let cs = root(r#"<fmiModelDescription><CoSimulation/></fmiModelDescription>"#);
        assert!(co_simulation_only(&cs).is_ok());
    }

    #[test]
    fn model_identifier_must_be_a_c_identifier() {
        assert!(model_identifier_is_a_c_identifier("Spine_2").is_ok());
        for bad in ["2Spine", "a b", "", "x-y"] {
            assert!(model_identifier_is_a_c_identifier(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn event_mode_and_intermediate_update_are_refused() {
        let cs = |attr: &str| {
            root(&format!(
                "<fmiModelDescription><CoSimulation {attr}/></fmiModelDescription>"
            ))
            .co_simulation
            .unwrap_or_else(|| panic!("no CoSimulation"))
        };
        let refused = |attr: &str| message(no_event_mode_or_intermediate_update(&cs(attr)));
        assert!(refused(r#"hasEventMode="true""#).contains("hasEventMode"));
        assert!(refused(r#"providesIntermediateUpdate="true""#).contains("Intermediate"));
        assert!(refused(r#"hasEventMode="yes""#).contains("is not a boolean"));
        assert_eq!(refused(r#"hasEventMode="false""#), "accepted");
    }

    #[test]
    fn a_name_defined_twice_is_refused() {
        let names = [String::from("m"), String::from("s")];
        assert!(name_is_new(names.iter(), "kg", || "twice".into()).is_ok());
        assert_eq!(
            message(name_is_new(names.iter(), "s", || "twice".into())),
            "twice"
        );
    }

    #[test]
    fn type_names_are_unique_across_kinds() {
        let float = FloatType {
            name: "T".into(),
            quantity: None,
            unit: None,
            display_unit: None,
        };
        let enumeration = EnumType {
            name: "T".into(),
            quantity: None,
            items: vec![],
        };
        assert!(type_names_are_unique(std::slice::from_ref(&float), &[]).is_ok());
        assert_eq!(
            message(type_names_are_unique(&[float], &[enumeration])),
            "type \"T\" is defined twice"
        );
    }

    #[test]
    fn initial_must_be_one_the_standard_allows() {
        use Causality as C;
        use Variability as V;
        assert_eq!(
            allowed_initials(C::Output, V::Continuous)[0],
            Initial::Calculated
        );
        assert_eq!(allowed_initials(C::Parameter, V::Fixed), &[Initial::Exact]);
        assert!(initial_is_allowed("x", Initial::Approx, C::Output, V::Continuous).is_ok());
        assert!(initial_is_allowed("x", Initial::Calculated, C::Parameter, V::Fixed).is_err());
        // An input takes no initial at all, even the one that would be its default.
        assert!(initial_is_allowed("x", Initial::Exact, C::Input, V::Continuous).is_err());
    }

    #[test]
    fn float_start_must_be_within_min_and_max() {
        let start = Some(Start::Float(vec![0.5, 2.0]));
        let within =
            start_is_within_bounds("x", VarType::Float64, &start, &attrs(Some("0"), None), None);
        assert!(within.is_ok());
        let above =
            start_is_within_bounds("x", VarType::Float64, &start, &attrs(None, Some("1")), None);
        assert_eq!(message(above), "variable x: start 2 is outside [min, max]");
    }

    #[test]
    fn int32_start_must_fit_32_bits() {
        let start = Some(Start::Int(vec![1 << 40]));
        let r = start_is_within_bounds("n", VarType::Int32, &start, &attrs(None, None), None);
        assert!(message(r).contains("does not fit Int32"));
    }

    #[test]
    fn only_fmi_3_0_descriptions_are_read() {
        assert!(fmi_version_is_3_0(Some("3.0")).is_ok());
        assert!(message(fmi_version_is_3_0(Some("2.0"))).contains("must be \"3.0\""));
        assert!(fmi_version_is_3_0(None).is_err());
    }

    #[test]
    fn units_come_only_through_declared_types() {
        let plain = attrs(None, None);
        assert!(units_only_through_declared_types("x", VarType::Float64, &plain).is_ok());
        let with_unit: raw::VarAttrs =
            quick_xml::de::from_str(r#"<Float64 name="x" unit="m"/>"#).unwrap();
        let r = units_only_through_declared_types("x", VarType::Float64, &with_unit);
        assert!(message(r).contains("variable x: give unit"));
    }

    #[test]
    fn fmi2_array_elements_may_not_collide() {
        let mut arr = var("s", 10, Causality::Output);
        arr.len = 3;
        arr.is_array = true;
        let next = var("y", 13, Causality::Output);
        assert!(fmi2_scalars_are_unique(&[arr.clone(), next]).is_ok());
        let inside = var("y", 12, Causality::Output);
        let r = fmi2_scalars_are_unique(&[arr, inside]);
        assert!(message(r).contains("value reference 12 would be used by both"));
    }

    #[test]
    fn outputs_are_listed_once_in_order() {
        let vars = [
            var("a", 1, Causality::Output),
            var("b", 2, Causality::Output),
        ];
        let u = |vr: u32| Unknown {
            value_reference: vr,
            dependencies: Some(vec![]),
        };
        assert!(outputs_are_listed_in_order(&vars, &[u(1), u(2)]).is_ok());
        assert!(outputs_are_listed_in_order(&vars, &[u(2), u(1)]).is_err());
        assert!(outputs_are_listed_in_order(&vars, &[u(1)]).is_err());
    }

    #[test]
    fn initial_unknowns_are_the_calculated_outputs_and_parameters() {
        let mut exact = var("e", 2, Causality::Output);
        exact.initial = Initial::Exact;
        let vars = [
            var("y", 1, Causality::Output),
            exact,
            var("p", 3, Causality::CalculatedParameter),
        ];
        let u = |vr: u32| Unknown {
            value_reference: vr,
            dependencies: None,
        };
        assert!(initial_unknowns_are_listed(&vars, &[u(3), u(1)]).is_ok());
        assert!(initial_unknowns_are_listed(&vars, &[u(1)]).is_err());
        assert!(initial_unknowns_are_listed(&vars, &[u(1), u(2), u(3)]).is_err());
    }

    #[test]
    fn exactly_one_independent_variable_is_required() {
        let time = var("time", 0, Causality::Independent);
        let y = var("y", 1, Causality::Output);
        assert!(exactly_one_independent_variable(&[time.clone(), y.clone()]).is_ok());
        assert!(exactly_one_independent_variable(std::slice::from_ref(&y)).is_err());
        assert!(exactly_one_independent_variable(&[time.clone(), time]).is_err());
    }

    #[test]
    fn dependencies_may_not_name_outputs() {
        let vars = [
            var("u", 1, Causality::Input),
            var("y", 2, Causality::Output),
        ];
        let on = |vr: u32| Unknown {
            value_reference: 2,
            dependencies: Some(vec![vr]),
        };
        assert!(dependencies_name_known_non_outputs(&vars, &[on(1)], &[]).is_ok());
        let r = dependencies_name_known_non_outputs(&vars, &[on(2)], &[]);
        assert_eq!(message(r), "ModelStructure: 2 may not depend on output y");
    }

    #[test]
    fn serializing_needs_get_and_set_state() {
        assert!(serializing_needs_get_and_set(true, true).is_ok());
        assert!(serializing_needs_get_and_set(false, false).is_ok());
        assert!(serializing_needs_get_and_set(true, false).is_err());
    }

    #[test]
    fn combinations_follow_the_standard_table() {
        use Causality as C;
        use Variability as V;
        assert!(combination_is_allowed(
            VarType::Float64,
            C::Input,
            V::Continuous
        ));
        assert!(!combination_is_allowed(
            VarType::Int32,
            C::Input,
            V::Continuous
        ));
        assert!(!combination_is_allowed(
            VarType::Float64,
            C::Parameter,
            V::Continuous
        ));
        assert!(combination_is_allowed(
            VarType::Float64,
            C::Local,
            V::Constant
        ));
    }
}
