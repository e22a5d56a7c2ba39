// The metrics table, generated from schema().metrics: one row per metric, grouped by kind,
// values read from simulate()'s metrics by each metric's '/'-path; a second column for the
// pinned run. Above it: the run's status (ok / diverged / g-failure and why).

import { getJsonPath } from './schema.js';
import { mapUnit } from './units.js';

const KIND_TITLES = {
  integral: 'Integrals (Table 2)',
  convergence: 'Convergence times',
  chattering: 'Chattering',
  time: 'Run',
};

// The settling-time bounds of metrics.json's "bounds" shown first (the others follow), in s.
const MAIN_BOUNDS = ['T1', 'T2', 'T'];
const TIME_UNIT = 's';
// A settling time: T1, T2, T and their variants (T1_exact, T2_exact_cascade, ...), not the
// other entries of "bounds" (omega1, its source, ...).
const isTimeBound = (k) => MAIN_BOUNDS.some((b) => k === b || k.startsWith(`${b}_`));

function fmt(v) {
  if (v === undefined) return '';
  if (v === null) return '\u2014';
  if (typeof v === 'number') {
    if (v === 0) return '0';
    const a = Math.abs(v);
    return a >= 1e6 || a < 1e-4 ? v.toExponential(4) : String(Number(v.toPrecision(6)));
  }
  if (typeof v === 'object') return JSON.stringify(v);
  return String(v);
}

function statusText(m) {
  if (!m) return '';
  let s = String(m.status ?? '');
  // Every early stop (diverged, g-failure) carries "stopped" with its message (metrics.json).
  const d = m.stopped ?? m.diverged;
  if (d !== undefined && d !== null) {
    s += `: ${typeof d === 'object' ? (d.message || JSON.stringify(d)) : d}`;
  }
  if (m.partial) s += ' (partial)';
  return s;
}

export class MetricsTable {
  constructor(container, metricsSchema) {
    this.container = container;
    this.schema = metricsSchema || [];
    this.unitMap = {}; // units.js unitMap(): the configuration's plant-level units
  }

  setUnits(map) {
    this.unitMap = map || {};
  }

  render(current, pinned) {
    const kinds = [];
    for (const m of this.schema) if (!kinds.includes(m.kind)) kinds.push(m.kind);
    const rows = [];
    const head = pinned ? '<th>current</th><th class="pin">pinned</th>' : '<th>value</th>';
    rows.push(`<tr class="status"><th>status</th><td class="${current && current.status}">` +
      `${esc(statusText(current))}</td>${pinned ? `<td class="pin ${pinned.status}">${esc(statusText(pinned))}</td>` : ''}</tr>`);
    const metricsOf = (kind) => this.schema.filter((x) => x.kind === kind && x.json);
    for (const kind of kinds) {
      if (!metricsOf(kind).length) continue;
      rows.push(`<tr class="kind"><th colspan="${pinned ? 3 : 2}">${esc(KIND_TITLES[kind] || kind)}` +
        `</th></tr>`);
      for (const m of metricsOf(kind)) {
        const title = [m.name, m.equation && `eq. ${m.equation}`, m.table2_row &&
          `Table 2: ${m.table2_row}`, `metrics.json: ${m.json}`].filter(Boolean).join('\n');
        const mu = mapUnit(m.unit, this.unitMap);
        const unit = mu ? ` <span class="unit">[${esc(mu)}]</span>` : '';
        const v = current ? getJsonPath(current, m.json) : undefined;
        let cells = `<td class="val" data-json="${esc(m.json)}">${esc(fmt(v))}</td>`;
        if (pinned) cells += `<td class="val pin">${esc(fmt(getJsonPath(pinned, m.json)))}</td>`;
        rows.push(`<tr title="${esc(title)}"><th>${esc(m.label || m.name)}${unit}</th>${cells}</tr>`);
      }
    }
    rows.push(...boundRows(current, pinned));
    this.container.innerHTML = `<table class="metrics"><thead><tr><th>metric</th>${head}</tr>` +
      `</thead><tbody>${rows.join('')}</tbody></table>`;
  }
}

// Rows of the scalar settling-time bounds (metrics.json "bounds"): T1, T2, T, then the others.
function boundRows(current, pinned) {
  const b = (current && current.bounds) || {};
  const pb = (pinned && pinned.bounds) || {};
  const names = [...MAIN_BOUNDS.filter((k) => k in b),
    ...Object.keys(b).filter((k) => !MAIN_BOUNDS.includes(k) && typeof b[k] !== 'object')];
  if (!names.length) return [];
  const rows = [`<tr class="kind"><th colspan="${pinned ? 3 : 2}">Settling-time bounds</th></tr>`];
  for (const k of names) {
    const cls = MAIN_BOUNDS.includes(k) ? '' : ' class="minor"';
    let cells = `<td class="val" data-json="bounds/${esc(k)}">${esc(fmt(b[k]))}</td>`;
    if (pinned) cells += `<td class="val pin">${esc(fmt(pb[k]))}</td>`;
    const unit = isTimeBound(k) ? ` <span class="unit">[${TIME_UNIT}]</span>` : '';
    rows.push(`<tr${cls} title="metrics.json: bounds/${esc(k)}"><th>${esc(k)}${unit}</th>${cells}</tr>`);
  }
  return rows;
}

function esc(s) {
  return String(s).replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' })[c]);
}
