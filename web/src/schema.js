// Helpers over the module's schema() and resolve()'s config. Nothing here knows a key by name:
// every name, type, rule and interval comes from the schema the module reports.

// The group of top-level keys (no section).
export const RUN_GROUP = 'run';

// The section of a dotted key: the part before the first '.', RUN_GROUP for a top-level key.
export function sectionOf(name) {
  const i = name.indexOf('.');
  return i < 0 ? RUN_GROUP : name.slice(0, i);
}

// The key's name within its section: the part after the first '.'.
export function shortName(name) {
  const i = name.indexOf('.');
  return i < 0 ? name : name.slice(i + 1);
}

// The value at a dotted path of a nested object; undefined when absent.
export function getPath(obj, name) {
  let o = obj;
  for (const part of name.split('.')) {
    if (o === null || typeof o !== 'object' || !Object.prototype.hasOwnProperty.call(o, part)) {
      return undefined;
    }
    o = o[part];
  }
  return o;
}

// Walks a '/'-path of metrics ("convergence/e1").
export function getJsonPath(obj, path) {
  let o = obj;
  for (const part of path.split('/').filter(Boolean)) {
    if (o === null || typeof o !== 'object' || !(part in o)) return undefined;
    o = o[part];
  }
  return o;
}

// Stable element id of a key's control: "key-" + name with . [ ] replaced by _.
export function idFor(name) {
  return `key-${name.replace(/[.[\]]/g, '_')}`;
}

// Splits an override name "k[i]" into {base: "k", index: i} (index null for a whole key).
export function splitElement(name) {
  const m = /^(.*)\[(\d+)\]$/.exec(name);
  return m ? { base: m[1], index: Number(m[2]) } : { base: name, index: null };
}

export const isArrayType = (t) => t.endsWith('_array');
export const isNumericType = (t) => t === 'float' || t === 'int' || t === 'float_array' ||
  t === 'int_array';
export const isIntType = (t) => t === 'int' || t === 'int_array';
export const isTextType = (t) => t === 'expression' || t === 'string' || t === 'string_array';

// Does the JSON value fit the key's type?
function shapeMatches(key, v) {
  if (isArrayType(key.type)) return Array.isArray(v);
  switch (key.type) {
    case 'float':
    case 'int':
      return typeof v === 'number';
    case 'bool':
      return typeof v === 'boolean';
    case 'enum':
    case 'expression':
    case 'string':
      return typeof v === 'string';
    default:
      return v !== undefined;
  }
}

// Evaluates an `applies_when` text of the form `some.key = "x"` or `some.key = "x" or "y"`
// against the config; a form it does not understand does not filter.
function conditionHolds(cond, config) {
  if (!cond) return true;
  const m = /^\s*([\w.]+)\s*=\s*(.+)$/.exec(cond);
  if (!m) return true;
  const actual = getPath(config, m[1]);
  if (actual === undefined) return true;
  const values = [...m[2].matchAll(/"([^"]*)"/g)].map((x) => x[1]);
  return values.length === 0 || values.includes(String(actual));
}

// The schema entries that apply to `config` (those whose name appears in it), one per name, in
// the schema's order, with their current value. A name declared for several scopes (a scalar
// for one plant, an array for another) takes the entry whose condition and shape fit.
export function applicableKeys(schema, config) {
  const byName = new Map();
  for (const key of schema.keys) {
    if (key.alias_of) continue;
    if (!byName.has(key.name)) byName.set(key.name, []);
    byName.get(key.name).push(key);
  }
  const out = [];
  for (const [name, candidates] of byName) {
    const value = getPath(config, name);
    if (value === undefined) continue;
    const fitting = candidates.filter((k) => shapeMatches(k, value));
    const key = fitting.find((k) => conditionHolds(k.applies_when, config)) || fitting[0] ||
      candidates[0];
    out.push({ key, value });
  }
  return out;
}

// A signature of the controls a config needs: when it changes, the panel is rebuilt.
export function controlsSignature(entries) {
  return entries.map(({ key, value }) => `${key.name}:${key.type}:` +
    `${Array.isArray(value) ? value.length : ''}:${(key.choices || []).join('|')}`).join(';');
}

// The key of schema().methods: the enum whose choices are the method names.
export function methodKey(schema) {
  const methods = (schema.methods || []).join('|');
  return schema.keys.find((k) => k.type === 'enum' && (k.choices || []).join('|') === methods);
}
