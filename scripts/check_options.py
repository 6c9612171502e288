#!/usr/bin/env python3
"""Every field of every declared options struct is an option (common/options.h) or is named as
not one.

Reads each `struct XxxOptions { ... };` under src/ (the fields: `type name = value;` or
`type name;` at the struct's top level) and the struct's `declare_options(OptionTable& t,
XxxOptions& o)`: each field must appear there as `&o.name` (an option or a nested struct), or in
that function's comment line `// not options: a, b (why)`. Fails listing the fields missing, so
that `omninav options` stays complete against the code.

    scripts/check_options.py [SRC_DIR]
"""
import re
import sys
from pathlib import Path

STRUCT = re.compile(r"^struct (\w+Options) \{\n(.*?)^\};", re.S | re.M)
FIELD = re.compile(r"^  (?!//)(?:[\w:<>, ]+?)\s+(\w+)(?:\s*=[^;]*|\s*\{[^;]*\})?;", re.M)
DECLARE = re.compile(r"void declare_options\(OptionTable& \w+, (\w+)& o\) \{\n(.*?)^\}", re.S | re.M)
NOT_OPTIONS = re.compile(r"// not options: ([\w, ]+)")


def fields(body):
    # Top-level lines only: nested structs' and functions' bodies are skipped.
    depth, lines = 0, []
    for line in body.split("\n"):
        if depth == 0:
            lines.append(line)
        depth += line.count("{") - line.count("}")
    names = []
    for m in FIELD.finditer("\n".join(lines)):
        name = m.group(1)
        if name in {"check", "at_scale", "operator"} or "(" in m.group(0):
            continue
        names.append(name)
    return names


def main():
    src = Path(sys.argv[1] if len(sys.argv) > 1 else Path(__file__).resolve().parent.parent / "src")
    structs, declared = {}, {}
    for path in sorted(src.rglob("*.h")) + sorted(src.rglob("*.cc")):
        text = path.read_text()
        if path.suffix == ".h":
            for m in STRUCT.finditer(text):
                structs[m.group(1)] = (path, fields(m.group(2)))
        for m in DECLARE.finditer(text):
            body = m.group(2)
            names = set(re.findall(r"&o\.(\w+)", body))
            for n in NOT_OPTIONS.findall(body):
                names |= {x.strip() for x in n.split(",")}
            declared[m.group(1)] = names
    missing = []
    for name, (path, names) in sorted(structs.items()):
        if name not in declared:
            continue  # not the navigator's (a struct nested in a declared one must be declared)
        missing += [f"{path}: {name}::{f}: not declared" for f in names if f not in declared[name]]
    for line in missing:
        print(line)
    print(f"check_options: {len(declared)} declared options structs, {len(missing)} problems")
    return 1 if missing else 0


if __name__ == "__main__":
    sys.exit(main())
