// Axis tick labels readable for any signal size (no dependency: the browser test imports it in
// node). Values between 1e-2 and 1e4 in magnitude are written plainly with as many decimals as
// the tick spacing needs; smaller or larger ones in engineering notation (an SI prefix, the
// exponent a multiple of 3: 20µ, -1.5m, 12k), so a signal of size 1e-7 gets the labels
// -200n, -100n, 0, 100n instead of a column of zeros.

// The SI prefixes from 1e-24 to 1e18, one character per power 1e3 (' ': none).
const PREFIXES = 'yzafpn\u00b5m kMGTPE';
const PREFIX_ZERO = 8; // the index of 1e0

// The prefix of 10^e3 (e3 a multiple of 3), or an exponent beyond the table.
function prefixOf(e3) {
  const c = PREFIXES[e3 / 3 + PREFIX_ZERO];
  return c === undefined ? `e${e3}` : c.trim();
}

const MAX_DECIMALS = 12;

// Decimals that resolve a tick spacing in units of 10^e3.
function decimalsFor(step, e3) {
  const s = Math.abs(step) / 10 ** e3;
  if (!(s > 0) || !Number.isFinite(s)) return 0;
  return Math.max(0, Math.min(MAX_DECIMALS, -Math.floor(Math.log10(s) + 1e-9)));
}

// Strips trailing zeros after the decimal point ("1.50" -> "1.5", "2.000" -> "2").
function trim(text) {
  return text.includes('.') ? text.replace(/0+$/, '').replace(/\.$/, '') : text;
}

// The labels of ticks `splits` spaced by `incr` (uPlot's axis values callback arguments).
export function tickLabels(splits, incr) {
  const finite = splits.filter((v) => Number.isFinite(v));
  const mag = finite.reduce((m, v) => Math.max(m, Math.abs(v)), 0);
  const step = Math.abs(incr) > 0 ? Math.abs(incr) : mag;
  if (!(mag > 0)) return splits.map(() => '0');
  const plain = mag >= 1e-2 && mag < 1e4;
  const e3 = plain ? 0 : 3 * Math.floor(Math.log10(mag) / 3 + 1e-12);
  const prefix = prefixOf(e3);
  const dec = decimalsFor(step, e3);
  const labels = splits.map((v) => {
    if (!Number.isFinite(v)) return '';
    if (Math.abs(v) < step * 1e-6) return '0';
    const text = trim((v / 10 ** e3).toFixed(dec));
    return text === '0' || text === '-0' ? '0' : `${text}${prefix}`;
  });
  return labels;
}

// The axis width (px) that fits the longest label at `charPx` per character, plus the tick and
// the axis label.
export function axisSize(labels, { charPx = 7, min = 40, pad = 26 } = {}) {
  const longest = (labels || []).reduce((m, s) => Math.max(m, String(s).length), 0);
  return Math.max(min, Math.ceil(pad + longest * charPx));
}
