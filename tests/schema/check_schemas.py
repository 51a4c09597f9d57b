#!/usr/bin/env python3
"""Checks graspless files against the JSON Schemas in docs/schema/.

Usage: check_schemas.py SOURCE_DIR GRASPLESS_BINARY WORK_DIR

1. Every shipped scene and regression suite validates against its schema.
2. A plan, a trace, a validation and an exported command trajectory produced by GRASPLESS_BINARY (also a failed plan, a plan
   with --physics-check, and the trace and failed validation of an --unchecked replay) validate.
3. Files the parsers refuse (an unknown scene key, a plan of the wrong format, a finger mode
   "sideways", ...) are refused by the schemas too, and by the binary (exit 2).

Exits 0 when everything holds, 1 on any failure (each named with its file and the schema error),
2 on bad usage. Needs python3-jsonschema (tools/install-deps installs it).
"""

import copy
import json
import math
import subprocess
import sys
from pathlib import Path

SCHEMAS = ("scene", "plan", "trace", "validation", "suite", "commands")
BASELINE_FORMAT = "graspless-regress-baseline"
MAX_ERRORS_SHOWN = 5
COMMAND_TIMEOUT_S = 600


class Failure(Exception):
    """A check that did not hold; the message names the file and what was wrong."""


def read_json(path):
    """Reads JSON as strictly as graspless does: no duplicate keys, no NaN, no 1e999."""

    def no_duplicates(pairs):
        seen = {}
        for key, value in pairs:
            if key in seen:
                raise Failure(f"{path}: key '{key}' appears twice in one object")
            seen[key] = value
        return seen

    def no_constant(name):
        raise Failure(f"{path}: {name} is not a JSON number")

    def finite(text):
        value = float(text)
        if not math.isfinite(value):
            raise Failure(f"{path}: {text} is beyond the range of a double")
        return value

    try:
        text = Path(path).read_text(encoding="utf-8")
    except OSError as error:
        raise Failure(f"{path}: cannot read the file ({error.strerror})") from error
    try:
        return json.loads(text, object_pairs_hook=no_duplicates, parse_constant=no_constant,
                          parse_float=finite)
    except json.JSONDecodeError as error:
        raise Failure(f"{path}: not valid JSON ({error})") from error


def write_json(path, document):
    Path(path).write_text(json.dumps(document, indent=1) + "\n", encoding="utf-8")


def describe(error):
    """One line per schema error: where, and what was expected (long values shortened)."""
    if error.schema is False:
        message = "key not allowed here"
    elif error.validator == "not":
        message = f"must not match {json.dumps(error.validator_value)}"
    else:
        message = error.message
    if len(message) > 240:
        message = message[:240] + "..."
    return f"at {json_path(error)}: {message}"


def json_path(error):
    text = "$"
    for part in error.absolute_path:
        text += f"[{part}]" if isinstance(part, int) else f".{part}"
    return text


class Schemas:
    """The schemas of docs/schema/, each checked against its metaschema, with $refs between them."""

    def __init__(self, jsonschema, folder):
        self.jsonschema = jsonschema
        self.documents = {}
        for name in SCHEMAS:
            path = folder / f"{name}.schema.json"
            if not path.is_file():
                raise Failure(f"{path}: missing")
            document = read_json(path)
            cls = jsonschema.validators.validator_for(document)
            try:
                cls.check_schema(document)
            except jsonschema.exceptions.SchemaError as error:
                raise Failure(f"{path}: not a valid JSON Schema: {error.message}") from error
            self.documents[name] = (path, document, cls)
        self.validators = {name: self._validator(name) for name in SCHEMAS}

    def _validator(self, name):
        _, document, cls = self.documents[name]
        # A "$ref": "scene.schema.json" resolves to the file name (the schemas have no $id).
        try:
            from referencing import Registry, Resource  # jsonschema >= 4.18
        except ImportError:
            store = {f"{n}.schema.json": doc for n, (_, doc, _) in self.documents.items()}
            resolver = self.jsonschema.RefResolver(base_uri="", referrer=document, store=store)
            return cls(document, resolver=resolver)
        registry = Registry().with_resources(
            (f"{n}.schema.json", Resource.from_contents(doc))
            for n, (_, doc, _) in self.documents.items())
        return cls(document, registry=registry)

    def errors(self, name, document):
        errors = sorted(self.validators[name].iter_errors(document),
                        key=lambda e: [str(p) for p in e.absolute_path])
        return [describe(e) for e in errors]

    def require_valid(self, name, document, source):
        errors = self.errors(name, document)
        if errors:
            shown = "\n  ".join(errors[:MAX_ERRORS_SHOWN])
            more = len(errors) - MAX_ERRORS_SHOWN
            tail = f"\n  ... and {more} more" if more > 0 else ""
            schema = self.documents[name][0]
            raise Failure(f"{source}: does not match {schema}:\n  {shown}{tail}")

    def require_invalid(self, name, document, source):
        if not self.errors(name, document):
            schema = self.documents[name][0]
            raise Failure(f"{source}: accepted by {schema}, but graspless refuses it")


class Checker:
    def __init__(self, schemas, source, binary, work):
        self.schemas = schemas
        self.source = source
        self.binary = binary
        self.work = work
        self.failures = []
        self.passed = 0

    def fail(self, label, failure):
        self.failures.append(str(failure))
        print(f"FAIL {label}\n  {failure}", file=sys.stderr, flush=True)

    def check(self, label, function, *args):
        try:
            function(*args)
        except Failure as failure:
            self.fail(label, failure)
        else:
            self.passed += 1
            print(f"ok   {label}", flush=True)

    def validate_file(self, name, path):
        self.schemas.require_valid(name, read_json(path), path)

    def run(self, arguments, expected_codes, output=None):
        """Runs the binary; the exit code must be one of expected_codes (and output written)."""
        command = [str(self.binary)] + [str(a) for a in arguments]
        if output is not None:
            Path(output).unlink(missing_ok=True)
        try:
            result = subprocess.run(command, capture_output=True, text=True,
                                    timeout=COMMAND_TIMEOUT_S, check=False)
        except OSError as error:
            raise Failure(f"{self.binary}: cannot run it ({error.strerror})") from error
        except subprocess.TimeoutExpired as error:
            raise Failure(f"`{' '.join(command)}` ran longer than {COMMAND_TIMEOUT_S} s") from error
        if result.returncode not in expected_codes:
            raise Failure(f"`{' '.join(command)}` exited {result.returncode}, expected "
                          f"{' or '.join(map(str, expected_codes))}:\n{result.stderr.strip()}")
        if output is not None and not Path(output).is_file():
            raise Failure(f"`{' '.join(command)}` did not write {output}")
        return result


def shipped_files(source, pattern):
    files = sorted(source.glob(pattern))
    if not files:
        raise Failure(f"{source / pattern}: no files (is {source} the source folder?)")
    return files


def check_shipped(checker):
    source = checker.source
    scenes = set()
    for pattern in ("assets/scenes/*.json", "assets/regression/scenes/*.json",
                    "assets/regression/holdout/*.json"):
        scenes.update(shipped_files(source, pattern))
    suites = []
    for path in shipped_files(source, "assets/regression/*.json"):
        document = read_json(path)
        # Baselines sit next to the suites; they are not suites (and have no schema here).
        if isinstance(document, dict) and document.get("format") == BASELINE_FORMAT:
            print(f"skip {path.relative_to(source)} (a baseline, not a suite)")
            continue
        suites.append(path)
        # Scenes named by a case count as shipped, wherever they are.
        for case in document.get("cases", []) if isinstance(document, dict) else []:
            if isinstance(case, dict) and isinstance(case.get("scene"), str):
                scenes.add((path.parent / case["scene"]).resolve())
    if not suites:
        raise Failure(f"{source / 'assets/regression'}: no suite file")
    for path in sorted(scenes):
        checker.check(f"scene {display(path, source)}", checker.validate_file, "scene", path)
    for path in suites:
        checker.check(f"suite {display(path, source)}", checker.validate_file, "suite", path)


def display(path, source):
    try:
        return str(Path(path).resolve().relative_to(source.resolve()))
    except ValueError:
        return str(path)


def check_produced(checker):
    work = checker.work
    scene = checker.source / "assets/scenes/plan_a.json"
    plan = work / "plan.json"
    trace = work / "trace.json"
    validation = work / "validation.json"
    failed_plan = work / "failed_plan.json"
    checked_plan = work / "checked_plan.json"
    unchecked_trace = work / "unchecked_trace.json"
    unchecked_validation = work / "unchecked_validation.json"

    def produce_and_validate():
        checker.run(["plan", scene, "--seed", "1", "-o", plan], [0], plan)
        checker.validate_file("plan", plan)
        checker.run(["replay", plan, "-o", trace], [0], trace)
        checker.validate_file("trace", trace)
        checker.run(["validate", plan, trace, "-o", validation], [0], validation)
        checker.validate_file("validation", validation)
        commands = work / "commands.json"
        checker.run(["export", plan, "--trace", trace, "--rate", "20", "-o", commands], [0],
                    commands)
        checker.validate_file("commands", commands)

    def failed_planning():
        # One iteration cannot reach Plan B's goal: a failed plan with its reason, exit 1.
        checker.run(["plan", checker.source / "assets/scenes/plan_b.json", "--max-iterations", "1",
                     "-o", failed_plan], [1], failed_plan)
        checker.validate_file("plan", failed_plan)

    def physics_checked_plan():
        # Exit 1 (no plan passed within the replays) still writes a plan with its record.
        checker.run(["plan", scene, "--seed", "1", "--physics-check", "--max-replays", "2",
                     "-o", checked_plan], [0, 1], checked_plan)
        document = read_json(checked_plan)
        checker.schemas.require_valid("plan", document, checked_plan)
        if "physics_check" not in document:
            raise Failure(f"{checked_plan}: no \"physics_check\" record")

    def unchecked_replay():
        # An --unchecked replay never passes validation: its validation.json has a diagnosis.
        checker.run(["replay", plan, "--unchecked", "-o", unchecked_trace], [0], unchecked_trace)
        checker.validate_file("trace", unchecked_trace)
        checker.run(["validate", plan, unchecked_trace, "-o", unchecked_validation], [1],
                    unchecked_validation)
        document = read_json(unchecked_validation)
        checker.schemas.require_valid("validation", document, unchecked_validation)
        if "diagnosis" not in document:
            raise Failure(f"{unchecked_validation}: a failed validation without \"diagnosis\"")

    failed_before = len(checker.failures)
    checker.check("produced plan, trace, validation and commands (plan_a, seed 1)", produce_and_validate)
    if len(checker.failures) > failed_before:
        return False
    checker.check("produced failed plan (plan_b, --max-iterations 1)", failed_planning)
    checker.check("produced plan with --physics-check --max-replays 2", physics_checked_plan)
    checker.check("produced trace and failed validation of replay --unchecked", unchecked_replay)
    return len(checker.failures) == failed_before


def negative_cases(checker):
    """(label, schema, document, binary arguments or None). Every one must be refused."""
    source = checker.source
    scene = read_json(source / "assets/scenes/plan_a.json")
    plan = read_json(checker.work / "plan.json")
    trace = read_json(checker.work / "trace.json")
    suite = read_json(source / "assets/regression/smoke.json")
    validation = read_json(checker.work / "unchecked_validation.json")
    cases = []

    def add(label, schema, base, edit, command=None):
        document = copy.deepcopy(base)
        edit(document)
        cases.append((label, schema, document, command))

    negative = checker.work / "negative"
    plan_file = checker.work / "plan.json"
    add("scene with an unknown key", "scene", scene,
        lambda d: d.update(colour="red"),
        lambda path: ["plan", path, "-o", negative / "out.json"])
    add("box scene with a prism's polygon", "scene", scene,
        lambda d: d["object"].update(polygon=[[1, 0], [0, 1], [-1, -1]]),
        lambda path: ["plan", path, "-o", negative / "out.json"])
    add("plan with format \"graspless-planner\"", "plan", plan,
        lambda d: d.update(format="graspless-planner"),
        lambda path: ["check-plan", path])
    add("plan with a finger in mode \"sideways\"", "plan", plan,
        lambda d: d["path"][1]["fingers"][0].update(mode="sideways"),
        lambda path: ["check-plan", path])
    add("version 2 plan with a physics_check record", "plan", plan,
        lambda d: d.update(version=2, physics_check={
            "passed": True, "replays": 1, "trace_digest": "sha256:" + "0" * 64,
            "failures": [], "repair_iterations": 0, "cpu_time_s": 1.0}),
        lambda path: ["check-plan", path])
    add("trace of version 1", "trace", trace,
        lambda d: d.update(version=1),
        lambda path: ["validate", plan_file, path, "-o", negative / "out.json"])
    add("suite case without seeds (none in defaults)", "suite", suite,
        lambda d: d["defaults"].pop("seeds"))
    add("validation with classification \"luck\"", "validation", validation,
        lambda d: d["diagnosis"].update(classification="luck"))

    def refused(index, schema, document, command):
        path = negative / f"case_{index}.json"
        write_json(path, document)
        checker.schemas.require_invalid(schema, document, path)
        if command is not None:
            checker.run(command(path), [2])

    negative.mkdir(parents=True, exist_ok=True)
    for index, (label, schema, document, command) in enumerate(cases):
        checker.check(f"refused: {label}", refused, index, schema, document, command)


def main(argv):
    if len(argv) != 4:
        print("usage: check_schemas.py SOURCE_DIR GRASPLESS_BINARY WORK_DIR", file=sys.stderr)
        return 2
    source, binary, work = Path(argv[1]), Path(argv[2]), Path(argv[3])
    try:
        import jsonschema  # pylint: disable=import-outside-toplevel
    except ImportError:
        print("FAIL: the Python module jsonschema is missing; run tools/install-deps "
              "(it installs the Debian package python3-jsonschema)", file=sys.stderr)
        return 1
    if not binary.is_file():
        print(f"FAIL: {binary}: no such binary", file=sys.stderr)
        return 1
    work.mkdir(parents=True, exist_ok=True)
    try:
        schemas = Schemas(jsonschema, source / "docs" / "schema")
    except Failure as failure:
        print(f"FAIL schemas\n  {failure}", file=sys.stderr)
        return 1
    checker = Checker(schemas, source, binary, work)
    try:
        check_shipped(checker)
    except Failure as failure:
        checker.fail("shipped files", failure)
    if check_produced(checker):
        try:
            negative_cases(checker)
        except Failure as failure:
            checker.fail("negative cases", failure)
    else:
        checker.fail("negative cases", Failure("not run: they edit the produced files"))
    if checker.failures:
        print(f"{len(checker.failures)} check(s) failed, {checker.passed} passed",
              file=sys.stderr)
        return 1
    print(f"all {checker.passed} checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
