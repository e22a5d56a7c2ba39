// The page's state in its URL:
//   ?preset=paper-ffsmc&set=key%3Dvalue&set=...&view=first|all
//   ?config=<base64url TOML>&name=<file name>&set=...&view=...   (a loaded file)

export function base64urlEncode(text) {
  const bytes = new TextEncoder().encode(text);
  let bin = '';
  for (let i = 0; i < bytes.length; i += 0x8000) {
    bin += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  }
  return btoa(bin).replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
}

export function base64urlDecode(s) {
  const b64 = s.replace(/-/g, '+').replace(/_/g, '/');
  const bin = atob(b64 + '='.repeat((4 - (b64.length % 4)) % 4));
  return new TextDecoder().decode(Uint8Array.from(bin, (c) => c.charCodeAt(0)));
}

// {preset, config, name, overrides: [[name, value]], view} out of location.search.
export function readUrl(search) {
  const p = new URLSearchParams(search);
  const overrides = [];
  for (const s of p.getAll('set')) {
    const i = s.indexOf('=');
    if (i > 0) overrides.push([s.slice(0, i).trim(), s.slice(i + 1).trim()]);
  }
  let config = null;
  if (p.has('config')) {
    try {
      config = base64urlDecode(p.get('config'));
    } catch {
      config = null;
    }
  }
  return {
    preset: p.get('preset'), config, name: p.get('name'), overrides,
    view: p.get('view') === 'all' ? 'all' : p.get('view') === 'first' ? 'first' : null,
  };
}

// The query string of a state {base: {preset | text, name}, overrides: Map, view}.
export function urlFor(state) {
  const parts = [];
  if (state.base.preset) {
    parts.push(`preset=${encodeURIComponent(state.base.preset)}`);
  } else {
    parts.push(`config=${base64urlEncode(state.base.toml)}`);
    parts.push(`name=${encodeURIComponent(state.base.name)}`);
  }
  for (const [k, v] of state.overrides) parts.push(`set=${encodeURIComponent(`${k}=${v}`)}`);
  if (state.view) parts.push(`view=${state.view}`);
  return `?${parts.join('&')}`;
}

export function writeUrl(state) {
  const q = urlFor(state);
  if (q !== location.search) history.replaceState(null, '', `${location.pathname}${q}`);
}
