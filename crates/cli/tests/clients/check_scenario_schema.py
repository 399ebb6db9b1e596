"""Checks scenario files against the scenario JSON Schema with an independent
validator (the jsonschema package, draft 2020-12).

    python check_scenario_schema.py SCHEMA.json --valid A.toml ... --invalid B.toml ...

SCHEMA.json is what `solar-uav scenario --schema` prints. It must itself be a
valid draft 2020-12 schema. Each TOML file is read with tomllib, turned into
JSON (a TOML date or time, or a NaN or infinity, has no JSON form and fails)
and validated without format checking: every --valid file must pass, every
--invalid file must be rejected.

Prints one line per file and exits non-zero on the first failure.
"""

import importlib.metadata
import json
import pathlib
import sys
import tomllib


def fail(msg):
    print(f"FAIL {msg}")
    sys.exit(1)


def as_json(path):
    with open(path, "rb") as f:
        doc = tomllib.load(f)
    try:
        return json.loads(json.dumps(doc, allow_nan=False))
    except (TypeError, ValueError) as e:
        fail(f"{path}: no JSON form: {e}")


def main():
    import jsonschema

    args = sys.argv[1:]
    if not args or args[0].startswith("--"):
        fail("usage: check_scenario_schema.py SCHEMA.json --valid A.toml ... --invalid B.toml ...")
    schema = json.loads(pathlib.Path(args[0]).read_text())
    try:
        jsonschema.Draft202012Validator.check_schema(schema)
    except jsonschema.exceptions.SchemaError as e:
        fail(f"{args[0]}: not a valid draft 2020-12 schema: {e.message}")
    validator = jsonschema.Draft202012Validator(schema)
    expect = None
    checked = 0
    for arg in args[1:]:
        if arg in ("--valid", "--invalid"):
            expect = arg
            continue
        if expect is None:
            fail(f"{arg}: neither --valid nor --invalid")
        errors = sorted(validator.iter_errors(as_json(arg)), key=lambda e: list(e.path))
        where = lambda e: "/".join(str(p) for p in e.path) or "(top)"
        if expect == "--valid":
            if errors:
                e = errors[0]
                fail(f"{arg}: rejected at {where(e)}: {e.message}")
            print(f"ok valid {arg}")
        else:
            if not errors:
                fail(f"{arg}: a wrong document passed the schema")
            e = errors[0]
            print(f"ok invalid {arg}: {where(e)}: {e.message}")
        checked += 1
    if checked == 0:
        fail("no file checked")
    print(f"{checked} files checked with jsonschema {importlib.metadata.version('jsonschema')}")


if __name__ == "__main__":
    main()
