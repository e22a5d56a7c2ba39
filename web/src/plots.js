// The five plots (uPlot), sharing one time window: drag to zoom (all plots follow),
// double-click resets, setView() for the "First second" / "Whole run" buttons. The drawn data
// are decimated (min/max per bucket): fine inside the visible window, coarse outside, rebuilt
// from the full traces whenever the window moves. A pinned run is drawn grey and dashed.

import uPlot from 'uplot';
import { tickLabels, axisSize } from './ticks.js';
import { mapUnit } from './units.js';

const PLOTS = [
  { title: 'Position: x1, x̂1, x1d', series: [
    { sig: 'x1', label: 'x1', stroke: '#1f77b4' },
    { sig: 'xhat1', label: 'x̂1', stroke: '#ff7f0e', dash: [6, 3] },
    { sig: 'x1d', label: 'x1d', stroke: '#2ca02c', dash: [2, 3] }] },
  { title: 'Errors: e1, x̃1', series: [
    { sig: 'e1', label: 'e1', stroke: '#d62728' },
    { sig: 'xtilde1', label: 'x̃1', stroke: '#9467bd' }] },
  { title: 'Control: u', series: [
    { sig: 'u', label: 'u', stroke: '#1f77b4' }] },
  { title: 'Disturbance: d, d̂', series: [
    { sig: 'd', label: 'd', stroke: '#2ca02c' },
    { sig: 'dhat', label: 'd̂', stroke: '#ff7f0e', dash: [6, 3] }] },
  { title: 'Sliding variables: s1, s2', series: [
    { sig: 's1', label: 's1', stroke: '#8c564b' },
    { sig: 's2', label: 's2', stroke: '#e377c2' }] },
];

// Every signal the plots draw, the time first.
export const PLOT_SIGNALS = ['t', ...PLOTS.flatMap((p) => p.series.map((s) => s.sig))];

const PIN_STROKE = '#9a9a9a';
const COARSE_BUCKETS = 200; // min/max buckets on each side outside the visible window

// Index of the first t[i] >= x (t ascending).
function lowerBound(t, x) {
  let lo = 0;
  let hi = t.length;
  while (lo < hi) {
    const mid = (lo + hi) >> 1;
    if (t[mid] < x) lo = mid + 1;
    else hi = mid;
  }
  return lo;
}

// Y tick labels (ticks.js: plain or engineering notation, whatever the signal's size); the last
// labels are kept on the plot's element (data-yticks) for the browser test.
function yTickLabels(box) {
  return (u, splits, axisIdx, space, incr) => {
    const labels = tickLabels(splits, incr);
    box.dataset.yticks = labels.join(' ');
    return labels;
  };
}

// The y axis as wide as its longest label.
const yAxisSize = (u, values) => axisSize(values);

// Legend values: four significant digits.
const legendValue = (u, v) => (v == null ? '--' : String(Number(v.toPrecision(4))));

const finite = (v) => (Number.isFinite(v) ? v : null);

// Appends samples i0..i1-1 of t and cols to out, at most 2*buckets points: each bucket gives its
// minimum and maximum of every column, in the order they occur.
function appendDecimated(t, cols, i0, i1, buckets, out) {
  const n = i1 - i0;
  if (n <= 0) return;
  if (n <= 2 * buckets) {
    for (let i = i0; i < i1; i++) {
      out[0].push(t[i]);
      for (let c = 0; c < cols.length; c++) out[c + 1].push(cols[c] ? finite(cols[c][i]) : null);
    }
    return;
  }
  const size = n / buckets;
  for (let b = 0; b < buckets; b++) {
    const s = i0 + Math.floor(b * size);
    const e = Math.min(i1, i0 + Math.floor((b + 1) * size));
    if (e <= s) continue;
    out[0].push(t[s], t[e - 1]);
    for (let c = 0; c < cols.length; c++) {
      const col = cols[c];
      if (!col) {
        out[c + 1].push(null, null);
        continue;
      }
      let iMin = -1;
      let iMax = -1;
      for (let i = s; i < e; i++) {
        const v = col[i];
        if (!Number.isFinite(v)) continue;
        if (iMin < 0 || v < col[iMin]) iMin = i;
        if (iMax < 0 || v > col[iMax]) iMax = i;
      }
      if (iMin < 0) out[c + 1].push(null, null);
      else if (iMin <= iMax) out[c + 1].push(col[iMin], col[iMax]);
      else out[c + 1].push(col[iMax], col[iMin]);
    }
  }
}

// `col` sampled at `tFrom`, re-sampled at `tTo` (linear; null outside its range). The same grid
// is passed through.
function resample(tFrom, col, tTo) {
  if (!col) return null;
  const n = tFrom.length;
  if (n === tTo.length && tFrom[0] === tTo[0] && tFrom[n - 1] === tTo[n - 1]) return col;
  const out = new Float64Array(tTo.length);
  let j = 0;
  for (let i = 0; i < tTo.length; i++) {
    const x = tTo[i];
    if (x < tFrom[0] || x > tFrom[n - 1]) {
      out[i] = NaN;
      continue;
    }
    while (j < n - 2 && tFrom[j + 1] < x) j++;
    const x0 = tFrom[j];
    const x1 = tFrom[j + 1];
    const w = x1 > x0 ? (x - x0) / (x1 - x0) : 0;
    out[i] = col[j] + w * (col[j + 1] - col[j]);
  }
  return out;
}

export class Plots {
  // onWindow({min, max} | null): the visible window changed (null: the whole run).
  // units: {signal: unit} from the module's signal table (schema().signal_units).
  constructor(container, onWindow = () => {}, units = {}) {
    this.container = container;
    this.units = units;
    this.unitMap = {}; // units.js unitMap(): the configuration's plant-level units
    this.onWindow = onWindow;
    this.plots = [];
    this.traces = null; // {signal: Float64Array}
    this.pinned = null;
    this.pinnedCols = null;
    this.window = null; // {min, max} or null: the whole run
    this.applied = null; // the window last pushed into the plots
    this.build();
    new ResizeObserver(() => this.resize()).observe(container);
  }

  // The y-axis label: the units of the plot's signals, as the module's signal table gives them.
  axisUnit(spec) {
    return [...new Set(spec.series.map((s) => mapUnit(this.units[s.sig], this.unitMap))
      .filter(Boolean))].join(', ');
  }

  // The configuration's units (units.js unitMap()); relabels the y axes when they change.
  setUnits(map) {
    const next = map || {};
    if (JSON.stringify(next) === JSON.stringify(this.unitMap)) return;
    this.unitMap = next;
    for (const { u, spec, box } of this.plots) {
      const label = this.axisUnit(spec);
      u.axes[1].label = label;
      box.dataset.ylabel = label;
      u.redraw(false, true);
    }
  }

  build() {
    const width = this.width();
    for (const spec of PLOTS) {
      const box = document.createElement('div');
      box.className = 'plot';
      this.container.append(box);
      const series = [{ label: 't [s]' },
        ...spec.series.map((s) => ({
          label: s.label, stroke: s.stroke, dash: s.dash, width: 1.5,
          points: { show: false }, spanGaps: false, value: legendValue,
        })),
        ...spec.series.map((s) => ({
          label: `${s.label} (pinned)`, stroke: PIN_STROKE, dash: [4, 4], width: 1.2,
          points: { show: false }, show: false, value: legendValue,
        }))];
      const u = new uPlot({
        title: spec.title, width, height: 170,
        scales: { x: { time: false } },
        series,
        axes: [{ label: 't [s]', labelSize: 16, size: 34 },
          { label: this.axisUnit(spec), labelSize: 16, size: yAxisSize, values: yTickLabels(box) }],
        cursor: { sync: { key: 'fxsmc-t', setSeries: false }, drag: { x: true, y: false } },
        legend: { live: true },
        hooks: { setScale: [(self, key) => { if (key === 'x') this.onScale(self); }] },
      }, [[], ...series.slice(1).map(() => [])], box);
      box.dataset.xlabel = 't [s]';
      box.dataset.ylabel = this.axisUnit(spec);
      this.plots.push({ u, spec, box });
    }
  }

  width() {
    return Math.max(300, Math.floor(this.container.clientWidth - 8));
  }

  resize() {
    const w = this.width();
    for (const { u } of this.plots) if (Math.abs(u.width - w) > 2) u.setSize({ width: w, height: 170 });
  }

  // A zoom (drag or double-click) in one plot: every plot gets the window, re-decimated.
  onScale(u) {
    const { min, max } = u.scales.x;
    if (min == null || max == null || !this.traces) return;
    const a = this.applied;
    const eps = 1e-12 * Math.max(1, Math.abs(max));
    if (a && Math.abs(a.min - min) <= eps && Math.abs(a.max - max) <= eps) return;
    const t = this.traces.t;
    const whole = min <= t[0] + eps && max >= t[t.length - 1] - eps;
    this.window = whole ? null : { min, max };
    queueMicrotask(() => {
      this.draw();
      this.onWindow(this.window);
    });
  }

  // New traces (from the worker); `pinned`: the pinned run's traces or null.
  setRun(traces, pinned) {
    this.traces = traces;
    this.setPinned(pinned, false);
    this.draw();
  }

  setPinned(pinned, redraw = true) {
    this.pinned = pinned;
    this.pinnedCols = null;
    if (pinned && this.traces && this.traces.t && pinned.t) {
      this.pinnedCols = {};
      for (const sig of PLOT_SIGNALS.slice(1)) {
        this.pinnedCols[sig] = resample(pinned.t, pinned[sig], this.traces.t);
      }
    }
    for (const { u, spec } of this.plots) {
      spec.series.forEach((_, i) => {
        const idx = 1 + spec.series.length + i;
        if (u.series[idx].show !== Boolean(this.pinnedCols)) u.setSeries(idx, { show: Boolean(this.pinnedCols) });
      });
    }
    if (redraw) this.draw();
  }

  // "first": the first second; "all": the whole run.
  setView(view) {
    if (!this.traces || !this.traces.t) {
      this.pendingView = view;
      return;
    }
    const t = this.traces.t;
    this.window = view === 'first' ? { min: t[0], max: Math.min(t[t.length - 1], t[0] + 1) } : null;
    this.draw();
  }

  // Pushes decimated data for the current window into every plot.
  draw() {
    const tr = this.traces;
    if (!tr || !tr.t || tr.t.length < 2) return;
    if (this.pendingView) {
      const v = this.pendingView;
      this.pendingView = null;
      this.setView(v);
      return;
    }
    const t = tr.t;
    const t0 = t[0];
    const tEnd = t[t.length - 1];
    let win = this.window;
    if (win && (win.max <= t0 || win.min >= tEnd)) win = this.window = null;
    const min = win ? Math.max(t0, win.min) : t0;
    const max = win ? Math.min(tEnd, win.max) : tEnd;
    const i0 = lowerBound(t, min);
    const i1 = Math.min(t.length, lowerBound(t, max) + 1);
    this.applied = { min, max };
    const fine = Math.max(400, this.width()); // one min/max bucket per pixel column
    for (const { u, spec } of this.plots) {
      const cols = [...spec.series.map((s) => tr[s.sig] || null),
        ...spec.series.map((s) => (this.pinnedCols ? this.pinnedCols[s.sig] : null))];
      const out = [[], ...cols.map(() => [])];
      appendDecimated(t, cols, 0, Math.max(0, i0 - 1), COARSE_BUCKETS, out);
      appendDecimated(t, cols, Math.max(0, i0 - 1), i1, fine, out);
      appendDecimated(t, cols, i1, t.length, COARSE_BUCKETS, out);
      u.setData(out, false);
      u.setScale('x', { min, max });
    }
  }

  // Resolves once the plots have drawn what draw() gave them (uPlot commits in a microtask).
  settled() {
    return new Promise((resolve) => queueMicrotask(resolve));
  }
}
