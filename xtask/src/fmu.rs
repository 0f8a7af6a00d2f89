//! `cargo xtask fmu`: the release library built for glibc 2.17, packaged as FMI 2.0 and FMI 3.0
//! co-simulation FMUs.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

use crate::shell::{ensure_cargo_zigbuild, ensure_venv, output, run, Ctx};

/// The architecture the FMUs carry binaries for.
const TRIPLE: &str = "x86_64-unknown-linux-gnu";
/// What manylinux2014 promises: the binary must not need a newer glibc.
pub const GLIBC_MAX: [u32; 2] = [2, 17];
const PACKAGE: &str = "viscoelastic-spine";
const LIBRARY_FILE: &str = "libviscoelastic_spine.so";

/// The packaged FMUs.
pub struct Fmus {
    pub fmi2: PathBuf,
    pub fmi3: PathBuf,
}

/// The FMI 2.0 description is derived from the FMI 3.0 one by the crate that owns the rules
/// (`fmu-build`), never kept by hand.
fn fmi2_description(fmi3_xml: &str) -> Result<String, String> {
    fmu_build::fmi2_description(fmi3_xml)
        .map_err(|e| format!("deriving the FMI 2.0 description: {e}"))
}

/// One FMU of the workspace: a package whose directory holds a `modelDescription.xml`.
struct Package {
    name: String,
    library: String,
    dir: PathBuf,
}

/// The spine at the top level, then every workspace member under `fmus/` with a model
/// description (a second model is a model file and a model description, built the same way).
fn packages(ctx: &Ctx) -> Result<Vec<Package>, String> {
    let mut packages = vec![Package {
        name: PACKAGE.to_owned(),
        library: LIBRARY_FILE.to_owned(),
        dir: ctx.root.clone(),
    }];
    let metadata = output(&mut ctx.cargo(["metadata", "--no-deps", "--format-version", "1"]))
        .ok_or("`cargo metadata` failed")?;
    let mut dirs: Vec<PathBuf> = std::fs::read_dir(ctx.root.join("fmus"))
        .map(|entries| entries.filter_map(|e| e.ok().map(|e| e.path())).collect())
        .unwrap_or_default();
    dirs.sort();
    for dir in dirs {
        let manifest = dir.join("Cargo.toml");
        if !dir.join("modelDescription.xml").is_file() || !manifest.is_file() {
            continue;
        }
        // Only workspace members: a model still being written is not built yet.
        if !metadata.contains(&format!("\"manifest_path\":\"{}\"", manifest.display())) {
            println!("skipping {}: not a workspace member", dir.display());
            continue;
        }
        let (name, lib) = package_and_lib_names(&read_text(&manifest)?)
            .ok_or_else(|| format!("{} has no package name", manifest.display()))?;
        packages.push(Package {
            name,
            library: format!("lib{lib}.so"),
            dir,
        });
    }
    Ok(packages)
}

/// The `[package]` name and the library name (`[lib] name`, or the package name with `-` as
/// `_`) from a manifest.
fn package_and_lib_names(manifest: &str) -> Option<(String, String)> {
    let mut section = "";
    let (mut package, mut lib) = (None, None);
    for line in manifest.lines().map(str::trim) {
        if line.starts_with('[') {
            section = line;
            continue;
        }
        let Some(value) = line
            .strip_prefix("name")
            .and_then(|rest| rest.trim_start().strip_prefix('='))
        else {
            continue;
        };
        let value = value.trim().trim_matches('"');
        match section {
            "[package]" => package = Some(value.to_owned()),
            "[lib]" => lib = Some(value.to_owned()),
            _ => {}
        }
    }
    let package = package?;
    let lib = lib.unwrap_or_else(|| package.replace('-', "_"));
    Some((package, lib))
}

pub fn build(ctx: &Ctx) -> Result<Fmus, String> {
    let python = ensure_venv(ctx)?;
    ensure_cargo_zigbuild(ctx)?;
    let packages = packages(ctx)?;
    let zig_target = format!("{TRIPLE}.{}.{}", GLIBC_MAX[0], GLIBC_MAX[1]);
    let mut cmd = ctx.cargo(["zigbuild", "--release", "--target", &zig_target, "--lib"]);
    for package in &packages {
        cmd.args(["-p", &package.name]);
    }
    // cargo-zigbuild finds zig as `python -m ziglang`; point it at the venv that has ziglang.
    run(cmd.env("CARGO_ZIGBUILD_PYTHON_PATH", &python))?;
    let mut spine = None;
    for package in &packages {
        let fmus = package_fmus(ctx, package)?;
        if package.name == PACKAGE {
            spine = Some(fmus);
        }
    }
    spine.ok_or_else(|| format!("{PACKAGE} was not packaged"))
}

fn package_fmus(ctx: &Ctx, package: &Package) -> Result<Fmus, String> {
    let library = ctx
        .target
        .join(TRIPLE)
        .join("release")
        .join(&package.library);
    let glibc = max_glibc_version(&library)?;
    if glibc.as_slice() > GLIBC_MAX.as_slice() {
        return Err(format!(
            "{} needs GLIBC_{}, newer than GLIBC_{}.{}",
            library.display(),
            join_version(&glibc),
            GLIBC_MAX[0],
            GLIBC_MAX[1]
        ));
    }
    println!(
        "{} needs at most GLIBC_{}",
        library.display(),
        join_version(&glibc)
    );

    let fmi3_xml = read_text(&package.dir.join("modelDescription.xml"))?;
    let fmi2_xml = fmi2_description(&fmi3_xml)?;
    let id = model_identifier(&fmi3_xml)?;
    let id2 = model_identifier(&fmi2_xml)?;
    if id != id2 {
        return Err(format!(
            "the FMI 2.0 description names modelIdentifier {id2:?}, the FMI 3.0 one {id:?}"
        ));
    }
    let binary =
        std::fs::read(&library).map_err(|e| format!("cannot read {}: {e}", library.display()))?;
    // The spine's documentation lives in fmu-doc/; another FMU may have its own there.
    let index_path = package.dir.join("fmu-doc").join("index.html");
    let index = if index_path.is_file() {
        Some(read_text(&index_path)?)
    } else {
        None
    };
    let license = read_text(&ctx.root.join("LICENSE"))?;
    let so = format!("{id}.so");

    let fmu_dir = ctx.target.join("fmu");
    let fmi2 = fmu_dir.join("2.0").join(format!("{id}.fmu"));
    let mut entries = vec![
        Entry::text("modelDescription.xml", &fmi2_xml),
        Entry::binary(&format!("binaries/linux64/{so}"), &binary),
    ];
    if let Some(index) = &index {
        entries.push(Entry::text("documentation/index.html", index));
    }
    entries.push(Entry::text("documentation/LICENSE.txt", &license));
    write_zip(&fmi2, &entries)?;
    // FMI 3.0 names the license folder and the platform tuple of the binaries folder.
    let fmi3 = fmu_dir.join("3.0").join(format!("{id}.fmu"));
    let mut entries = vec![
        Entry::text("modelDescription.xml", &fmi3_xml),
        Entry::binary(&format!("binaries/x86_64-linux/{so}"), &binary),
    ];
    if let Some(index) = &index {
        entries.push(Entry::text("documentation/index.html", index));
    }
    entries.push(Entry::text("documentation/licenses/license.txt", &license));
    write_zip(&fmi3, &entries)?;
    for path in [&fmi2, &fmi3] {
        let size = std::fs::metadata(path).map(|m| m.len()).unwrap_or(0);
        println!("wrote {} ({size} bytes)", path.display());
    }
    Ok(Fmus { fmi2, fmi3 })
}

fn read_text(path: &Path) -> Result<String, String> {
    std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))
}

fn join_version(version: &[u32]) -> String {
    version
        .iter()
        .map(u32::to_string)
        .collect::<Vec<_>>()
        .join(".")
}

/// The newest `GLIBC_x.y` symbol version that `objdump -T` lists for the library.
pub fn max_glibc_version(library: &Path) -> Result<Vec<u32>, String> {
    let table = output(Command::new("objdump").arg("-T").arg(library))
        .ok_or_else(|| format!("`objdump -T {}` failed", library.display()))?;
    glibc_versions(&table)?
        .into_iter()
        .max()
        .ok_or_else(|| format!("{} references no GLIBC symbol", library.display()))
}

/// Every glibc symbol version in an `objdump -T` listing; a non-numeric one (GLIBC_PRIVATE) is an
/// error, since no other glibc promises it.
pub fn glibc_versions(objdump_table: &str) -> Result<Vec<Vec<u32>>, String> {
    let mut versions = Vec::new();
    for (at, key) in objdump_table.match_indices("GLIBC_") {
        let rest = &objdump_table[at + key.len()..];
        let tag: String = rest
            .chars()
            .take_while(|c| c.is_ascii_alphanumeric() || *c == '.' || *c == '_')
            .collect();
        let parsed: Result<Vec<u32>, _> = tag.split('.').map(str::parse::<u32>).collect();
        match parsed {
            Ok(version) if !version.is_empty() => versions.push(version),
            _ => return Err(format!("unexpected glibc symbol version GLIBC_{tag}")),
        }
    }
    Ok(versions)
}

/// The co-simulation `modelIdentifier`, which names the binary inside the FMU.
pub fn model_identifier(xml: &str) -> Result<String, String> {
    let start = xml
        .find("<CoSimulation")
        .ok_or("the model description has no <CoSimulation> element")?;
    let element = &xml[start..];
    let element = &element[..element.find('>').unwrap_or(element.len())];
    let key = "modelIdentifier=\"";
    let value_start = element
        .find(key)
        .ok_or("<CoSimulation> has no modelIdentifier")?
        + key.len();
    let value = &element[value_start..];
    let value = &value[..value.find('"').unwrap_or(0)];
    if value.is_empty() || !value.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
        return Err(format!(
            "modelIdentifier {value:?} is not a valid C identifier"
        ));
    }
    Ok(value.to_owned())
}

struct Entry<'a> {
    name: String,
    bytes: &'a [u8],
    mode: u32,
}

impl<'a> Entry<'a> {
    fn text(name: &str, text: &'a str) -> Entry<'a> {
        Entry {
            name: name.to_owned(),
            bytes: text.as_bytes(),
            mode: 0o644,
        }
    }

    fn binary(name: &str, bytes: &'a [u8]) -> Entry<'a> {
        Entry {
            name: name.to_owned(),
            bytes,
            mode: 0o755,
        }
    }
}

/// Writes the archive next to its destination and renames it into place, so that a reader never
/// sees half an FMU. Entry names are zip paths (forward slashes) with their folders listed first,
/// and every time stamp is fixed, so the same inputs give the same bytes.
fn write_zip(path: &Path, entries: &[Entry]) -> Result<(), String> {
    let dir = path
        .parent()
        .ok_or_else(|| format!("{} has no parent directory", path.display()))?;
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let partial = path.with_extension("fmu.partial");
    let zip_error = |e: zip::result::ZipError| format!("writing {}: {e}", partial.display());
    let file = std::fs::File::create(&partial)
        .map_err(|e| format!("cannot create {}: {e}", partial.display()))?;
    let stamp = zip::DateTime::from_date_and_time(2026, 1, 1, 0, 0, 0)
        .map_err(|e| format!("zip time stamp: {e}"))?;
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .last_modified_time(stamp);
    let mut zip = zip::ZipWriter::new(file);
    let mut folders: Vec<String> = Vec::new();
    for entry in entries {
        let mut folder = String::new();
        for part in entry
            .name
            .split('/')
            .rev()
            .skip(1)
            .collect::<Vec<_>>()
            .into_iter()
            .rev()
        {
            folder.push_str(part);
            folder.push('/');
            if !folders.contains(&folder) {
                zip.add_directory(folder.as_str(), options.unix_permissions(0o755))
                    .map_err(zip_error)?;
                folders.push(folder.clone());
            }
        }
        zip.start_file(entry.name.as_str(), options.unix_permissions(entry.mode))
            .map_err(zip_error)?;
        zip.write_all(entry.bytes)
            .map_err(|e| format!("writing {}: {e}", partial.display()))?;
    }
    zip.finish().map_err(zip_error)?;
    std::fs::rename(&partial, path)
        .map_err(|e| format!("cannot move {} into place: {e}", partial.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn glibc_versions_are_read_from_objdump_lines() {
        let table = "\
0000000000000000      DF *UND*  0000000000000000 (GLIBC_2.2.5) memcpy
0000000000000000      DF *UND*  0000000000000000 (GLIBC_2.14) memmove
0000000000000000  w   DF *UND*  0000000000000000  GLIBC_2.17  clock_gettime
";
        let versions = glibc_versions(table).unwrap();
        assert_eq!(versions, vec![vec![2, 2, 5], vec![2, 14], vec![2, 17]]);
        assert_eq!(versions.iter().max().unwrap(), &vec![2, 17]);
        // 2.34 must compare above 2.17 (not as text, where "2.3" < "2.17" fails the other way).
        let newer = glibc_versions("(GLIBC_2.34) pthread_create").unwrap();
        assert!(newer[0].as_slice() > GLIBC_MAX.as_slice());
    }

    #[test]
    fn private_glibc_symbols_are_refused() {
        assert!(glibc_versions("(GLIBC_PRIVATE) _dl_x").is_err());
    }

    #[test]
    fn package_and_library_names_come_from_the_manifest() {
        let manifest = "[package]\nname = \"noop-fmu\"\nversion.workspace = true\n\n[lib]\nname = \"noop_fmu\"\ncrate-type = [\"cdylib\"]\n";
        assert_eq!(
            package_and_lib_names(manifest),
            Some(("noop-fmu".to_owned(), "noop_fmu".to_owned()))
        );
        assert_eq!(
            package_and_lib_names("[package]\nname = \"seat-fmu\"\n"),
            Some(("seat-fmu".to_owned(), "seat_fmu".to_owned()))
        );
        assert_eq!(package_and_lib_names("[workspace]\n"), None);
        assert_eq!(
            package_and_lib_names("[package]\nnamespace = 1\nname = \"a-b\"\n"),
            Some(("a-b".to_owned(), "a_b".to_owned()))
        );
    }

    #[test]
    fn model_identifier_comes_from_the_co_simulation_element() {
        let xml = r#"<fmiModelDescription modelName="X" instantiationToken="{1}">
  <CoSimulation
    modelIdentifier="ViscoelasticSpine" canHandleVariableCommunicationStepSize="true"/>
</fmiModelDescription>"#;
        assert_eq!(model_identifier(xml).unwrap(), "ViscoelasticSpine");
        assert!(model_identifier("<fmiModelDescription/>").is_err());
        assert!(model_identifier(r#"<CoSimulation modelIdentifier="a b"/>"#).is_err());
    }
}
