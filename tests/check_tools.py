"""Shared by the tests/check_*.py scripts: run (name, measured, reference,
tolerance) checks, print each, and exit non-zero if any fails."""
import os
import sys


def run_checks(checks):
    failed = 0
    for name, measured, reference, tolerance in checks:
        ok = abs(measured - reference) <= tolerance
        failed += not ok
        print(f"{'PASS' if ok else 'FAIL'} {name}: measured {measured:.6g}, "
              f"reference {reference}, tolerance {tolerance}")
    sys.exit(1 if failed else 0)


def named_check(doc, functions):
    """The executable and the check function of a `SCRIPT RICOCHET CHECK`
    command line, CHECK the name of one of `functions`; exits with `doc`
    on a wrong command line, or naming the checks on an unknown one."""
    if len(sys.argv) != 3:
        sys.exit(doc)
    exe, which = sys.argv[1:]
    checks = {f.__name__: f for f in functions}
    if which not in checks:
        sys.exit(f"FAIL: unknown check {which}; one of {', '.join(checks)}")
    return exe, checks[which]


def recorder(results, digits=10):
    """A check(name, measured, reference, tolerance) that prints the
    comparison with `digits` significant digits and records in `results`
    whether |measured - reference| <= tolerance (a NaN fails)."""
    def check(name, measured, reference, tolerance):
        ok = abs(measured - reference) <= tolerance
        results.append(ok)
        print(f"{'PASS' if ok else 'FAIL'} {name}: measured "
              f"{measured:.{digits}g}, reference {reference:.{digits}g}, "
              f"tolerance {tolerance:.3g}")
    return check


def finish(results):
    """Exits 0 when every recorded result passed; fails when none ran."""
    if not results:
        sys.exit("FAIL: no check ran")
    sys.exit(0 if all(results) else 1)


def write_study(template, study, entries):
    """Copies the parameter file `template` to `study` with the entries
    changed. A key NAME replaces the value of every `set NAME = ...` line
    (in any subsection); a key 'Section/Subsection/NAME' replaces that
    entry of that subsection, or inserts it there (creating the
    subsections) when the file does not set it. A plain NAME that the file
    does not set is an error: a silently dropped entry would run, and test,
    a different study. None values are ignored."""
    entries = {k: v for k, v in entries.items() if v is not None}
    lines = open(template).read().splitlines()
    used = set()
    for i, path, name, _ in set_lines(lines):
        for key in (name, "/".join(path + [name])):
            if key in entries:
                line = lines[i]
                indent = line[:len(line) - len(line.lstrip())]
                lines[i] = f"{indent}set {name} = {entries[key]}"
                used.add(key)
    for key in [k for k in entries if k not in used]:
        if "/" not in key:
            raise SystemExit(f"FAIL: write_study: {template} sets no entry "
                             f"'{key}'; name its subsection ('Gas/{key}') to "
                             "insert it")
        lines = insert_entry(lines, key.split("/"), entries[key])
    with open(study, "w") as f:
        f.write("\n".join(lines) + "\n")


def set_lines(lines):
    """(index, subsection path, name, value) of every `set NAME = VALUE`
    line of a parameter file's lines (the value without a trailing
    comment)."""
    path = []
    for i, line in enumerate(lines):
        words = line.split()
        if words[:1] == ["subsection"]:
            path.append(line.strip()[len("subsection"):].strip())
        elif words == ["end"]:
            path.pop()
        elif words[:1] == ["set"] and "=" in line:
            text = line.strip()
            name = text[4:text.index("=")].strip()
            value = text[text.index("=") + 1:].split("#")[0].strip()
            yield i, list(path), name, value


def read_entries(path):
    """The entries a parameter file sets: {'Section/NAME': value string}."""
    lines = open(path).read().splitlines()
    return {"/".join(p + [name]): value
            for _, p, name, value in set_lines(lines)}


def insert_entry(lines, path, value):
    """Inserts `set path[-1] = value` at the end of the subsection
    path[:-1], opening the subsections the file does not have."""
    *sections, name = path
    depth, end, stack = 0, len(lines), []
    for i, line in enumerate(lines):
        words = line.split()
        if words[:1] == ["subsection"]:
            stack.append(line.strip()[len("subsection"):].strip())
        elif words == ["end"]:
            # The closing line of the deepest (first) existing prefix.
            if len(stack) > depth and stack == sections[:len(stack)]:
                depth, end = len(stack), i
            stack.pop()
    missing = sections[depth:]
    new = [f"{'  ' * (depth + k)}subsection {s}" for k, s in enumerate(missing)]
    new.append(f"{'  ' * len(sections)}set {name} = {value}")
    new += [f"{'  ' * (depth + k)}end" for k in reversed(range(len(missing)))]
    return lines[:end] + new + lines[end:]


def command(exe, study, ranks):
    """The command line that runs `study` on `ranks` MPI ranks: mpirun for
    more than one, else the executable alone (an MPI singleton; mpirun's
    start-up costs about as much as a small 1D study)."""
    ranks = int(ranks)
    if os.path.exists(exe):  # a relative path runs from anywhere
        exe = os.path.abspath(exe)
    return (["mpirun", "-np", str(ranks)] if ranks > 1 else []) + [exe, study]


def read_numbers(path):
    """The rows of the CSV file `path` as dicts of floats. Fails (SystemExit)
    on a missing file, no rows, or a value that is not a finite number: a
    check must not pass on data it could not read."""
    import csv
    import math
    if not os.path.exists(path):
        raise SystemExit(f"FAIL: {path} does not exist")
    with open(path) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise SystemExit(f"FAIL: {path} has no rows")
    for r in rows:
        for key, value in r.items():
            try:
                r[key] = float(value)
            except (TypeError, ValueError):
                raise SystemExit(f"FAIL: {path}: {key} = {value!r} is not a "
                                 "number")
            if not math.isfinite(r[key]):
                raise SystemExit(f"FAIL: {path}: {key} = {r[key]}")
    return rows


def interpolate(rows, key, time):
    """rows' `key` at `time`, linear between the rows whose 'time' brackets
    it; a time outside the rows fails (SystemExit) instead of
    extrapolating."""
    for a, b in zip(rows, rows[1:]):
        if a["time"] <= time <= b["time"]:
            s = (time - a["time"]) / (b["time"] - a["time"])
            return a[key] + s * (b[key] - a[key])
    raise SystemExit(f"FAIL: no rows bracket t = {time} (rows from "
                     f"{rows[0]['time']} to {rows[-1]['time']})")


def summary_value(summary, name):
    """summary[name] as a float; fails (SystemExit) on a missing key or a
    value that is not a finite number."""
    import math
    if name not in summary:
        raise SystemExit(f"FAIL: summary.json has no '{name}'")
    value = float(summary[name])
    if not math.isfinite(value):
        raise SystemExit(f"FAIL: summary.json: {name} = {value}")
    return value


def run_study(exe, template, ranks, entries, name="study", keep=False):
    """Runs `template` with `entries` changed (write_study) on `ranks` ranks
    in a new scratch folder; returns its summary.json (a dict) and
    timeseries.csv (read_numbers), and with `keep` also the output
    folder. A failed run fails (SystemExit), with its output."""
    import json
    import subprocess
    import tempfile
    d = tempfile.mkdtemp()
    study = os.path.join(d, "study.prm")
    write_study(template, study,
                dict(entries, **{"Output directory": os.path.join(d, "out")}))
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1",
               OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMPI_MCA_rmaps_base_oversubscribe="1")
    r = subprocess.run(command(exe, study, ranks), cwd=d, env=env,
                       capture_output=True, text=True)
    if r.returncode != 0:
        raise SystemExit(f"FAIL: the {name} run failed:\n{r.stdout}\n{r.stderr}")
    out = os.path.join(d, "out")
    result = (json.load(open(os.path.join(out, "summary.json"))),
              read_numbers(os.path.join(out, "timeseries.csv")))
    return result + (out,) if keep else result


def cube_sphere_faces(levels):
    """The faces (4 vertices each, deal.II order) of the unit cube sphere
    refined `levels` times, edge midpoints and face centres put on the
    sphere: the gas hole's surface in 3D."""
    import itertools
    import math

    def unit(v):
        n = math.sqrt(sum(x * x for x in v))
        return tuple(x / n for x in v)

    def mid(*vs):
        return unit([sum(v[k] for v in vs) for k in range(3)])

    faces = []
    for axis, sign in itertools.product(range(3), (-1, 1)):
        o = [a for a in range(3) if a != axis]
        corner = []
        for s, t in ((-1, -1), (1, -1), (-1, 1), (1, 1)):
            v = [0.0] * 3
            v[axis], v[o[0]], v[o[1]] = sign, s, t
            corner.append(unit(v))
        faces.append(corner)
    for _ in range(levels):
        finer = []
        for a, b, cc, d in faces:
            ab, cd, ac, bd, m = (mid(a, b), mid(cc, d), mid(a, cc),
                                 mid(b, d), mid(a, b, cc, d))
            finer += [[a, ab, ac, m], [ab, b, m, bd],
                      [ac, m, cc, cd], [m, bd, cd, d]]
        faces = finer
    return faces


def cube_sphere_volume(levels):
    """The volume inside the bilinear faces of cube_sphere_faces(levels)
    (the gas hole of a unit sphere: less than 4/3 pi), by the divergence
    theorem with 2 x 2 Gauss points a face (exact for bilinear faces)."""
    import itertools
    import math
    g = [0.5 - 0.5 / math.sqrt(3), 0.5 + 0.5 / math.sqrt(3)]
    volume = 0.0
    for a, b, c, d in cube_sphere_faces(levels):
        face = 0.0
        for s, t in itertools.product(g, g):
            x = [(1 - s) * (1 - t) * a[k] + s * (1 - t) * b[k] +
                 (1 - s) * t * c[k] + s * t * d[k] for k in range(3)]
            xs = [(1 - t) * (b[k] - a[k]) + t * (d[k] - c[k]) for k in range(3)]
            xt = [(1 - s) * (c[k] - a[k]) + s * (d[k] - b[k]) for k in range(3)]
            n = (xs[1] * xt[2] - xs[2] * xt[1], xs[2] * xt[0] - xs[0] * xt[2],
                 xs[0] * xt[1] - xs[1] * xt[0])
            face += 0.25 * sum(x[k] * n[k] for k in range(3)) / 3
        volume += abs(face)  # each face outward, whatever its vertex order
    return volume


def reference_study(arguments, drivers):
    """Runs scripts/reference-study with `arguments` (and --no-plots, a new
    output folder) and returns value(driver, column): a float from its
    results.csv for the row of that driver. A failed study, a missing row
    of `drivers`, a missing column or a value that is not finite fails
    (SystemExit)."""
    import csv
    import math
    import subprocess
    import tempfile
    top = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    out = tempfile.mkdtemp()
    r = subprocess.run(["/usr/bin/python3", os.path.join(top, "scripts", "reference-study")] +
                       list(arguments) + ["--no-plots", "--out", out],
                       capture_output=True, text=True)
    if r.returncode != 0:
        raise SystemExit(f"FAIL: the study failed:\n{r.stdout}\n{r.stderr}")
    rows = {row["driver"]: row for row in csv.DictReader(open(os.path.join(out, "results.csv")))}
    for driver in drivers:
        if driver not in rows:
            raise SystemExit(f"FAIL: results.csv has no {driver} row")

    def value(driver, key):
        if key not in rows[driver]:
            raise SystemExit(f"FAIL: results.csv has no column {key}")
        x = float(rows[driver][key])
        if not math.isfinite(x):
            raise SystemExit(f"FAIL: {driver} {key} = {x}")
        return x
    return value


def write_gas_only_study(template, study, entries, dimension=2):
    """The gas of a coupled two-particle scene (parameter_files/
    coupled-collision*.prm) alone: the holes fixed where the particles
    start (centres -+2 mm on x, radius 1 mm, 4 mm blocks), no particles
    and no particle subsections; `entries` as for write_study."""
    import re
    zero = ", 0" * (dimension - 2)
    write_study(template, study, dict({
        "Particles/Number of particles": 0,
        "Gas/Hole centers": f"-2e-3, 0{zero}; 2e-3, 0{zero}",
        "Gas/Hole radius": "1e-3", "Gas/Block size": "4e-3"}, **entries))
    text = open(study).read()
    open(study, "w").write(
        re.sub(r"  subsection Particle \d.*?\n  end\n", "", text, flags=re.S))


def mpi_environment(**extra):
    """os.environ with what mpirun needs as root and on more ranks than
    cores, and `extra`."""
    return dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1",
                OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
                OMPI_MCA_rmaps_base_oversubscribe="1", **extra)


def set_options(arguments, flags=()):
    """The `--set ENTRY=VALUE` options of a command line as a dict, and the
    other options in `flags` (name -> number of values) as a dict of their
    values (a flag without values: True). An unknown option fails."""
    entries, options = {}, {}
    arguments = list(arguments)
    while arguments:
        word = arguments.pop(0)
        if word == "--set":
            key, value = arguments.pop(0).split("=", 1)
            entries[key] = value
        elif word in flags:
            n = flags[word]
            options[word] = True if n == 0 else (
                arguments.pop(0) if n == 1 else [arguments.pop(0)
                                                 for _ in range(n)])
        else:
            raise SystemExit(f"FAIL: unknown argument {word}")
    return entries, options


def boolean_checker(results):
    """A check(name, ok, detail) that prints PASS/FAIL (the detail on a
    failure) and records ok in `results`."""
    def check(name, ok, detail):
        results.append(bool(ok))
        print(f"{'PASS' if ok else 'FAIL'} {name}" + ("" if ok else f": {detail}"))
    return check
