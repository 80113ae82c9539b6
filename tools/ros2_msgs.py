#!/usr/bin/env python3
"""Writes ros2/shipland_msgs/msg/*.msg from idl/ShiplandTypes.idl: one ROS 2 message per
shipland struct, field for field in the IDL's order, so that rmw_fastrtps puts the same CDR bytes
on the wire as shipland does. ROS 2 field names are lower snake case (p_E_m is p_e_m); the enum
ComponentState is a uint32 with one constant per value (CDR writes an enum as a uint32).

  tools/ros2_msgs.py [--check]   --check: exit 1 if the committed files differ from the IDL's
"""
import pathlib
import re
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
IDL = ROOT / "idl" / "ShiplandTypes.idl"
OUT = ROOT / "ros2" / "shipland_msgs" / "msg"

PRIMITIVES = {
    "double": "float64", "float": "float32", "long long": "int64",
    "unsigned long long": "uint64", "long": "int32", "unsigned long": "uint32",
    "short": "int16", "unsigned short": "uint16", "boolean": "bool", "octet": "uint8",
}
MEMBER = re.compile(r"^\s*(?P<type>unsigned long long|long long|unsigned long|unsigned short|"
                    r"sequence<\s*\w+\s*,\s*\d+\s*>|string<\d+>|string|\w+)\s+(?P<name>\w+)"
                    r"(\[(?P<len>\d+)\])?\s*;\s*(//\s*(?P<comment>.*))?$")


def parse(text):
    structs, enums, order = {}, {}, []
    current = None
    kind = None
    for line in text.splitlines():
        m = re.match(r"^\s*(struct|enum)\s+(\w+)", line)
        if m:
            kind, current = m.group(1), m.group(2)
            (structs if kind == "struct" else enums)[current] = []
            order.append(current)
            continue
        if current is None:
            continue
        if re.match(r"^\s*};", line):
            current = None
            continue
        if kind == "enum":
            v = re.match(r"^\s*(\w+),?\s*$", line)
            if v:
                enums[current].append(v.group(1))
            continue
        m = MEMBER.match(line)
        if m:
            structs[current].append(m.groupdict())
    return structs, enums, order


def ros_type(t, enums):
    if t in PRIMITIVES:
        return PRIMITIVES[t], ""
    if t in enums:
        return "uint32", ""
    s = re.match(r"string<(\d+)>", t)
    if s:
        return "string<=" + s.group(1), ""
    q = re.match(r"sequence<\s*(\w+)\s*,\s*(\d+)\s*>", t)
    if q:
        inner, _ = ros_type(q.group(1), enums)
        return inner, "[<=" + q.group(2) + "]"
    if t == "string":
        return "string", ""
    return t, ""  # another struct of the package


def render(name, members, enums):
    lines = [f"# shipland::msg::{name} as a ROS 2 message: the fields of idl/ShiplandTypes.idl (units",
             "# and frames are in its comments) in the same order, so the same CDR bytes.",
             "# Written by tools/ros2_msgs.py."]
    for e, values in enums.items():
        if any(m["type"] == e for m in members):
            prefix = re.sub(r"(?<!^)(?=[A-Z])", "_", e).upper()
            lines.append(f"# {e} (the uint32 field of that type)")
            lines += [f"uint32 {prefix}_{v}={i}" for i, v in enumerate(values)]
    for m in members:
        t, suffix = ros_type(m["type"], enums)
        if m["len"]:
            suffix = "[" + m["len"] + "]"
        field = m["name"].lower()
        lines.append(f"{t}{suffix} {field}")
    return "\n".join(lines) + "\n"


def main():
    structs, enums, order = parse(IDL.read_text())
    wanted = {n: render(n, structs[n], enums) for n in order if n in structs}
    for n, members in structs.items():
        names = [m["name"].lower() for m in members]
        if len(set(names)) != len(names):
            sys.exit(f"{n}: two fields are one name in lower case: {names}")
    if "--check" in sys.argv:
        bad = [n for n, text in wanted.items()
               if not (OUT / f"{n}.msg").exists() or (OUT / f"{n}.msg").read_text() != text]
        extra = [p.name for p in OUT.glob("*.msg") if p.stem not in wanted]
        if bad or extra:
            sys.exit(f"ros2/shipland_msgs/msg is not the IDL's (tools/ros2_msgs.py): {bad + extra}")
        print(f"ros2/shipland_msgs/msg: {len(wanted)} messages, as the IDL has them")
        return
    OUT.mkdir(parents=True, exist_ok=True)
    for n, text in wanted.items():
        (OUT / f"{n}.msg").write_text(text)
    print(f"wrote {len(wanted)} messages into {OUT}")


if __name__ == "__main__":
    main()
