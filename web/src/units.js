// Units of the page from the configuration (no dependency: the browser test imports it in
// node). The module's tables give every signal and metric a unit in the built-in plant's terms:
// positions in "rad" and the control in "N m". A plant-level unit key overrides one of them: a
// string key of the schema whose name ends in "_unit", present in the configuration echo
// (resolve()'s config, metrics.json "run"), whose schema default is the unit it replaces
// ("rad" or "N m"). With no such key (today's schema) the tables' units stay as they are.

const UNIT_SUFFIX = '_unit';

// The value at a dotted path of a nested object; undefined when absent.
function at(obj, name) {
  let o = obj;
  for (const part of name.split('.')) {
    if (o === null || typeof o !== 'object' || !(part in o)) return undefined;
    o = o[part];
  }
  return o;
}

// The schema default as plain text (the schema may quote it: `"rad"`).
const plain = (d) => String(d ?? '').replace(/^[`"']+|[`"']+$/g, '');

// {replaced unit -> configured unit} from the schema's unit keys present in `config`.
export function unitMap(schemaKeys, config) {
  const map = {};
  for (const k of schemaKeys || []) {
    if (k.alias_of || !k.name.endsWith(UNIT_SUFFIX)) continue;
    if (k.type !== 'string' && k.type !== 'enum') continue;
    const base = plain(k.default);
    const value = at(config, k.name);
    if (base && typeof value === 'string' && value.trim() !== '') map[base] = value.trim();
  }
  return map;
}

// `unit` (a table's unit, e.g. "rad/s^2", "N m/s", "rad s") with each replaced unit written as
// configured; unchanged when `map` is empty.
export function mapUnit(unit, map) {
  if (!unit || !map) return unit;
  const bases = Object.keys(map).sort((a, b) => b.length - a.length); // longest first
  if (!bases.length) return unit;
  let out = '';
  let i = 0;
  while (i < unit.length) {
    const hit = bases.find((b) => unit.startsWith(b, i));
    if (hit) {
      out += map[hit];
      i += hit.length;
    } else {
      out += unit[i];
      i += 1;
    }
  }
  return out;
}
