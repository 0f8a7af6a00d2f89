//! Running tools and installing what a fresh machine lacks.
//!
//! Every child process gets no standard input: CI runs without one, and a tool that waits for an
//! answer must fail rather than hang.

use std::ffi::{OsStr, OsString};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Where the repository and its build products are.
pub struct Ctx {
    pub root: PathBuf,
    pub target: PathBuf,
    pub cargo: OsString,
}

impl Ctx {
    pub fn from_env() -> Result<Ctx, String> {
        let manifest_dir = Path::new(env!("CARGO_MANIFEST_DIR"));
        let root = manifest_dir
            .parent()
            .ok_or_else(|| format!("{} has no parent directory", manifest_dir.display()))?
            .to_path_buf();
        let target = match std::env::var_os("CARGO_TARGET_DIR") {
            Some(dir) if Path::new(&dir).is_absolute() => PathBuf::from(dir),
            Some(dir) => root.join(dir),
            None => root.join("target"),
        };
        let cargo = std::env::var_os("CARGO").unwrap_or_else(|| OsString::from("cargo"));
        Ok(Ctx {
            root,
            target,
            cargo,
        })
    }

    /// A `cargo` command run from the repository root.
    pub fn cargo<I, S>(&self, args: I) -> Command
    where
        I: IntoIterator<Item = S>,
        S: AsRef<OsStr>,
    {
        let mut cmd = Command::new(&self.cargo);
        cmd.args(args).current_dir(&self.root);
        cmd
    }

    pub fn venv_dir(&self) -> PathBuf {
        self.root.join(".venv")
    }

    pub fn venv_python(&self) -> PathBuf {
        self.venv_dir().join("bin").join("python")
    }

    /// PATH with the virtual environment first, so that tools started by tests find its Python.
    pub fn path_with_venv(&self) -> OsString {
        let mut dirs = vec![self.venv_dir().join("bin")];
        if let Some(path) = std::env::var_os("PATH") {
            dirs.extend(std::env::split_paths(&path));
        }
        std::env::join_paths(dirs).unwrap_or_else(|_| std::env::var_os("PATH").unwrap_or_default())
    }
}

pub fn section(title: &str) {
    println!();
    println!("==== {title} ====");
}

fn describe(cmd: &Command) -> String {
    let mut text = cmd.get_program().to_string_lossy().into_owned();
    for arg in cmd.get_args() {
        text.push(' ');
        text.push_str(&arg.to_string_lossy());
    }
    text
}

/// Runs a command with inherited output; a non-zero exit is an error naming the command.
pub fn run(cmd: &mut Command) -> Result<(), String> {
    let text = describe(cmd);
    println!("$ {text}");
    let status = cmd
        .stdin(Stdio::null())
        .status()
        .map_err(|e| format!("cannot start `{text}`: {e}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("`{text}` failed ({status})"))
    }
}

/// Runs a command quietly and returns its standard output, or None if it cannot start or fails.
pub fn output(cmd: &mut Command) -> Option<String> {
    let out = cmd
        .stdin(Stdio::null())
        .stderr(Stdio::null())
        .output()
        .ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).into_owned())
}

fn is_root() -> bool {
    output(Command::new("id").arg("-u")).is_some_and(|uid| uid.trim() == "0")
}

fn deb_installed(package: &str) -> bool {
    output(Command::new("dpkg-query").args(["-W", "--showformat=${Status}", package]))
        .is_some_and(|status| status.contains("install ok installed"))
}

/// Installs the Debian packages that are missing; only root can, anyone else is told what to do.
pub fn ensure_debian_packages(packages: &[&str]) -> Result<(), String> {
    let missing: Vec<&str> = packages
        .iter()
        .copied()
        .filter(|p| !deb_installed(p))
        .collect();
    if missing.is_empty() {
        println!("Debian packages present: {}", packages.join(" "));
        return Ok(());
    }
    if !is_root() {
        return Err(format!(
            "missing Debian packages: {0}; install them with `sudo apt-get install -y {0}`",
            missing.join(" ")
        ));
    }
    run(Command::new("apt-get")
        .args(["-q", "update"])
        .env("DEBIAN_FRONTEND", "noninteractive"))?;
    run(Command::new("apt-get")
        .args(["-q", "install", "-y", "--no-install-recommends"])
        .args(&missing)
        .env("DEBIAN_FRONTEND", "noninteractive"))
}

fn base_python() -> OsString {
    if let Some(python) = std::env::var_os("PYTHON") {
        return python;
    }
    // The pins in requirements.txt were checked on Python 3.11, so prefer it when there is a choice.
    for candidate in ["python3.11", "python3"] {
        if output(Command::new(candidate).arg("--version")).is_some() {
            return OsString::from(candidate);
        }
    }
    OsString::from("python3")
}

/// Creates `.venv` from `requirements.txt` when it is missing or was made from other pins, and
/// returns its Python.
pub fn ensure_venv(ctx: &Ctx) -> Result<PathBuf, String> {
    let requirements_path = ctx.root.join("requirements.txt");
    let requirements = std::fs::read_to_string(&requirements_path)
        .map_err(|e| format!("cannot read {}: {e}", requirements_path.display()))?;
    let python = ctx.venv_python();
    if !python.exists() {
        run(Command::new(base_python())
            .args(["-m", "venv"])
            .arg(ctx.venv_dir())
            .current_dir(&ctx.root))?;
    }
    // The stamp is the requirements text itself: any edit of a pin reinstalls.
    let stamp = ctx.venv_dir().join("requirements.installed");
    if std::fs::read_to_string(&stamp).ok().as_deref() == Some(requirements.as_str()) {
        println!(
            "Python environment up to date: {}",
            ctx.venv_dir().display()
        );
        return Ok(python);
    }
    run(Command::new(&python)
        .args([
            "-m",
            "pip",
            "install",
            "--disable-pip-version-check",
            "--no-input",
            "--progress-bar",
            "off",
            "-r",
        ])
        .arg(&requirements_path)
        .current_dir(&ctx.root))?;
    std::fs::write(&stamp, requirements)
        .map_err(|e| format!("cannot write {}: {e}", stamp.display()))?;
    Ok(python)
}

/// The cargo-zigbuild version the glibc 2.17 build was checked with.
const CARGO_ZIGBUILD_VERSION: &str = "0.24.1";

pub fn ensure_cargo_zigbuild(ctx: &Ctx) -> Result<(), String> {
    // `cargo zigbuild` has no --version; --help fails only when the subcommand is missing.
    if output(&mut ctx.cargo(["zigbuild", "--help"])).is_some() {
        println!("cargo-zigbuild present");
        return Ok(());
    }
    run(&mut ctx.cargo([
        "install",
        "cargo-zigbuild",
        "--locked",
        "--version",
        CARGO_ZIGBUILD_VERSION,
    ]))
}

/// The cargo-fuzz version the deserializer fuzz target was run with.
const CARGO_FUZZ_VERSION: &str = "0.13.2";

pub fn ensure_cargo_fuzz(ctx: &Ctx) -> Result<(), String> {
    if output(&mut ctx.cargo(["fuzz", "--version"])).is_some() {
        println!("cargo-fuzz present");
        return Ok(());
    }
    run(&mut ctx.cargo([
        "install",
        "cargo-fuzz",
        "--locked",
        "--version",
        CARGO_FUZZ_VERSION,
    ]))
}

/// Wall-clock durations of the named steps of a task, printed at its end.
#[derive(Default)]
pub struct Timings {
    steps: Vec<(String, Duration)>,
}

impl Timings {
    /// Prints a header, runs the step and records how long it took.
    pub fn step<T>(
        &mut self,
        title: &str,
        f: impl FnOnce() -> Result<T, String>,
    ) -> Result<T, String> {
        section(title);
        let start = Instant::now();
        let result = f();
        self.steps.push((title.to_owned(), start.elapsed()));
        result.map_err(|e| format!("step `{title}`: {e}"))
    }

    pub fn print(&self) {
        section("timings");
        let mut total = Duration::ZERO;
        for (title, duration) in &self.steps {
            println!("{:>8.1} s  {title}", duration.as_secs_f64());
            total += *duration;
        }
        println!("{:>8.1} s  total", total.as_secs_f64());
    }
}
