// The ROS 2 interface package (ros2/shipland_msgs) against shipland's own types, with the ROS 2
// message libraries Foxglove uses: every .msg parses (ROS 2 rules: lower snake case fields); a
// message encoded from the .msg definition (deterministic values in every field, arrays and
// bounded sequences filled) decodes in shipland (shipland_cdr_echo) and what shipland encodes
// of it decodes in the ROS 2 reader to the same values, in the same bytes.
//   node check_ros2_msgs.cjs MSG_DIR CDR_ECHO WORK_DIR
"use strict";
const path = require("path");
const fs = require("fs");
const { execFileSync } = require("child_process");
const npm = require("module").createRequire(
  path.join(path.resolve(process.env.SHIPLAND_NPM || path.join(__dirname, "../../build/npm")), "noop.js"));
const { parse } = npm("@foxglove/rosmsg");
const { MessageWriter, MessageReader } = npm("@foxglove/rosmsg2-serialization");

const [msgDir, echo, work] = process.argv.slice(2);
const kRule = "=".repeat(80);
const texts = new Map(fs.readdirSync(msgDir).filter((f) => f.endsWith(".msg"))
  .map((f) => [path.basename(f, ".msg"), fs.readFileSync(path.join(msgDir, f), "utf8")]));

// The .msg with every message it uses, as a bag's ros2msg schema concatenates them.
function fullText(name, seen = new Set([name])) {
  let out = texts.get(name);
  const uses = [...texts.get(name).matchAll(/^(\w+)(\[[^\]]*\])?\s+\w+\s*$/gm)].map((m) => m[1]);
  for (const u of uses) {
    if (texts.has(u) && !seen.has(u)) {
      seen.add(u);
      out += `${kRule}\nMSG: shipland_msgs/${u}\n${texts.get(u)}`;
      for (const v of [...texts.get(u).matchAll(/^(\w+)(\[[^\]]*\])?\s+\w+\s*$/gm)].map((m) => m[1])) {
        if (texts.has(v) && !seen.has(v)) {
          seen.add(v);
          out += `${kRule}\nMSG: shipland_msgs/${v}\n${texts.get(v)}`;
        }
      }
    }
  }
  return out;
}

// Deterministic, distinct values for every field of a definition.
let counter = 0;
function valueOf(field, defs) {
  const one = () => {
    counter += 1;
    if (field.isComplex) return build(defs.find((d) => d.name === field.type), defs);
    switch (field.type) {
      case "float64": case "float32": return field.type === "float32" ? 0.5 * counter : counter * 1.0625 + 1e-3;
      case "int64": return BigInt(-counter * 1000003);
      case "uint64": return BigInt(counter) * 4294967311n;
      case "int32": return -counter * 7;
      case "uint32": return counter * 11;
      case "int16": return -counter;
      case "uint16": case "uint8": case "byte": return counter % 200;
      case "bool": return counter % 2 === 0;
      case "string": return ("s" + counter).slice(0, field.upperBound ?? 100);
      default: throw new Error(`a field of type ${field.type}`);
    }
  };
  if (!field.isArray) return one();
  const n = field.arrayLength ?? Math.min(2, field.arrayUpperBound ?? 2);
  return Array.from({ length: n }, one);
}
function build(def, defs) {
  const out = {};
  for (const f of def.definitions) if (!f.isConstant) out[f.name] = valueOf(f, defs);
  return out;
}

function same(a, b, where) {
  if (ArrayBuffer.isView(a)) a = Array.from(a);
  if (ArrayBuffer.isView(b)) b = Array.from(b);
  if (Array.isArray(a) || Array.isArray(b)) {
    if (!Array.isArray(a) || !Array.isArray(b) || a.length !== b.length) throw new Error(`${where}: lengths`);
    a.forEach((x, i) => same(x, b[i], `${where}[${i}]`));
  } else if (a && typeof a === "object") {
    for (const k of Object.keys(a)) same(a[k], b[k], `${where}.${k}`);
  } else if (a !== b) {
    throw new Error(`${where}: ${a} != ${b}`);
  }
}

let failures = 0;
for (const name of [...texts.keys()].sort()) {
  try {
    for (const line of texts.get(name).split("\n")) {
      const m = /^[\w/<=\[\]]+\s+(\w+)\s*$/.exec(line);
      if (m && !/^[a-z][a-z0-9_]*$/.test(m[1])) throw new Error(`field ${m[1]} is not lower snake case`);
    }
    const defs = parse(fullText(name), { ros2: true });
    counter = 0;
    const value = build(defs[0], defs);
    const bytes = new MessageWriter(defs).writeMessage(value);
    const inFile = path.join(work, `${name}.ros2.cdr`), outFile = path.join(work, `${name}.shipland.cdr`);
    fs.writeFileSync(inFile, bytes);
    execFileSync(echo, [name, inFile, outFile], { stdio: ["ignore", "inherit", "inherit"] });
    const back = new Uint8Array(fs.readFileSync(outFile));
    same(value, new MessageReader(defs).readMessage(back), name);
    if (Buffer.compare(Buffer.from(bytes), Buffer.from(back)) !== 0) throw new Error("not the same bytes");
    console.log(`${name}: ${defs[0].definitions.filter((f) => !f.isConstant).length} fields, ${bytes.length} bytes: the same values and bytes both ways`);
  } catch (e) {
    failures += 1;
    console.error(`FAIL ${name}: ${e.message}`);
  }
}
if (texts.size < 14) { console.error(`only ${texts.size} messages`); failures += 1; }
process.exit(failures > 0 ? 1 : 0);
