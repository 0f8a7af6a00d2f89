use super::*;
use crate::tables::{screaming, snake};

const XML: &str = include_str!("../../../modelDescription.xml");

/// The XML with `from` replaced by `to` and the token updated to match, so that only the
/// intended inconsistency is left.
fn edited(from: &str, to: &str) -> String {
    assert!(XML.contains(from), "test edit target not found: {from}");
    retoken(&XML.replacen(from, to, 1))
}

fn retoken(xml: &str) -> String {
    let token = instantiation_token(xml);
    let d = parse_token(xml);
    xml.replacen(&d, &token, 1)
}

fn parse_token(xml: &str) -> String {
    let key = "instantiationToken=\"";
    let i = xml.find(key).unwrap() + key.len();
    let j = xml[i..].find('"').unwrap();
    xml[i..i + j].to_string()
}

fn refused(xml: &str) -> String {
    match parse(xml) {
        Ok(_) => panic!("the description was accepted"),
        Err(e) => e.0,
    }
}

#[test]
fn spine_description_is_accepted() {
    let d = parse(XML).unwrap();
    assert_eq!(d.model_identifier, "ViscoelasticSpine");
    // Every variable element of the description (the description is the source of truth).
    let elements = [
        "<Float64 name=",
        "<Int32 name=",
        "<Enumeration name=",
        "<Boolean name=",
    ];
    let declared: usize = elements.iter().map(|e| XML.matches(e).count()).sum();
    assert_eq!(d.variables.len(), declared);
    assert!(d.fmi2_can_interpolate_inputs);
    assert_eq!(d.max_output_derivative_order, 1);
    let stress = d.variables.iter().find(|v| v.name == "stress").unwrap();
    assert_eq!((stress.len, stress.is_array), (11, true));
    let time = d.variables.iter().find(|v| v.name == "time").unwrap();
    assert_eq!(time.causality, Causality::Independent);
}

#[test]
fn token_is_a_guid_of_the_content() {
    let t = instantiation_token(XML);
    assert_eq!(t.len(), 38);
    assert!(t.starts_with('{') && t.ends_with('}'));
    let parts: Vec<usize> = t[1..37].split('-').map(str::len).collect();
    assert_eq!(parts, vec![8, 4, 4, 4, 12]);
    // The token does not depend on its own value, nor on carriage returns...
    assert_eq!(instantiation_token(&XML.replace(&parse_token(XML), "x")), t);
    assert_eq!(instantiation_token(&XML.replace('\n', "\r\n")), t);
    // ...but on every other byte.
    assert_ne!(instantiation_token(&XML.replacen("0.762", "0.763", 1)), t);
}

#[test]
fn stale_token_is_refused_with_the_right_one() {
    let xml = XML.replacen("0.762", "0.763", 1);
    let msg = refused(&xml);
    assert!(msg.contains(&instantiation_token(&xml)), "{msg}");
}

#[test]
fn duplicate_value_reference_is_refused() {
    let msg = refused(&edited(
        "name=\"density\" valueReference=\"3\"",
        "name=\"density\" valueReference=\"2\"",
    ));
    assert_eq!(msg, "value reference 2 is used by both length and density");
}

#[test]
fn duplicate_name_is_refused() {
    let msg = refused(&edited("name=\"density\"", "name=\"length\""));
    assert_eq!(msg, "variable name \"length\" is used twice");
}

#[test]
fn fmi2_expansion_collision_is_refused() {
    // stress[2] would take value reference 101 in FMI 2.0.
    let xml = retoken(
        &XML.replacen(
            "name=\"peakStressTime\" valueReference=\"19\"",
            "name=\"peakStressTime\" valueReference=\"101\"",
            1,
        )
        .replace(
            "<Output valueReference=\"19\"",
            "<Output valueReference=\"101\"",
        )
        .replace(
            "<InitialUnknown valueReference=\"19\"",
            "<InitialUnknown valueReference=\"101\"",
        ),
    );
    let msg = refused(&xml);
    assert!(
        msg.contains("value reference 101 would be used by both"),
        "{msg}"
    );
}

#[test]
fn missing_start_value_is_refused() {
    let msg = refused(&edited(
        "declaredType=\"Length\" start=\"0.762\"",
        "declaredType=\"Length\"",
    ));
    assert_eq!(msg, "variable length: a start value is required");
}

#[test]
fn start_on_calculated_output_is_refused() {
    let msg = refused(&edited(
        "declaredType=\"Velocity\" description=\"Elastic",
        "declaredType=\"Velocity\" start=\"1\" description=\"Elastic",
    ));
    assert!(
        msg.starts_with("variable waveSpeed: a start value is not allowed"),
        "{msg}"
    );
}

#[test]
fn undefined_declared_type_is_refused() {
    let msg = refused(&edited(
        "declaredType=\"Density\"",
        "declaredType=\"Undefined\"",
    ));
    assert!(
        msg.contains("declaredType \"Undefined\" is not defined"),
        "{msg}"
    );
}

#[test]
fn unit_on_float64_variable_is_refused() {
    let msg = refused(&edited(
        "declaredType=\"Density\"",
        "declaredType=\"Density\" unit=\"kg/m3\"",
    ));
    assert!(msg.contains("through a Float64Type"), "{msg}");
}

#[test]
fn forbidden_causality_variability_combinations_are_refused() {
    // A parameter cannot be continuous; an Int32 cannot be continuous; an input cannot be fixed.
    let msg = refused(&edited(
        "name=\"length\" valueReference=\"2\" causality=\"parameter\" variability=\"fixed\"",
        "name=\"length\" valueReference=\"2\" causality=\"parameter\" variability=\"continuous\"",
    ));
    assert!(
        msg.contains("causality=\"parameter\" with variability=\"continuous\""),
        "{msg}"
    );
    let msg = refused(&edited(
        "causality=\"input\" variability=\"continuous\"",
        "causality=\"input\" variability=\"fixed\"",
    ));
    assert!(
        msg.contains("causality=\"input\" with variability=\"fixed\""),
        "{msg}"
    );
    let msg = refused(&edited(
        "name=\"cells\" valueReference=\"6\" causality=\"parameter\" variability=\"fixed\"",
        "name=\"cells\" valueReference=\"6\" causality=\"local\" variability=\"continuous\"",
    ));
    assert!(msg.contains("variable cells"), "{msg}");
}

#[test]
fn undefined_unit_and_display_unit_are_refused() {
    let msg = refused(&edited(
        "unit=\"kg/m3\" displayUnit",
        "unit=\"lb/ft3\" displayUnit",
    ));
    assert!(
        msg.contains("unit \"lb/ft3\" is not in UnitDefinitions"),
        "{msg}"
    );
    let msg = refused(&edited(
        "displayUnit=\"slug/ft3\"",
        "displayUnit=\"lb/ft3\"",
    ));
    assert!(
        msg.contains("display unit \"lb/ft3\" is not defined"),
        "{msg}"
    );
}

#[test]
fn enumeration_start_must_be_an_item() {
    let msg = refused(&edited(
        "declaredType=\"Material\" start=\"2\"",
        "declaredType=\"Material\" start=\"4\"",
    ));
    assert_eq!(msg, "variable material: start 4 is not an item of Material");
}

#[test]
fn int_start_outside_range_is_refused() {
    let msg = refused(&edited("start=\"100\" min=\"1\"", "start=\"0\" min=\"1\""));
    assert_eq!(msg, "variable cells: start 0 is outside [min, max]");
}

#[test]
fn model_structure_must_list_every_output_with_dependencies() {
    let msg = refused(&edited(
        "    <Output valueReference=\"14\" dependencies=\"\"/>\n",
        "",
    ));
    assert!(
        msg.contains("ModelStructure/Output must list every output"),
        "{msg}"
    );
    let msg = refused(&edited("    <InitialUnknown valueReference=\"8\"/>\n", ""));
    assert!(msg.contains("InitialUnknown must list exactly"), "{msg}");
    let msg = refused(&edited(
        "<Output valueReference=\"11\" dependencies=\"\"/>",
        "<Output valueReference=\"11\" dependencies=\"9999\"/>",
    ));
    assert!(
        msg.contains("depends on unknown value reference 9999"),
        "{msg}"
    );
}

#[test]
fn fmi2_version_is_refused_as_source() {
    let msg = refused(&edited("fmiVersion=\"3.0\"", "fmiVersion=\"2.0\""));
    assert!(msg.contains("fmiVersion must be \"3.0\""), "{msg}");
}

#[test]
fn array_start_must_have_every_element() {
    let msg = refused(&edited(
        "declaredType=\"Stress\" description=\"Stress at x = 0,",
        "declaredType=\"Stress\" initial=\"exact\" start=\"1 2\" description=\"Stress at x = 0,",
    ));
    assert_eq!(msg, "variable stress: start has 2 values, expected 11");
}

/// Attribute value of `key` in the first element of the XML text that starts with `prefix`.
fn attr_of<'a>(xml: &'a str, prefix: &str, key: &str) -> Option<&'a str> {
    let i = xml.find(prefix)?;
    let elem = &xml[i..i + xml[i..].find('>')?];
    let k = format!(" {key}=\"");
    let j = elem.find(&k)? + k.len();
    Some(&elem[j..j + elem[j..].find('"')?])
}

#[test]
fn fmi2_description_is_derived() {
    let x = fmi2_description(XML).unwrap();
    let token = instantiation_token(XML);
    assert_eq!(
        attr_of(&x, "<fmiModelDescription", "fmiVersion"),
        Some("2.0")
    );
    assert_eq!(
        attr_of(&x, "<fmiModelDescription", "guid"),
        Some(token.as_str())
    );
    for (k, v) in [
        ("author", "ViscoelasticSpine developers"),
        ("version", "0.1.0"),
        ("license", "MIT"),
    ] {
        assert_eq!(attr_of(&x, "<fmiModelDescription", k), Some(v));
    }
    for (k, v) in [
        ("modelIdentifier", "ViscoelasticSpine"),
        ("canInterpolateInputs", "true"),
        ("maxOutputDerivativeOrder", "1"),
        ("canGetAndSetFMUstate", "true"),
        ("canSerializeFMUstate", "true"),
        ("canHandleVariableCommunicationStepSize", "true"),
        ("canBeInstantiatedOnlyOncePerProcess", "false"),
    ] {
        assert_eq!(attr_of(&x, "<CoSimulation", k), Some(v), "{k}");
    }
    // The array became 11 scalars on consecutive value references, named name[i].
    for i in 1..=11u32 {
        let prefix = format!("<ScalarVariable name=\"stress[{i}]\"");
        assert_eq!(
            attr_of(&x, &prefix, "valueReference"),
            Some((99 + i).to_string().as_str())
        );
    }
    assert!(!x.contains("name=\"stress\""));
    // No independent variable, units on Real, the enumeration as a SimpleType.
    assert!(!x.contains("name=\"time\""));
    let base = x.find("name=\"baseAcceleration\"").unwrap();
    assert_eq!(attr_of(&x[base..], "<Real", "unit"), Some("m/s2"));
    assert_eq!(attr_of(&x[base..], "<Real", "displayUnit"), Some("g"));
    assert!(x.contains("<SimpleType name=\"Material\">"));
    let mat = x.find("name=\"material\"").unwrap();
    assert_eq!(
        attr_of(&x[mat..], "<Enumeration", "declaredType"),
        Some("Material")
    );
    // 19 scalar outputs + 11 stress elements, all without dependencies.
    let outputs = &x[x.find("<Outputs>").unwrap()..x.find("</Outputs>").unwrap()];
    assert_eq!(outputs.matches("<Unknown ").count(), 30);
    assert_eq!(outputs.matches("dependencies=\"\"").count(), 30);
    // A Boolean keeps its type and writes its start as true or false.
    let pre = x.find("name=\"gravityPreload\"").unwrap();
    assert_eq!(attr_of(&x[pre..], "<Boolean", "start"), Some("false"));
    // The result is itself well-formed XML.
    quick_xml::de::from_str::<raw::Ignored>(&x).unwrap();
}

#[test]
fn fmi2_indices_are_one_based_positions() {
    let x = fmi2_description(XML).unwrap();
    let vars = &x[x.find("<ModelVariables>").unwrap()..x.find("</ModelVariables>").unwrap()];
    let names: Vec<&str> = vars
        .match_indices("<ScalarVariable name=\"")
        .map(|(i, m)| {
            let s = &vars[i + m.len()..];
            &s[..s.find('"').unwrap()]
        })
        .collect();
    let outputs = &x[x.find("<Outputs>").unwrap()..x.find("</Outputs>").unwrap()];
    let first = attr_of(outputs, "<Unknown", "index").unwrap();
    let idx: usize = first.parse().unwrap();
    assert_eq!(names[idx - 1], "headAcceleration");
    let initial = &x[x.find("<InitialUnknowns>").unwrap()..x.find("</InitialUnknowns>").unwrap()];
    let list: Vec<usize> = initial
        .match_indices("index=\"")
        .map(|(i, m)| {
            let s = &initial[i + m.len()..];
            s[..s.find('"').unwrap()].parse().unwrap()
        })
        .collect();
    let mut sorted = list.clone();
    sorted.sort_unstable();
    assert_eq!(list, sorted, "InitialUnknowns must be sorted by index");
    assert_eq!(names[list[0] - 1], "waveSpeed");
    assert_eq!(list.len(), 5 + 19 + 11);
}

#[test]
fn rust_tables_carry_the_table() {
    let r = rust_tables(XML).unwrap();
    assert!(r.contains("pub const BASE_ACCELERATION: u32 = 1;"));
    assert!(r.contains("pub const YOUNGS_MODULUS: f64 = 1197000.0;"));
    assert!(r.contains("pub const CELLS: i64 = 100;"));
    assert!(r.contains("pub mod material {"));
    assert!(r.contains("pub const MAXWELL: i64 = 2;"));
    assert!(r.contains(&format!("\"{}\"", instantiation_token(XML))));
    assert!(r.contains("name: \"stress\", ty: ::fmu_shell::VarType::Float64"));
}

#[test]
fn screaming_case() {
    assert_eq!(screaming("baseAcceleration"), "BASE_ACCELERATION");
    assert_eq!(screaming("youngsModulus"), "YOUNGS_MODULUS");
    assert_eq!(screaming("time"), "TIME");
    assert_eq!(snake("Material"), "material");
}

#[test]
fn runtime_log_categories_are_required() {
    let msg = refused(&edited(
        "    <Category name=\"logCalls\" description=\"Trace of the FMI calls\"/>\n",
        "",
    ));
    assert!(
        msg.contains("LogCategories must declare \"logCalls\""),
        "{msg}"
    );
}

#[test]
fn unknown_annotation_setting_is_refused() {
    let msg = refused(&edited(
        "fmi2.canInterpolateInputs=true",
        "fmi2.canInterpolateInputs=true fmi2.frobnicate=1",
    ));
    assert!(
        msg.contains("unknown setting \"fmi2.frobnicate=1\""),
        "{msg}"
    );
}

#[test]
fn double_hyphen_in_a_comment_is_refused() {
    let msg = refused(&edited(
        "The one source of truth",
        "The one source -- of truth",
    ));
    assert!(msg.contains("contains \"--\", which XML forbids"), "{msg}");
}
