// Reads the data the Rust side embedded (crates/report/src/encode.rs documents the format):
// the metadata as JSON, the samples as quantized second differences in byte planes, zlib and
// base64. Every sample is kept; decimation happens only where something is drawn.

function bytesOf(b64) {
  if (typeof Uint8Array.fromBase64 === 'function') return Uint8Array.fromBase64(b64);
  const bin = atob(b64);
  const out = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; i++) out[i] = bin.charCodeAt(i);
  return out;
}

export async function inflate(b64) {
  const stream = new Blob([bytesOf(b64)]).stream().pipeThrough(new DecompressionStream('deflate'));
  return new Uint8Array(await new Response(stream).arrayBuffer());
}

function blockText(id) {
  const el = document.getElementById(id);
  if (!el) throw new Error(`the report has no block #${id}`);
  return el.textContent.trim();
}

export const FORMAT = 1;

export async function loadData() {
  const meta = JSON.parse(blockText('soave-meta'));
  if (meta.format !== FORMAT) throw new Error(`data format ${meta.format}; this page reads ${FORMAT}`);
  const { count: n, dof, channels } = meta.samples;
  const raw = await inflate(blockText('soave-samples'));
  if (raw.length !== 4 * n * channels.length) throw new Error(`sample block has ${raw.length} bytes, expected ${4 * n * channels.length}`);
  const cols = {};
  channels.forEach((h, c) => {
    const p = raw.subarray(4 * n * c, 4 * n * (c + 1));
    const out = h.name === 'time' ? new Float64Array(n) : new Float32Array(n);
    let k1 = 0, k2 = 0;
    for (let i = 0; i < n; i++) {
      const u = (p[i] | (p[n + i] << 8) | (p[2 * n + i] << 16) | (p[3 * n + i] << 24)) >>> 0;
      const d = (u >>> 1) ^ -(u & 1);
      const k = d + 2 * k1 - k2;
      k2 = k1; k1 = k;
      out[i] = h.base + k * h.quantum;
    }
    cols[h.name] = out;
  });
  const pick = (prefix) => Array.from({ length: dof }, (_, j) => cols[`${prefix}${j + 1}`]);
  return {
    meta, n, dof,
    time: cols.time,
    q: pick('q'), qd: pick('qd'), qdd: pick('qdd'), jerk: pick('jerk'),
    tcp: [cols.tcp_x, cols.tcp_y, cols.tcp_z],
  };
}

// Index of the last sample at or before t (binary search).
export function indexAt(time, t) {
  let lo = 0, hi = time.length - 1;
  if (t <= time[0]) return 0;
  if (t >= time[hi]) return hi;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (time[mid] <= t) lo = mid; else hi = mid;
  }
  return lo;
}

// Min/max envelope of each series over `buckets` time buckets: what a plot can show of many
// samples (every peak stays visible).
export function envelope(time, series, buckets) {
  const n = time.length;
  if (n <= 2 * buckets) return [time, ...series];
  const xs = new Float64Array(2 * buckets);
  const ys = series.map(() => new Float32Array(2 * buckets));
  for (let b = 0; b < buckets; b++) {
    const a = Math.floor((b * n) / buckets), e = Math.floor(((b + 1) * n) / buckets);
    xs[2 * b] = time[a];
    xs[2 * b + 1] = time[Math.min(e, n) - 1];
    series.forEach((s, k) => {
      let lo = Infinity, hi = -Infinity, ilo = a, ihi = a;
      for (let i = a; i < e; i++) {
        const v = s[i];
        if (v < lo) { lo = v; ilo = i; }
        if (v > hi) { hi = v; ihi = i; }
      }
      ys[k][2 * b] = ilo <= ihi ? lo : hi;
      ys[k][2 * b + 1] = ilo <= ihi ? hi : lo;
    });
  }
  return [xs, ...ys];
}
