"""The FMUs the benchmarks drive: the spine (from `cargo xtask fmu`), the no-op FMU (fmus/noop,
packaged here until the xtask packages every FMU of the workspace) and the PythonFMU peer."""

import json
import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
TARGET = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
if not TARGET.is_absolute():
    TARGET = ROOT / TARGET
BENCH_FMU = TARGET / "bench" / "fmu"
TRIPLE = "x86_64-unknown-linux-gnu"
# The binary the xtask packages is built for glibc 2.17 by cargo-zigbuild; the no-op FMU is built
# the same way when cargo-zigbuild is there, so that both come from the same compiler and profile.
ZIG_TARGET = f"{TRIPLE}.2.17"
PLATFORM = {"2.0": "linux64", "3.0": "x86_64-linux"}


def spine(version):
    """Path of the packaged spine FMU (`cargo xtask fmu` writes it)."""
    env = {"2.0": "VISCOELASTIC_SPINE_FMU2", "3.0": "VISCOELASTIC_SPINE_FMU3"}[version]
    path = Path(os.environ.get(env, TARGET / "fmu" / version / "ViscoelasticSpine.fmu"))
    if not path.is_file():
        raise FileNotFoundError(f"{path} does not exist: run `cargo xtask fmu` first")
    return path


def _cargo(args, **kw):
    return subprocess.run(["cargo", *args], cwd=ROOT, check=True, **kw)


def _newest_out_dir(profile_dir, package):
    outs = sorted((profile_dir / "build").glob(f"{package}-*/out/fmi3/modelDescription.xml"),
                  key=lambda p: p.stat().st_mtime)
    if not outs:
        raise FileNotFoundError(f"no generated description of {package} under {profile_dir}")
    return outs[-1].parent.parent


def noop(python=sys.executable):
    """Builds fmus/noop in release mode and packages target/bench/fmu/<2.0|3.0>/NoopFmu.fmu.
    Returns {version: path}. If the xtask already packaged it (target/fmu/<v>/NoopFmu.fmu),
    that one is used."""
    done = {v: TARGET / "fmu" / v / "NoopFmu.fmu" for v in PLATFORM}
    if all(p.is_file() for p in done.values()) and not os.environ.get("BENCH_REPACKAGE_NOOP"):
        return done
    zig = shutil.which("cargo-zigbuild") is not None
    if zig:
        env = dict(os.environ, CARGO_ZIGBUILD_PYTHON_PATH=python)
        _cargo(["zigbuild", "--release", "--target", ZIG_TARGET, "-p", "noop-fmu", "--lib"],
               env=env)
        profile = TARGET / TRIPLE / "release"
    else:
        _cargo(["build", "--release", "-p", "noop-fmu", "--lib"])
        profile = TARGET / "release"
    binary = (profile / "libnoop_fmu.so").read_bytes()
    out = _newest_out_dir(profile, "noop-fmu")
    paths = {}
    for version, platform in PLATFORM.items():
        folder = "fmi3" if version == "3.0" else "fmi2"
        xml = (out / folder / "modelDescription.xml").read_text()
        path = BENCH_FMU / version / "NoopFmu.fmu"
        path.parent.mkdir(parents=True, exist_ok=True)
        partial = path.with_suffix(".partial")
        with zipfile.ZipFile(partial, "w", zipfile.ZIP_DEFLATED) as z:
            z.writestr("modelDescription.xml", xml)
            info = zipfile.ZipInfo(f"binaries/{platform}/NoopFmu.so", (2026, 1, 1, 0, 0, 0))
            info.external_attr = 0o755 << 16
            info.compress_type = zipfile.ZIP_DEFLATED
            z.writestr(info, binary)
        partial.replace(path)
        paths[version] = path
    return paths


def pythonfmu_spine():
    """Builds target/bench/fmu/2.0/NumpySpine.fmu with PythonFMU (FMI 2.0 only)."""
    peers = ROOT / "bench" / "peers"
    dest = BENCH_FMU / "2.0"
    dest.mkdir(parents=True, exist_ok=True)
    subprocess.run([sys.executable, "-m", "pythonfmu", "build", "-f",
                    str(peers / "numpy_spine_fmu.py"), str(peers / "moc_numpy.py"),
                    "-d", str(dest)], check=True, cwd=peers, stdout=subprocess.DEVNULL)
    path = dest / "NumpySpine.fmu"
    if not path.is_file():
        raise FileNotFoundError(f"pythonfmu did not write {path}")
    return path


def libpython():
    """The shared libpython of this interpreter: a compiled host loads it before a PythonFMU,
    whose binary expects the interpreter's symbols to be there already."""
    import sysconfig
    name = sysconfig.get_config_var("INSTSONAME") or sysconfig.get_config_var("LDLIBRARY")
    for d in (sysconfig.get_config_var("LIBDIR"), sysconfig.get_config_var("LIBPL")):
        if d and (Path(d) / name).is_file():
            return Path(d) / name
    raise FileNotFoundError(f"no shared {name}: this Python has no libpython to embed")


if __name__ == "__main__":
    print(json.dumps({"noop": {k: str(v) for k, v in noop().items()},
                      "numpy": str(pythonfmu_spine()), "libpython": str(libpython())}))
