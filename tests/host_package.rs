//! The packaged FMUs as files: archive layout, the one source of their descriptions, the exported
//! C API, and the glibc the binary needs.
// Test code: a failed expectation panics, which is how a test fails.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod host_support;

use std::collections::BTreeSet;
use std::io::Read;
use std::path::Path;
use std::process::Command;

use host_support::{fmu, Version};

/// What manylinux2014 promises: the FMU must load on a distribution with glibc 2.17.
const GLIBC_MAX: [u32; 2] = [2, 17];

fn entries(path: &Path) -> Vec<(String, Vec<u8>)> {
    let file = std::fs::File::open(path).unwrap();
    let mut zip = zip::ZipArchive::new(file).unwrap();
    (0..zip.len())
        .map(|i| {
            let mut entry = zip.by_index(i).unwrap();
            let mut bytes = Vec::new();
            entry.read_to_end(&mut bytes).unwrap();
            (entry.name().to_owned(), bytes)
        })
        .collect()
}

fn file<'a>(entries: &'a [(String, Vec<u8>)], name: &str) -> &'a [u8] {
    entries
        .iter()
        .find(|(n, _)| n == name)
        .map(|(_, b)| b.as_slice())
        .unwrap_or_else(|| panic!("the FMU has no {name}"))
}

fn binary_path(version: Version) -> &'static str {
    match version {
        Version::Fmi2 => "binaries/linux64/ViscoelasticSpine.so",
        Version::Fmi3 => "binaries/x86_64-linux/ViscoelasticSpine.so",
    }
}

fn repo_file(name: &str) -> Vec<u8> {
    std::fs::read(Path::new(env!("CARGO_MANIFEST_DIR")).join(name)).unwrap()
}

fn attribute<'a>(xml: &'a str, element: &str, name: &str) -> &'a str {
    let start = xml
        .find(&format!("<{element}"))
        .unwrap_or_else(|| panic!("no <{element}>"));
    let rest = &xml[start..];
    let key = format!(" {name}=\"");
    let at = rest
        .find(&key)
        .unwrap_or_else(|| panic!("<{element}> has no {name}"))
        + key.len();
    &rest[at..at + rest[at..].find('"').unwrap()]
}

#[test]
fn archives_have_the_standard_layout() {
    for version in Version::ALL {
        let Some(path) = fmu(version) else { return };
        let entries = entries(&path);
        let files: BTreeSet<&str> = entries
            .iter()
            .map(|(n, _)| n.as_str())
            .filter(|n| !n.ends_with('/'))
            .collect();
        let license = match version {
            Version::Fmi2 => "documentation/LICENSE.txt",
            Version::Fmi3 => "documentation/licenses/license.txt",
        };
        let expected: BTreeSet<&str> = [
            "modelDescription.xml",
            binary_path(version),
            "documentation/index.html",
            license,
        ]
        .into_iter()
        .collect();
        assert_eq!(files, expected, "{}", path.display());
        for (name, _) in &entries {
            assert!(
                !name.contains('\\') && !name.starts_with('/') && !name.contains(".."),
                "zip path {name:?} in {}",
                path.display()
            );
        }
        for (inside, source) in [
            ("documentation/index.html", "fmu-doc/index.html"),
            (license, "LICENSE"),
        ] {
            assert!(
                file(&entries, inside) == repo_file(source).as_slice(),
                "{inside} in {} differs from {source} (a stale FMU? cargo xtask fmu rebuilds it)",
                path.display()
            );
        }
    }
}

#[test]
fn both_descriptions_come_from_the_one_source() {
    let (Some(fmu2), Some(fmu3)) = (fmu(Version::Fmi2), fmu(Version::Fmi3)) else {
        return;
    };
    let e2 = entries(&fmu2);
    let e3 = entries(&fmu3);
    let source = repo_file("modelDescription.xml");
    assert_eq!(file(&e3, "modelDescription.xml"), source.as_slice());
    let xml3 = std::str::from_utf8(&source).unwrap();
    let xml2 = std::str::from_utf8(file(&e2, "modelDescription.xml")).unwrap();
    assert_eq!(attribute(xml3, "fmiModelDescription", "fmiVersion"), "3.0");
    assert_eq!(attribute(xml2, "fmiModelDescription", "fmiVersion"), "2.0");
    // One library serves both versions, so both must carry the token it checks.
    assert_eq!(
        attribute(xml2, "fmiModelDescription", "guid"),
        attribute(xml3, "fmiModelDescription", "instantiationToken")
    );
    for name in ["modelName", "version", "author", "copyright", "license"] {
        let v3 = attribute(xml3, "fmiModelDescription", name);
        assert!(!v3.is_empty(), "{name} is empty");
        assert_eq!(attribute(xml2, "fmiModelDescription", name), v3, "{name}");
    }
    assert_eq!(
        file(&e2, binary_path(Version::Fmi2)),
        file(&e3, binary_path(Version::Fmi3)),
        "one library for both versions"
    );
}

/// The packaged library, unpacked where `objdump` can read it.
fn unpacked_binary(version: Version) -> Option<std::path::PathBuf> {
    let path = fmu(version)?;
    let entries = entries(&path);
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("host_package_{version:?}"));
    std::fs::create_dir_all(&dir).unwrap();
    let so = dir.join("ViscoelasticSpine.so");
    std::fs::write(&so, file(&entries, binary_path(version))).unwrap();
    Some(so)
}

fn dynamic_symbols(so: &Path) -> String {
    let out = Command::new("objdump").arg("-T").arg(so).output().unwrap();
    assert!(out.status.success(), "objdump -T {}", so.display());
    String::from_utf8(out.stdout).unwrap()
}

#[test]
fn the_binary_needs_at_most_glibc_2_17() {
    for version in Version::ALL {
        let Some(so) = unpacked_binary(version) else {
            return;
        };
        let table = dynamic_symbols(&so);
        let mut versions = Vec::new();
        for (at, key) in table.match_indices("GLIBC_") {
            let tag: String = table[at + key.len()..]
                .chars()
                .take_while(|c| c.is_ascii_digit() || *c == '.')
                .collect();
            let version: Vec<u32> = tag
                .split('.')
                .map(|p| p.parse().unwrap_or_else(|_| panic!("GLIBC_{tag}")))
                .collect();
            versions.push(version);
        }
        let newest = versions.iter().max().expect("the library uses glibc");
        assert!(
            newest.as_slice() <= GLIBC_MAX.as_slice(),
            "{version:?}: needs GLIBC_{newest:?}"
        );
    }
}

const FMI2_FUNCTIONS: &[&str] = &[
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2EnterEventMode",
    "fmi2NewDiscreteStates",
    "fmi2EnterContinuousTimeMode",
    "fmi2CompletedIntegratorStep",
    "fmi2SetTime",
    "fmi2SetContinuousStates",
    "fmi2GetDerivatives",
    "fmi2GetEventIndicators",
    "fmi2GetContinuousStates",
    "fmi2GetNominalsOfContinuousStates",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

const FMI3_FUNCTIONS: &[&str] = &[
    "fmi3GetVersion",
    "fmi3SetDebugLogging",
    "fmi3InstantiateModelExchange",
    "fmi3InstantiateCoSimulation",
    "fmi3InstantiateScheduledExecution",
    "fmi3FreeInstance",
    "fmi3EnterInitializationMode",
    "fmi3ExitInitializationMode",
    "fmi3EnterEventMode",
    "fmi3Terminate",
    "fmi3Reset",
    "fmi3GetFloat32",
    "fmi3GetFloat64",
    "fmi3GetInt8",
    "fmi3GetUInt8",
    "fmi3GetInt16",
    "fmi3GetUInt16",
    "fmi3GetInt32",
    "fmi3GetUInt32",
    "fmi3GetInt64",
    "fmi3GetUInt64",
    "fmi3GetBoolean",
    "fmi3GetString",
    "fmi3GetBinary",
    "fmi3GetClock",
    "fmi3SetFloat32",
    "fmi3SetFloat64",
    "fmi3SetInt8",
    "fmi3SetUInt8",
    "fmi3SetInt16",
    "fmi3SetUInt16",
    "fmi3SetInt32",
    "fmi3SetUInt32",
    "fmi3SetInt64",
    "fmi3SetUInt64",
    "fmi3SetBoolean",
    "fmi3SetString",
    "fmi3SetBinary",
    "fmi3SetClock",
    "fmi3GetNumberOfVariableDependencies",
    "fmi3GetVariableDependencies",
    "fmi3GetFMUState",
    "fmi3SetFMUState",
    "fmi3FreeFMUState",
    "fmi3SerializedFMUStateSize",
    "fmi3SerializeFMUState",
    "fmi3DeserializeFMUState",
    "fmi3GetDirectionalDerivative",
    "fmi3GetAdjointDerivative",
    "fmi3EnterConfigurationMode",
    "fmi3ExitConfigurationMode",
    "fmi3GetIntervalDecimal",
    "fmi3GetIntervalFraction",
    "fmi3GetShiftDecimal",
    "fmi3GetShiftFraction",
    "fmi3SetIntervalDecimal",
    "fmi3SetIntervalFraction",
    "fmi3SetShiftDecimal",
    "fmi3SetShiftFraction",
    "fmi3EvaluateDiscreteStates",
    "fmi3UpdateDiscreteStates",
    "fmi3EnterContinuousTimeMode",
    "fmi3CompletedIntegratorStep",
    "fmi3SetTime",
    "fmi3SetContinuousStates",
    "fmi3GetContinuousStateDerivatives",
    "fmi3GetEventIndicators",
    "fmi3GetContinuousStates",
    "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators",
    "fmi3GetNumberOfContinuousStates",
    "fmi3EnterStepMode",
    "fmi3GetOutputDerivatives",
    "fmi3DoStep",
    "fmi3ActivateModelPartition",
];

#[test]
fn the_binary_exports_every_function_of_both_headers() {
    assert_eq!(FMI2_FUNCTIONS.len(), 44);
    assert_eq!(FMI3_FUNCTIONS.len(), 75);
    let Some(so) = unpacked_binary(Version::Fmi3) else {
        return;
    };
    let table = dynamic_symbols(&so);
    // Defined (not *UND*) function symbols, by name (the last column).
    let defined: BTreeSet<&str> = table
        .lines()
        .filter(|line| line.contains(" DF ") && !line.contains("*UND*"))
        .filter_map(|line| line.split_whitespace().last())
        .collect();
    let missing: Vec<&&str> = FMI2_FUNCTIONS
        .iter()
        .chain(FMI3_FUNCTIONS)
        .filter(|f| !defined.contains(**f))
        .collect();
    assert!(missing.is_empty(), "not exported: {missing:?}");
    // Nothing else of ours leaks out as an FMI-looking symbol with a typo.
    let extra: Vec<&&str> = defined
        .iter()
        .filter(|s| {
            s.starts_with("fmi") && !FMI2_FUNCTIONS.contains(s) && !FMI3_FUNCTIONS.contains(s)
        })
        .collect();
    assert!(extra.is_empty(), "unexpected exports: {extra:?}");
}

/// Names of the model variables of a model description (the elements inside ModelVariables).
fn variable_names(xml: &str) -> Vec<String> {
    let start = xml.find("<ModelVariables>").expect("<ModelVariables>");
    let end = xml.find("</ModelVariables>").expect("</ModelVariables>");
    let mut names = Vec::new();
    for element in xml[start..end].split('<').skip(1) {
        if element.starts_with('/') || element.starts_with('!') {
            continue;
        }
        let kind = element.split_whitespace().next().unwrap_or("");
        if kind.starts_with("Dimension") || kind.starts_with("Item") {
            continue;
        }
        if let Some(at) = element.find(" name=\"") {
            let rest = &element[at + 7..];
            names.push(rest[..rest.find('"').unwrap()].to_owned());
        }
    }
    names
}

/// Whether `word` occurs in `text` with no identifier character on either side.
fn names_word(text: &str, word: &str) -> bool {
    let ident = |c: Option<char>| c.is_some_and(|c| c.is_ascii_alphanumeric() || c == '_');
    text.match_indices(word).any(|(at, _)| {
        !ident(text[..at].chars().next_back()) && !ident(text[at + word.len()..].chars().next())
    })
}

/// The documentation shipped in an FMU names every variable of its model description, so that
/// a variable added to the description without its documentation fails here.
#[test]
fn documentation_names_every_variable() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut dirs = vec![root.to_path_buf()];
    if let Ok(entries) = std::fs::read_dir(root.join("fmus")) {
        dirs.extend(entries.filter_map(|e| e.ok().map(|e| e.path())));
    }
    let mut checked = 0;
    for dir in dirs {
        let (md, doc) = (
            dir.join("modelDescription.xml"),
            dir.join("fmu-doc/index.html"),
        );
        if !md.is_file() || !doc.is_file() {
            continue;
        }
        let xml = std::fs::read_to_string(&md).unwrap();
        let html = std::fs::read_to_string(&doc).unwrap();
        let names = variable_names(&xml);
        assert!(!names.is_empty(), "{}: no variables", md.display());
        let undocumented: Vec<&String> = names.iter().filter(|n| !names_word(&html, n)).collect();
        assert!(
            undocumented.is_empty(),
            "{} does not name {undocumented:?}",
            doc.display()
        );
        checked += 1;
    }
    assert!(checked >= 1, "the spine's documentation was not found");
    assert!(names_word("<td>hipForce</td>", "hipForce"));
    assert!(!names_word("peakHeadAcceleration", "headAcceleration"));
}
