"""Builds the FMI 3.0 Co-Simulation FMUs written in C (tests/fmi3c) into .fmu archives.

Each fixture is tests/fmi3c/<name>/<name>.c plus the shared core (tests/fmi3c/fmi3c_*.c),
compiled with gcc into binaries/x86_64-linux/<modelIdentifier>.so and zipped with its
modelDescription.xml next to it.

    python tests/interop/fmi3c.py OUTDIR [NAME ...]

writes OUTDIR/feedthrough3.fmu, OUTDIR/oscillator3.fmu and OUTDIR/clocked3.fmu (or the
NAMEs given) and prints their paths.
"""
import argparse
import pathlib
import re
import subprocess
import sys
import tempfile
import zipfile

SOURCES = pathlib.Path(__file__).resolve().parents[1] / "fmi3c"
CORE = ["fmi3c_instance.c", "fmi3c_values.c", "fmi3c_refused.c"]
FIXTURES = ["feedthrough3", "oscillator3", "clocked3"]
CFLAGS = ["-shared", "-fPIC", "-O2", "-Wall", "-Werror", "-std=c99", "-fvisibility=hidden"]


class BuildError(RuntimeError):
    """A fixture that did not compile or whose description is unusable (the message says which)."""


def model_identifier(description: pathlib.Path) -> str:
    """The CoSimulation modelIdentifier of a modelDescription.xml."""
    found = re.search(r'<CoSimulation[^>]*\smodelIdentifier="([^"]+)"', description.read_text())
    if found is None:
        raise BuildError(f"{description}: no <CoSimulation modelIdentifier=...>")
    return found.group(1)


def build_fmu(name: str, out_dir) -> pathlib.Path:
    """Compiles fixture `name` and writes out_dir/<name>.fmu; returns its path.

    Raises BuildError with gcc's diagnostics when the compilation fails."""
    folder = SOURCES / name
    description = folder / "modelDescription.xml"
    if not description.exists():
        raise BuildError(f"{description} is missing: no C fixture named {name!r}")
    identifier = model_identifier(description)
    out_dir = pathlib.Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        library = pathlib.Path(tmp) / f"{identifier}.so"
        sources = [str(folder / f"{name}.c")] + [str(SOURCES / c) for c in CORE]
        cmd = ["gcc", *CFLAGS, "-o", str(library), *sources, "-lm"]
        done = subprocess.run(cmd, capture_output=True, text=True)
        if done.returncode != 0:
            raise BuildError(f"building {name} failed: {' '.join(cmd)}\n{done.stderr}")
        fmu = out_dir / f"{name}.fmu"
        with zipfile.ZipFile(fmu, "w", zipfile.ZIP_DEFLATED) as archive:
            archive.write(description, "modelDescription.xml")
            archive.write(library, f"binaries/x86_64-linux/{identifier}.so")
    return fmu


def build_all(out_dir) -> dict:
    """Builds every fixture into out_dir; returns {name: path of the .fmu}."""
    return {name: build_fmu(name, out_dir) for name in FIXTURES}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description="Build the C FMI 3.0 test FMUs of tests/fmi3c.")
    parser.add_argument("out_dir", help="folder for the .fmu archives (created if missing)")
    parser.add_argument("names", nargs="*", default=FIXTURES, help=f"fixtures to build (default: {' '.join(FIXTURES)})")
    args = parser.parse_args(argv)
    try:
        for name in args.names:
            print(build_fmu(name, args.out_dir))
    except BuildError as e:
        print(e, file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
