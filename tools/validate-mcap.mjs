// Validates every message of the given MCAP files whose schema is a
// `foxglove.*` one against the official JSON schema of that name
// (@foxglove/schemas, pinned in tools/package.json), with Ajv. The project's
// own channels (`/turret`, `/drones`, `/events`) carry schemas of their own
// and are counted, not validated. Exit 1 if any message is invalid or a file
// has no foxglove message at all; 2 on unusable arguments or unreadable files.
import { readFileSync } from "node:fs";
import { createRequire } from "node:module";

// The three packages ship CommonJS builds; require resolves them plainly.
const require = createRequire(import.meta.url);
const { McapStreamReader } = require("@mcap/core");
const foxglove = require("@foxglove/schemas/jsonschema");
const Ajv = require("ajv");

const files = process.argv.slice(2);
if (files.length === 0) {
  console.error("usage: validate-mcap.mjs FILE.mcap [...]");
  process.exit(2);
}
const ajv = new Ajv({ strict: false, allErrors: true });
const compiled = new Map();
function validator(name) {
  if (!compiled.has(name)) {
    const schema = foxglove[name.slice("foxglove.".length)];
    if (!schema) throw new Error(`no official JSON schema named ${name}`);
    compiled.set(name, ajv.compile(schema));
  }
  return compiled.get(name);
}

// The next record, or the file's error in one line (a bad CRC, a broken
// record) and exit 1.
function nextRecord(reader, file) {
  try {
    return reader.nextRecord();
  } catch (e) {
    console.log(`${file}: not a valid MCAP file: ${e.message}`);
    process.exit(1);
  }
}

let failed = false;
for (const file of files) {
  let bytes;
  try {
    bytes = readFileSync(file);
  } catch (e) {
    console.error(`validate-mcap: ${file}: ${e.message}`);
    process.exit(2);
  }
  const reader = new McapStreamReader();
  reader.append(bytes);
  const schemaName = new Map();
  const channelSchema = new Map();
  const counts = { foxglove: 0, invalid: 0, own: 0 };
  for (let rec; (rec = nextRecord(reader, file)); ) {
    if (rec.type === "Schema") schemaName.set(rec.id, rec.name);
    else if (rec.type === "Channel") channelSchema.set(rec.id, schemaName.get(rec.schemaId));
    else if (rec.type === "Message") {
      const name = channelSchema.get(rec.channelId) ?? "";
      if (!name.startsWith("foxglove.")) {
        counts.own++;
        continue;
      }
      counts.foxglove++;
      const check = validator(name);
      const message = JSON.parse(Buffer.from(rec.data).toString("utf8"));
      if (!check(message)) {
        counts.invalid++;
        if (counts.invalid <= 3) {
          console.log(`${file}: ${name} at log time ${rec.logTime}: ${ajv.errorsText(check.errors)}`);
        }
      }
    }
  }
  if (!reader.done()) {
    console.log(`${file}: truncated (the reader did not reach the footer)`);
    failed = true;
  }
  if (counts.foxglove === 0 || counts.invalid > 0) failed = true;
  console.log(
    `${file}: ${counts.foxglove} foxglove.* messages, ${counts.invalid} invalid; ${counts.own} on the project's own schemas`,
  );
}
process.exit(failed ? 1 : 0);
