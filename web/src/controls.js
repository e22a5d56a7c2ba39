// The control panel, generated from schema() and resolve()'s config: one row per key that
// applies, grouped by section. A change calls onChange(overrideName, tomlValueOrNull) where
// overrideName is "key" or "key[i]" and null removes the override.

import {
  RUN_GROUP, sectionOf, shortName, idFor, splitElement, applicableKeys, controlsSignature,
  isArrayType, isNumericType, isIntType, isTextType, methodKey,
} from './schema.js';

// Sections shown first and expanded (the method's group, the gains, the run's settings, noise,
// saturation, the reference); the others follow collapsed, in the schema's order.
const PRIMARY_SECTIONS = [RUN_GROUP, 'gains', 'simulation', 'measurement', 'actuator',
  'reference'];

const SLIDER_STEPS = 1000; // positions of a continuous slider

function el(tag, props = {}, children = []) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(props)) {
    if (k === 'class') e.className = v;
    else if (k === 'text') e.textContent = v;
    else if (k === 'dataset') Object.assign(e.dataset, v);
    else e[k] = v;
  }
  for (const c of children) if (c) e.append(c);
  return e;
}

// A TOML number out of a slider value: 4 significant digits, a float key keeps a '.' or 'e'.
function tomlNumber(v, isInt) {
  if (isInt) return String(Math.round(v));
  const s = String(Number(v.toPrecision(4)));
  return /[.eE]/.test(s) ? s : `${s}.0`;
}

// The slider of an `explore` interval: position <-> value.
function sliderMapping(explore, isInt) {
  const { lo, hi, log, step } = explore;
  if (step === 2) {
    // odd integers in [lo, hi]
    const first = Math.ceil(lo) % 2 !== 0 ? Math.ceil(lo) : Math.ceil(lo) + 1;
    const last = Math.floor(hi) % 2 !== 0 ? Math.floor(hi) : Math.floor(hi) - 1;
    return {
      min: first, max: Math.max(first, last), step: 2, int: true,
      toPos: (v) => v, fromPos: (p) => p,
    };
  }
  if (isInt || step >= 1) {
    const s = step >= 1 ? step : 1;
    return {
      min: Math.ceil(lo), max: Math.floor(hi), step: s, int: true,
      toPos: (v) => v, fromPos: (p) => p,
    };
  }
  if (log && lo > 0 && hi > lo) {
    const a = Math.log(lo);
    const b = Math.log(hi);
    return {
      min: 0, max: SLIDER_STEPS, step: 1, int: false,
      toPos: (v) => (v > 0 ? ((Math.log(v) - a) / (b - a)) * SLIDER_STEPS : 0),
      fromPos: (p) => Math.exp(a + (p / SLIDER_STEPS) * (b - a)),
    };
  }
  return {
    min: 0, max: SLIDER_STEPS, step: 1, int: false,
    toPos: (v) => ((v - lo) / (hi - lo)) * SLIDER_STEPS,
    fromPos: (p) => lo + (p / SLIDER_STEPS) * (hi - lo),
  };
}

// A JSON value as the text shown in a field.
function displayValue(v) {
  if (v === undefined || v === null) return '';
  if (typeof v === 'object') return JSON.stringify(v);
  return String(v);
}

// The text an override puts into a field: strings lose their TOML quotes.
function overrideText(tomlValue) {
  if (/^".*"$/s.test(tomlValue)) {
    try {
      return JSON.parse(tomlValue);
    } catch {
      return tomlValue.slice(1, -1);
    }
  }
  return tomlValue;
}

export class Controls {
  constructor(container, schema, onChange) {
    this.container = container;
    this.schema = schema;
    this.onChange = onChange;
    this.signature = null;
    this.inputs = new Map(); // override name -> {field, slider?, mapping?, key, row}
    this.rows = new Map(); // key name -> row element
    this.openState = new Map(); // section -> open (kept across rebuilds)
    this.method = methodKey(schema);
  }

  // Brings the panel in line with `config`; `overrides` (Map name -> toml value) wins in the
  // fields; `defaulted` marks the keys that took their default.
  update(config, overrides, defaulted = []) {
    const entries = applicableKeys(this.schema, config);
    const sig = controlsSignature(entries);
    if (sig !== this.signature) {
      this.build(entries);
      this.signature = sig;
    }
    const dflt = new Set(defaulted);
    for (const { key, value } of entries) {
      const row = this.rows.get(key.name);
      if (!row) continue;
      row.classList.toggle('defaulted', dflt.has(key.name));
      if (isArrayType(key.type)) {
        (value || []).forEach((v, i) => this.setInput(`${key.name}[${i}]`, v, overrides));
      } else {
        this.setInput(key.name, value, overrides);
      }
    }
    this.markOverrides(overrides);
  }

  // Shows value (or the override's text) in the control of `name` unless it is being edited.
  setInput(name, value, overrides) {
    const c = this.inputs.get(name);
    if (!c) return;
    const ov = overrides.get(name);
    if (c.kind === 'bool') {
      if (document.activeElement !== c.field) {
        c.field.checked = ov !== undefined ? ov === 'true' : Boolean(value);
      }
      return;
    }
    const text = ov !== undefined ? overrideText(ov) : displayValue(value);
    if (document.activeElement !== c.field) c.field.value = text;
    if (c.kind === 'enum' && ![...c.field.options].some((o) => o.value === text)) {
      c.field.append(el('option', { value: text, text }));
      c.field.value = text;
    }
    if (c.slider && document.activeElement !== c.slider) {
      const num = Number(text);
      if (Number.isFinite(num)) {
        const pos = Math.min(c.mapping.max, Math.max(c.mapping.min, c.mapping.toPos(num)));
        c.slider.value = String(pos);
      }
    }
  }

  markOverrides(overrides) {
    for (const [name, c] of this.inputs) {
      const { base } = splitElement(name);
      c.wrap.classList.toggle('overridden', overrides.has(name) || overrides.has(base));
    }
    for (const [name, row] of this.rows) {
      const any = [...overrides.keys()].some((k) => splitElement(k).base === name);
      row.classList.toggle('overridden', any);
    }
  }

  // Marks the controls the errors name (key or key[i]); clears the former marks.
  markErrors(errors) {
    for (const e of this.container.querySelectorAll('.invalid')) e.classList.remove('invalid');
    for (const err of errors || []) {
      if (!err.key) continue;
      // a value --set could not read names its key as "--set key"
      const name = err.key.replace(/^--set\s+/, '');
      const { base } = splitElement(name);
      const target = this.inputs.get(name) || this.inputs.get(base);
      const row = this.rows.get(base);
      if (target) target.wrap.classList.add('invalid');
      if (row) {
        row.classList.add('invalid');
        const details = row.closest('details');
        if (details) details.open = true;
      }
    }
  }

  build(entries) {
    // remember which groups were open
    for (const d of this.container.querySelectorAll('details[data-section]')) {
      this.openState.set(d.dataset.section, d.open);
    }
    this.container.replaceChildren();
    this.inputs.clear();
    this.rows.clear();

    const sections = new Map();
    for (const entry of entries) {
      const s = sectionOf(entry.key.name);
      if (!sections.has(s)) sections.set(s, []);
      sections.get(s).push(entry);
    }
    // within a section, the keys people tune first lead: the odd-integer exponents (explore
    // step 2: p, q, m, n of the gains) follow the others (a, b, iota, r, beta, ...)
    const oddInteger = (entry) => Boolean(entry.key.explore && entry.key.explore.step === 2);
    for (const list of sections.values()) list.sort((x, y) => oddInteger(x) - oddInteger(y));
    // the method's key leads its group
    if (this.method) {
      const s = sections.get(sectionOf(this.method.name));
      if (s) s.sort((x, y) => (y.key === this.method) - (x.key === this.method));
    }
    const order = [...PRIMARY_SECTIONS.filter((s) => sections.has(s)),
      ...[...sections.keys()].filter((s) => !PRIMARY_SECTIONS.includes(s))];

    for (const section of order) {
      const primary = PRIMARY_SECTIONS.includes(section);
      const open = this.openState.has(section) ? this.openState.get(section) : primary;
      const details = el('details', {
        class: `group${primary ? ' primary' : ''}`, open, dataset: { section },
      }, [el('summary', { text: section === RUN_GROUP ? 'run' : `[${section}]` })]);
      for (const entry of sections.get(section)) details.append(this.buildRow(entry));
      this.container.append(details);
    }
  }

  buildRow({ key, value }) {
    const row = el('div', { class: `row type-${key.type}`, dataset: { key: key.name } });
    const tip = [key.help, key.rule && `rule: ${key.rule}`, key.unit && `unit: ${key.unit}`,
      key.default && `default: ${key.default.replace(/`/g, '')}`,
      key.applies_when && `applies when ${key.applies_when}`].filter(Boolean).join('\n');
    row.title = `${key.name}\n${tip}`;
    const baseId = idFor(key.name);
    const label = el('label', { class: 'name', htmlFor: isArrayType(key.type) ? '' : baseId },
      [el('span', { text: shortName(key.name) }),
        key.unit ? el('span', { class: 'unit', text: ` [${key.unit}]` }) : null]);
    const reset = el('button', {
      class: 'reset', type: 'button', text: '\u21ba', title: 'back to the configuration\'s value',
    });
    reset.addEventListener('click', () => this.onChange(key.name, null, { wholeKey: true }));
    row.append(el('div', { class: 'head' }, [label, reset]));

    if (isArrayType(key.type)) {
      const list = el('div', { class: 'elements' });
      (value || []).forEach((v, i) => {
        list.append(this.buildInput(key, `${key.name}[${i}]`, `${baseId}_${i}`, `[${i}]`));
      });
      if (!(value || []).length) list.append(el('span', { class: 'empty', text: '(empty)' }));
      row.append(list);
    } else {
      row.append(this.buildInput(key, key.name, baseId, null));
    }
    if (key.rule) row.append(el('div', { class: 'rule', text: key.rule }));
    if (key.help) row.append(el('div', { class: 'help', text: key.help }));
    this.rows.set(key.name, row);
    return row;
  }

  // One input (a scalar key or one element of an array key) named `name` ("k" or "k[i]").
  buildInput(key, name, id, elementLabel) {
    const wrap = el('div', { class: 'input', dataset: { key: name } });
    if (elementLabel) wrap.append(el('label', { class: 'index', htmlFor: id, text: elementLabel }));
    const c = { key, wrap, kind: 'text', field: null };
    const send = (v) => this.onChange(name, v);

    if (key.type === 'enum') {
      c.kind = 'enum';
      c.field = el('select', { id }, (key.choices || []).map((ch) => el('option',
        { value: ch, text: ch })));
      c.field.addEventListener('change', () => send(JSON.stringify(c.field.value)));
    } else if (key.type === 'bool') {
      c.kind = 'bool';
      c.field = el('input', { id, type: 'checkbox' });
      c.field.addEventListener('change', () => send(c.field.checked ? 'true' : 'false'));
    } else if (isNumericType(key.type)) {
      c.kind = 'number';
      c.field = el('input', {
        id, type: 'text', inputMode: 'decimal', spellcheck: false, class: 'num',
      });
      c.field.addEventListener('input', () => {
        const t = c.field.value.trim();
        send(t === '' ? null : t);
        if (c.slider) {
          const num = Number(t);
          if (Number.isFinite(num)) c.slider.value = String(c.mapping.toPos(num));
        }
      });
      if (key.explore && key.explore.hi > key.explore.lo) {
        const m = sliderMapping(key.explore, isIntType(key.type));
        c.mapping = m;
        c.slider = el('input', {
          id: `${id}-range`, type: 'range', min: String(m.min), max: String(m.max),
          step: String(m.step), class: `slider${key.explore.log ? ' log' : ''}`,
          title: `${key.explore.lo} \u2026 ${key.explore.hi}${key.explore.log ? ' (log)' : ''}`,
        });
        c.slider.addEventListener('input', () => {
          const v = tomlNumber(m.fromPos(Number(c.slider.value)), m.int || isIntType(key.type));
          c.field.value = v;
          send(v);
        });
        wrap.append(c.slider);
      }
    } else if (isTextType(key.type)) {
      // expressions, strings: sent as TOML basic strings
      c.kind = 'text';
      c.field = el('input', { id, type: 'text', spellcheck: false, class: 'text' });
      c.field.addEventListener('input', () => send(JSON.stringify(c.field.value)));
    } else {
      // a table (name = number): shown, edited in the configuration file
      c.kind = 'readonly';
      c.field = el('input', { id, type: 'text', readOnly: true, class: 'readonly' });
    }
    wrap.append(c.field);
    this.inputs.set(name, c);
    return wrap;
  }
}
