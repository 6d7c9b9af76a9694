// Joint plots with uPlot: q, qd, qdd and jerk against time, the limit bands, a cursor in step
// with the animation, and marks where a joint goes above 95 % of a limit.
import uPlot from 'uplot';
import { envelope } from './data.js';

export const NEAR = 0.95;
const COLORS = ['#1f77b4', '#ff7f0e', '#2ca02c', '#d62728', '#9467bd', '#8c564b', '#e377c2', '#7f7f7f', '#bcbd22', '#17becf'];
export const color = (j) => COLORS[j % COLORS.length];

// Intervals [t0, t1] where use(i) >= NEAR, over every sample.
function nearIntervals(time, n, use) {
  const out = [];
  let start = -1, peak = 0;
  for (let i = 0; i < n; i++) {
    const u = use(i);
    if (u >= NEAR) {
      if (start < 0) { start = i; peak = u; } else if (u > peak) peak = u;
    } else if (start >= 0) {
      out.push({ t0: time[start], t1: time[i - 1], peak });
      start = -1;
    }
  }
  if (start >= 0) out.push({ t0: time[start], t1: time[n - 1], peak });
  return out;
}

export class JointPlots {
  constructor(container, data, onSeek) {
    this.data = data;
    this.container = container;
    this.onSeek = onSeek;
    const lim = data.meta.limits;
    const { n, dof, time } = data;
    const rad = (j, what) => (data.meta.robot.joints[j].kind === 'prismatic' ? { q: 'm', qd: 'm/s', qdd: 'm/s²', jerk: 'm/s³' } : { q: 'rad', qd: 'rad/s', qdd: 'rad/s²', jerk: 'rad/s³' })[what];
    this.quantities = [
      { key: 'q', title: 'position q', unit: rad(0, 'q'), series: data.q, band: (j) => [lim.lower[j], lim.upper[j]] },
      { key: 'qd', title: 'velocity qd', unit: rad(0, 'qd'), series: data.qd, band: (j) => sym(lim.velocity[j]) },
      { key: 'qdd', title: 'acceleration qdd', unit: rad(0, 'qdd'), series: data.qdd, band: (j) => sym(lim.acceleration[j]) },
      { key: 'jerk', title: data.meta.jerk_source === 'differences' ? 'jerk (differences of qdd)' : 'jerk', unit: rad(0, 'jerk'), series: data.jerk, band: (j) => sym(lim.jerk[j]) },
    ];
    // near-limit intervals, per quantity and joint, from every sample
    this.near = [];
    for (const Q of this.quantities) {
      Q.near = [];
      for (let j = 0; j < dof; j++) {
        const [lo, hi] = Q.band(j);
        const s = Q.series[j];
        let use = null;
        if (Q.key === 'q' && lo != null && hi != null && hi > lo) {
          const mid = (lo + hi) / 2, half = (hi - lo) / 2;
          use = (i) => Math.abs(s[i] - mid) / half;
        } else if (Q.key !== 'q' && hi != null) {
          use = (i) => Math.abs(s[i]) / hi;
        }
        const iv = use ? nearIntervals(time, n, use) : [];
        Q.near.push(iv);
        for (const v of iv) this.near.push({ quantity: Q.key, joint: j, ...v });
      }
    }
    this.shown = new Set(Array.from({ length: dof }, (_, j) => j));
    this.buildToolbar();
    this.plots = [];
    this.cursors = [];
    const buckets = Math.min(3000, Math.max(500, Math.floor(window.innerWidth)));
    for (const Q of this.quantities) {
      const box = document.createElement('div');
      box.className = 'plot';
      container.appendChild(box);
      const cols = envelope(time, Q.series, buckets);
      const opts = {
        title: `${Q.title} [${Q.unit}]`,
        width: Math.max(200, container.clientWidth - 8),
        height: 150,
        legend: { show: false },
        cursor: { drag: { x: false, y: false, setScale: false }, points: { show: false } },
        scales: { x: { time: false }, y: { range: (u, lo, hi) => this.yRange(Q, lo, hi) } },
        axes: [{ size: 28 }, { size: 52 }],
        series: [{}, ...Array.from({ length: dof }, (_, j) => ({ label: `J${j + 1}`, stroke: color(j), width: 1.25 }))],
        hooks: { draw: [(u) => this.drawBands(u, Q)] },
      };
      const u = new uPlot(opts, cols, box);
      u.over.addEventListener('mousedown', (e) => this.onSeek(u.posToVal(e.offsetX, 'x')));
      const c = document.createElement('div');
      c.className = 'plot-cursor';
      u.over.appendChild(c);
      this.plots.push(u);
      this.cursors.push(c);
    }
    this.buildNearList();
    new ResizeObserver(() => {
      const w = Math.max(200, container.clientWidth - 8);
      for (const u of this.plots) if (Math.abs(u.width - w) > 2) u.setSize({ width: w, height: 150 });
    }).observe(container);
  }

  yRange(Q, lo, hi) {
    // keep the bands of the shown joints in view
    for (const j of this.shown) {
      const [a, b] = Q.band(j);
      if (this.shown.size === 1) {
        if (a != null) lo = Math.min(lo, a);
        if (b != null) hi = Math.max(hi, b);
      }
    }
    if (!(hi > lo)) { lo -= 1; hi += 1; }
    const pad = (hi - lo) * 0.06;
    return [lo - pad, hi + pad];
  }

  buildToolbar() {
    const bar = document.createElement('div');
    bar.className = 'joint-toggles';
    const all = document.createElement('button');
    all.textContent = 'all';
    all.onclick = () => this.show(Array.from({ length: this.data.dof }, (_, j) => j));
    bar.appendChild(all);
    this.toggles = [];
    for (let j = 0; j < this.data.dof; j++) {
      const b = document.createElement('button');
      b.textContent = `J${j + 1}`;
      b.style.borderColor = color(j);
      b.onclick = () => this.show([j]);
      bar.appendChild(b);
      this.toggles.push(b);
    }
    const hint = document.createElement('span');
    hint.className = 'hint';
    hint.textContent = 'one joint: its limit band is shaded';
    bar.appendChild(hint);
    this.container.appendChild(bar);
  }

  show(joints) {
    this.shown = new Set(joints);
    this.toggles.forEach((b, j) => b.classList.toggle('on', this.shown.has(j) && this.shown.size === 1));
    for (const u of this.plots) {
      for (let j = 0; j < this.data.dof; j++) u.setSeries(j + 1, { show: this.shown.has(j) });
      u.setScale('y', { min: u.scales.y.min, max: u.scales.y.max }); // recompute the range
      u.redraw(true);
    }
  }

  drawBands(u, Q) {
    const ctx = u.ctx;
    const { left, top, width, height } = u.bbox;
    ctx.save();
    ctx.beginPath();
    ctx.rect(left, top, width, height);
    ctx.clip();
    for (const j of this.shown) {
      const [lo, hi] = Q.band(j);
      for (const v of [lo, hi]) {
        if (v == null) continue;
        const y = u.valToPos(v, 'y', true);
        ctx.strokeStyle = color(j);
        ctx.setLineDash([5, 4]);
        ctx.lineWidth = 1;
        ctx.beginPath();
        ctx.moveTo(left, y);
        ctx.lineTo(left + width, y);
        ctx.stroke();
      }
      if (this.shown.size === 1) {
        ctx.fillStyle = 'rgba(214, 39, 40, 0.10)';
        if (hi != null) {
          const y = u.valToPos(hi, 'y', true);
          if (y > top) ctx.fillRect(left, top, width, y - top);
        }
        if (lo != null) {
          const y = u.valToPos(lo, 'y', true);
          if (y < top + height) ctx.fillRect(left, y, width, top + height - y);
        }
      }
      // the near-limit marks: a red bar along the top of the plot
      ctx.fillStyle = 'rgba(214, 39, 40, 0.85)';
      for (const iv of Q.near[j]) {
        const x0 = u.valToPos(iv.t0, 'x', true), x1 = u.valToPos(iv.t1, 'x', true);
        ctx.fillRect(x0, top, Math.max(2, x1 - x0), 5);
      }
    }
    ctx.restore();
  }

  buildNearList() {
    const box = document.createElement('div');
    box.className = 'near-list';
    if (!this.near.length) {
      box.textContent = `No joint goes above ${NEAR * 100} % of a limit.`;
    } else {
      const worst = [...this.near].sort((a, b) => b.peak - a.peak).slice(0, 12);
      box.innerHTML = `<b>Above ${NEAR * 100} % of a limit</b> (${this.near.length}): `;
      for (const v of worst) {
        const a = document.createElement('a');
        a.href = '#';
        a.className = 'near';
        a.textContent = `J${v.joint + 1} ${v.quantity} ${(v.peak * 100).toFixed(1)} % at ${v.t0.toFixed(3)} s`;
        a.onclick = (e) => { e.preventDefault(); this.onSeek(v.t0); };
        box.appendChild(a);
      }
    }
    this.container.appendChild(box);
  }

  setTime(t) {
    this.plots.forEach((u, k) => {
      const x = u.valToPos(t, 'x');
      this.cursors[k].style.transform = `translateX(${x}px)`;
    });
  }
}

function sym(v) {
  return v == null ? [null, null] : [-v, v];
}
